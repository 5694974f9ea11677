# Fails if the AVX2 object could share an inline function with other code at link time. A weak symbol
# is an inline function the linker keeps one copy of across every object: one of ours taken for baseline
# code would run AVX2 instructions on any CPU, and a consumer's copy built with FMA taken for ours would
# round differently. So an optimised object must define none (everything is inlined); a sanitized one
# (SANITIZED=ON, where the sanitizers keep some calls) may define only functions on 256-bit vectors,
# which no baseline object has.
#   cmake -DNM=nm -DOBJECTS="a.o;b.o" [-DSANITIZED=ON] -P check_avx2_symbols.cmake
foreach(object ${OBJECTS})
  execute_process(COMMAND ${NM} --defined-only ${object} OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${object}")
  endif()
  string(REPLACE "\n" ";" lines "${listing}")
  set(weak 0)
  foreach(line ${lines})
    if(line MATCHES "^[0-9a-f]* +[WVu] +(.+)$")
      set(symbol "${CMAKE_MATCH_1}")
      if(symbol STREQUAL "DW.ref.__gxx_personality_v0")  # data: the C++ runtime's personality routine
        continue()
      endif()
      # Data too: a type's type_info and its name (_ZTI, _ZTS), which clang's UndefinedBehaviorSanitizer
      # emits for the function types it checks calls against; one copy of data serves any instruction set.
      if(SANITIZED AND symbol MATCHES "^_ZT[IS]")
        continue()
      endif()
      math(EXPR weak "${weak} + 1")
      # Mangled 256-bit vector types: 8 floats, 4 long longs, 8 ints, 4 doubles.
      if(NOT SANITIZED)
        message(FATAL_ERROR "${object} defines the inline function ${symbol}: the linker may share it with "
                            "another object's copy (built for another instruction set)")
      elseif(NOT symbol MATCHES "Dv8_f|Dv4_x|Dv8_i|Dv4_d")
        message(FATAL_ERROR "${object} defines the inline function ${symbol} without a 256-bit vector in its "
                            "signature: the linker may use this AVX2 copy for baseline code")
      endif()
    endif()
  endforeach()
  message(STATUS "${object}: ${weak} inline functions of its own")
endforeach()
