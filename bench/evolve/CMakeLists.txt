add_executable(bench_evolve bench_evolve.cpp)
target_link_libraries(bench_evolve PRIVATE anv1_warnings anv1::evolve)
