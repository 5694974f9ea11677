# bench_locnet: OpenCV DNN vs onnxruntime (ort_time.py under .venv) on the same model and threads.
add_executable(bench_locnet bench_locnet.cpp)
target_link_libraries(bench_locnet PRIVATE anv1_warnings anv1::locnet nlohmann_json::nlohmann_json)
target_compile_definitions(bench_locnet PRIVATE ANV1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_conv_time: OpenCV's half of `sweep.py --conv-shapes` (single 3x3 convolutions).
add_executable(bench_conv_time conv_time.cpp)
target_link_libraries(bench_conv_time PRIVATE anv1_warnings opencv_core opencv_dnn nlohmann_json::nlohmann_json)
