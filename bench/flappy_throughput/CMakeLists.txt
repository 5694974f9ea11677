add_executable(flappy_throughput flappy_throughput.cpp)
target_link_libraries(flappy_throughput PRIVATE anv1_warnings anv1::flappy_task box2d::box2d nlohmann_json::nlohmann_json)
