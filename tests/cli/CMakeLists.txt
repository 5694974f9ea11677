# The command layer (apps/anv1/command): option tables, the resume preamble, summary.json's header.
anv1_add_test(anv1_command_tests
  SOURCES option_table_test.cpp summary_test.cpp
  LIBS anv1_command
  LABELS cli)

# The JSON readers' fuzz entry point (fuzz/fuzz_json_entry.cpp) under any compiler: random and mutated
# files. The commands' library holds the schedule reader, locnet the model card.
anv1_add_test(anv1_fuzz_json_replay_tests
  SOURCES fuzz_json_replay_test.cpp ${PROJECT_SOURCE_DIR}/fuzz/fuzz_json_entry.cpp
  LIBS anv1_commands anv1::locnet nlohmann_json::nlohmann_json
  LABELS cli)
target_include_directories(anv1_fuzz_json_replay_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz ${PROJECT_SOURCE_DIR}/apps/anv1)
