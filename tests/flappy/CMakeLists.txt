anv1_add_test(anv1_flappy_tests
  SOURCES flappy_world_test.cpp flappy_task_test.cpp flappy_render_test.cpp
  LIBS anv1::flappy_task
  LABELS flappy)

# The CLI end to end: `anv1 flappy train | play | compare` as a user runs them.
anv1_add_test(anv1_flappy_cli_tests
  SOURCES flappy_cli_test.cpp
  LIBS anv1::evolve nlohmann_json::nlohmann_json
  LABELS flappy cli)
target_compile_definitions(anv1_flappy_cli_tests PRIVATE ANV1_CLI="$<TARGET_FILE:anv1_cli>")
add_dependencies(anv1_flappy_cli_tests anv1_cli)

# The statistics `anv1 flappy compare` reports, on hand-made histories (the command layer's).
anv1_add_test(anv1_compare_statistics_tests
  SOURCES compare_statistics_test.cpp
  LIBS anv1_command
  LABELS flappy)
