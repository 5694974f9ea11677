# The benchmarks' command lines (bench/support/bench_args.hpp): --help and one bad number each. The
# benchmarks themselves are not run by ctest.
if(ANV1_BUILD_BENCH)
  function(anv1_bench_args_test program)
    add_test(NAME bench_args.${program}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_args_test.sh $<TARGET_FILE:${program}> ${ARGN})
    set_tests_properties(bench_args.${program} PROPERTIES LABELS bench TIMEOUT 60)
  endfunction()
  anv1_bench_args_test(bench_center_step 20x)
  anv1_bench_args_test(flappy_throughput 2s)
  anv1_bench_args_test(flappy_scaling --pops 50,x)
  anv1_bench_args_test(bench_batched_mlp --steps 0)
  anv1_bench_args_test(bench_render --frames 0)
  anv1_bench_args_test(bench_locnet --iters -1)
  anv1_bench_args_test(bench_conv_time conv.onnx:3:8:eight)
  if(ANV1_MPI)
    anv1_bench_args_test(mpi_bench --pop 4)
    set_tests_properties(bench_args.mpi_bench PROPERTIES LABELS "bench;mpi;nosanitize")  # it starts MPI
  endif()
endif()
