# anv1::head: camera geometry alone (no MuJoCo, no GL), the MuJoCo head world (test_head_world) and
# the LocNet dataset generator
anv1_add_test(test_camera_geometry SOURCES test_camera_geometry.cpp LIBS anv1_head_camera LABELS head)
anv1_add_test(test_head_world SOURCES test_head_world.cpp test_head_placement.cpp test_head_motion.cpp test_head_pitch.cpp test_head_object_arc.cpp LIBS anv1::head mujoco::mujoco LABELS head)
anv1_add_test(test_head_dataset SOURCES test_head_dataset.cpp LIBS anv1::head anv1::imageio LABELS head)
anv1_add_test(test_gl_mutex SOURCES test_gl_mutex.cpp LIBS anv1::head LABELS head)
# The `anv1 dataset` command end to end (exit codes, files, thread-count independence).
add_test(NAME head.dataset_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dataset_cli_test.sh $<TARGET_FILE:anv1_cli>
          ${CMAKE_CURRENT_BINARY_DIR}/dataset_cli_work)
set_tests_properties(head.dataset_cli PROPERTIES LABELS "head;cli")
# Textured rooms (patterns, light colour, clutter) and camera faults.
anv1_add_test(test_textured_scene SOURCES test_textured_scene.cpp LIBS anv1::head mujoco::mujoco LABELS "head;locnet")
anv1_add_test(test_room_textures SOURCES test_room_textures.cpp LIBS anv1::head LABELS "head;locnet")
anv1_add_test(test_camera_faults SOURCES test_camera_faults.cpp LIBS anv1::head LABELS "head;locnet")
