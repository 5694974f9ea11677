anv1_add_test(test_evolve
  SOURCES mlp_test.cpp batched_mlp_test.cpp lane_kernels_test.cpp operators_test.cpp resistance_test.cpp magnitude_test.cpp strategies_test.cpp anv2_test.cpp recurrent_test.cpp loop_test.cpp io_test.cpp
  LIBS anv1::evolve LABELS evolve)
if(TARGET anv1_evolve_avx2)
  add_test(NAME evolve.Avx2ObjectDefinesOnlyWideInlineFunctions
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:anv1_evolve_avx2>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_avx2_symbols.cmake)
  set_tests_properties(evolve.Avx2ObjectDefinesOnlyWideInlineFunctions PROPERTIES LABELS evolve)
endif()
