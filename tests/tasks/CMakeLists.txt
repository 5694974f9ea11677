anv1_add_test(test_center_task SOURCES center_task_test.cpp center_task_2dof_test.cpp LIBS anv1::tasks anv1::head anv1::locnet LABELS tasks)
anv1_add_test(test_track_task SOURCES track_task_test.cpp object_motion_test.cpp LIBS anv1::tasks LABELS tasks)
target_compile_definitions(test_center_task PRIVATE ANV1_MODEL_CARD="${PROJECT_SOURCE_DIR}/models/locnet.json")
anv1_add_test(test_world_change SOURCES world_change_test.cpp LIBS anv1::tasks LABELS tasks)
anv1_add_test(test_worker_set SOURCES worker_set_test.cpp LIBS anv1::tasks LABELS tasks)
if(TARGET anv1_cli)
  add_test(NAME center_over_nao_sim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/center_over_nao_sim.sh $<TARGET_FILE:anv1_cli>)
  set_tests_properties(center_over_nao_sim PROPERTIES LABELS "tasks;cli;slow" TIMEOUT 500)
  add_test(NAME track_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_cli.sh $<TARGET_FILE:anv1_cli>)
  set_tests_properties(track_cli PROPERTIES LABELS "tasks;cli;slow" TIMEOUT 300)
  add_test(NAME track_over_nao_sim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_over_nao_sim.sh $<TARGET_FILE:anv1_cli>)
  set_tests_properties(track_over_nao_sim PROPERTIES LABELS "tasks;cli;slow" TIMEOUT 500)
endif()
# The lifelong schedule file (the commands' library, which the CLI links).
anv1_add_test(test_lifelong_schedule
  SOURCES lifelong_schedule_test.cpp
  LIBS anv1_commands
  LABELS tasks)
