# anv1::head: camera geometry alone (no MuJoCo, no GL), the MuJoCo head world (test_head_world) and
# the LocNet dataset generator
anv1_add_test(test_camera_geometry SOURCES camera_geometry_test.cpp LIBS anv1_head_camera LABELS head)
anv1_add_test(test_head_world SOURCES head_world_test.cpp head_placement_test.cpp head_motion_test.cpp head_pitch_test.cpp head_object_arc_test.cpp LIBS anv1::head mujoco::mujoco LABELS head)
anv1_add_test(test_head_dataset SOURCES head_dataset_test.cpp LIBS anv1::head anv1::imageio LABELS head)
# Each world's render process and the scene it is sent.
anv1_add_test(test_render_process SOURCES render_process_test.cpp scene_copy_test.cpp LIBS anv1::head mujoco::mujoco LABELS head)
# The `anv1 dataset` command end to end (exit codes, files, thread-count independence).
add_test(NAME head.dataset_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dataset_cli_test.sh $<TARGET_FILE:anv1_cli>
          ${CMAKE_CURRENT_BINARY_DIR}/dataset_cli_work)
set_tests_properties(head.dataset_cli PROPERTIES LABELS "head;cli")
# Textured rooms (patterns, light colour, clutter) and camera faults.
anv1_add_test(test_textured_scene SOURCES textured_scene_test.cpp LIBS anv1::head mujoco::mujoco LABELS "head;locnet")
anv1_add_test(test_room_textures SOURCES room_textures_test.cpp LIBS anv1::head LABELS "head;locnet")
anv1_add_test(test_camera_faults SOURCES camera_faults_test.cpp LIBS anv1::head LABELS "head;locnet")
# Photo scenes: the photograph library, its textures, the renderer's photo slots, the dataset's photo rooms.
anv1_add_test(test_photo_scene SOURCES photo_scene_test.cpp LIBS anv1::head anv1::imageio LABELS "head;locnet")
