# Render cost of the head world: ms per frame at 64/128/224 px, 1 and 2 threads, shadows off and on.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE anv1_warnings anv1::head nlohmann_json::nlohmann_json)
