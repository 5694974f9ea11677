# LocNet: library tests (reference outputs recorded by tools/locnet/record_reference.py), the CLI, and
# the shipped model's accuracy on a set rendered by the head world's dataset generator.
anv1_add_test(test_locnet SOURCES test_locnet.cpp test_eval.cpp
  LIBS anv1::locnet nlohmann_json::nlohmann_json opencv_core Threads::Threads LABELS locnet)
anv1_add_test(test_locnet_cli SOURCES test_cli.cpp
  LIBS anv1::locnet nlohmann_json::nlohmann_json LABELS "locnet;cli")
add_dependencies(test_locnet_cli anv1_cli)
anv1_add_test(test_locnet_accuracy SOURCES test_accuracy.cpp LIBS anv1::locnet anv1::head LABELS locnet)
anv1_add_test(test_locnet_train SOURCES test_train_export.cpp
  LIBS anv1::locnet nlohmann_json::nlohmann_json LABELS "locnet;python;slow")
