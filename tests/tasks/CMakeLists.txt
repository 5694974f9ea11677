anv1_add_test(test_center_task SOURCES test_center_task.cpp LIBS anv1::tasks)
target_compile_definitions(test_center_task PRIVATE ANV1_MODEL_CARD="${PROJECT_SOURCE_DIR}/models/locnet.json")
