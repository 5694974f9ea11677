# The command layer (apps/anv1/command): option tables, the resume preamble, summary.json's header.
anv1_add_test(anv1_command_tests
  SOURCES option_table_test.cpp summary_test.cpp
  LIBS anv1_command
  LABELS cli)
