add_executable(flappy_scaling flappy_scaling.cpp)
target_link_libraries(flappy_scaling PRIVATE anv1_warnings anv1::flappy_task nlohmann_json::nlohmann_json)
