add_executable(bench_center_step bench_center_step.cpp)
target_link_libraries(bench_center_step PRIVATE anv1_warnings anv1::tasks anv1::head anv1::locnet)
target_compile_definitions(bench_center_step PRIVATE ANV1_MODEL_CARD="${PROJECT_SOURCE_DIR}/models/locnet.json")
