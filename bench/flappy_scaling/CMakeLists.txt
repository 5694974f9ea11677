add_executable(flappy_scaling flappy_scaling.cpp)
target_link_libraries(flappy_scaling PRIVATE anv1_warnings anv1::flappy anv1::evolve nlohmann_json::nlohmann_json)
target_include_directories(flappy_scaling PRIVATE ${PROJECT_SOURCE_DIR}/bench/support)
