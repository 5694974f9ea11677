# Fails unless every inline function the AVX2 object defines (a weak symbol) takes or returns a 256-bit
# vector: such a function cannot exist in the baseline objects, so the linker can never merge an AVX2
# copy into baseline code (which would run AVX2 instructions on any CPU, and Eigen's AVX order).
#   cmake -DNM=nm -DOBJECTS="a.o;b.o" -P check_avx2_symbols.cmake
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
      math(EXPR weak "${weak} + 1")
      # Mangled 256-bit vector types: 8 floats, 4 long longs, 8 ints, 4 doubles.
      if(NOT symbol MATCHES "Dv8_f|Dv4_x|Dv8_i|Dv4_d" AND NOT symbol STREQUAL "DW.ref.__gxx_personality_v0")
        message(FATAL_ERROR "${object} defines the inline function ${symbol} without a 256-bit vector in its "
                            "signature: the linker may use this AVX2 copy for baseline code")
      endif()
    endif()
  endforeach()
  message(STATUS "${object}: ${weak} weak symbols, all on 256-bit vectors")
endforeach()
