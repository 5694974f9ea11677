anv1_add_test(test_evolve
  SOURCES mlp_test.cpp batched_mlp_test.cpp lane_kernels_test.cpp operators_test.cpp resistance_test.cpp magnitude_test.cpp strategies_test.cpp anv2_test.cpp recurrent_test.cpp loop_test.cpp io_test.cpp
  LIBS anv1::evolve LABELS evolve)
if(TARGET anv1_evolve_avx2)
  add_test(NAME evolve.Avx2ObjectSharesNoInlineFunction
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:anv1_evolve_avx2>" -DSANITIZED=${ANV1_SANITIZE}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_avx2_symbols.cmake)
  set_tests_properties(evolve.Avx2ObjectSharesNoInlineFunction PROPERTIES LABELS evolve)
endif()
# The BatchedMlp tests once more on the baseline kernels, so that an AVX2 machine checks both end to end.
add_test(NAME evolve.BatchedMlpOnTheBaselineKernels COMMAND test_evolve --gtest_filter=BatchedMlp.*)
set_tests_properties(evolve.BatchedMlpOnTheBaselineKernels PROPERTIES LABELS evolve
  ENVIRONMENT ANV1_LANE_KERNELS=baseline)
