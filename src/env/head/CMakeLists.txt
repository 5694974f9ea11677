# The MuJoCo head world (anv1::head): scene, offscreen OSMesa rendering, HeadRobot, and the LocNet
# dataset generator. Links OSMesa only, never libEGL: MuJoCo 2.2's GL loader picks EGL whenever
# libEGL is loaded in the process, and there is no EGL display on a headless machine.
# The MJCF scene is compiled into the library so that an installed library works without the file.
set(ANV1_HEAD_MJCF ${PROJECT_SOURCE_DIR}/models/head_world.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ANV1_HEAD_MJCF})
file(READ ${ANV1_HEAD_MJCF} ANV1_HEAD_MJCF_TEXT)
configure_file(builtin_mjcf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_mjcf.cpp @ONLY)

# Camera geometry depends on anv1::core alone: an object library of its own, so that its test links
# neither MuJoCo nor GL.
add_library(anv1_head_camera OBJECT camera_geometry.cpp)
set_target_properties(anv1_head_camera PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_head_camera PUBLIC anv1::core PRIVATE $<BUILD_INTERFACE:anv1_warnings>)

# What the library and its render process (anv1-render) both hold: MuJoCo's error handlers and the
# abstract scene as bytes.
add_library(anv1_head_shared OBJECT mujoco_errors.cpp scene_copy.cpp)
set_target_properties(anv1_head_shared PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_head_shared PUBLIC anv1::core mujoco::mujoco PRIVATE $<BUILD_INTERFACE:anv1_warnings>)

# The render process (render_process.hpp): the only program that makes a GL context. The library
# embeds the executable (render_helper_image.cpp), so nothing has to find it on disk.
add_executable(anv1_render_helper render_helper.cpp gl_canvas.cpp osmesa_context.cpp
                                  $<TARGET_OBJECTS:anv1_head_shared>)
set_target_properties(anv1_render_helper PROPERTIES OUTPUT_NAME anv1-render
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(anv1_render_helper PRIVATE anv1::core mujoco::mujoco PkgConfig::OSMESA
                      $<BUILD_INTERFACE:anv1_warnings>)
set(ANV1_RENDER_HELPER_FILE ${CMAKE_CURRENT_BINARY_DIR}/anv1-render)
set_source_files_properties(render_helper_image.cpp PROPERTIES
  COMPILE_DEFINITIONS "ANV1_RENDER_HELPER_FILE=\"${ANV1_RENDER_HELPER_FILE}\""
  OBJECT_DEPENDS ${ANV1_RENDER_HELPER_FILE})

add_library(anv1_head STATIC
  $<TARGET_OBJECTS:anv1_head_camera>
  head_scene.cpp          # object and look values, their names and checks, the random object
  head_world_config.cpp   # HeadWorldConfig's checks
  head_model.cpp          # the MJCF scene and the names the library binds
  head_servos.cpp         # the speed-limited HeadYaw / HeadPitch servos
  object_placement.cpp    # the object's mocap pose, overlap and line of sight
  $<TARGET_OBJECTS:anv1_head_shared>
  render_process.cpp      # the process each world draws in
  render_helper_image.cpp # that process's executable, embedded
  scene_renderer.cpp      # MuJoCo's renderer, restyled per frame
  room_textures.cpp       # the generated room patterns (wood, bricks, blobs)
  photo_library.cpp       # real photographs for photo scenes
  camera_faults.cpp       # what a real camera does to an image (white balance, noise, blur, JPEG...)
  head_world.cpp          # HeadWorld, tying these together
  dataset.cpp             # LocNet's labelled images
  contact_sheet.cpp       # the dataset's overview image
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_mjcf.cpp)
add_dependencies(anv1_head anv1_render_helper)
add_library(anv1::head ALIAS anv1_head)
set_target_properties(anv1_head PROPERTIES EXPORT_NAME head POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_head
  PUBLIC anv1::core
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> anv1::imageio mujoco::mujoco
          PkgConfig::OSMESA opencv_core opencv_imgproc
          opencv_imgcodecs)
anv1_install_component(head anv1_head)
