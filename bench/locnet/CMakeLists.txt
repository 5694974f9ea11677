# bench_locnet: OpenCV DNN vs onnxruntime (ort_time.py under .venv) on the same model and threads.
add_executable(bench_locnet bench_locnet.cpp)
target_link_libraries(bench_locnet PRIVATE anv1_warnings anv1::locnet nlohmann_json::nlohmann_json)
target_compile_definitions(bench_locnet PRIVATE ANV1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
