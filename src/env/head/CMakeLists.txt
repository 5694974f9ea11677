# The MuJoCo head world (anv1::head): scene, offscreen OSMesa rendering, HeadRobot, and the LocNet
# dataset generator. Links OSMesa only, never libEGL: MuJoCo 2.2's GL loader picks EGL whenever
# libEGL is loaded in the process, and there is no EGL display on a headless machine.
# The MJCF scene is compiled into the library so that an installed library works without the file.
set(ANV1_HEAD_MJCF ${PROJECT_SOURCE_DIR}/models/head_world.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ANV1_HEAD_MJCF})
file(READ ${ANV1_HEAD_MJCF} ANV1_HEAD_MJCF_TEXT)
configure_file(builtin_mjcf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_mjcf.cpp @ONLY)

add_library(anv1_head STATIC
  head_world.cpp
  mujoco_errors.cpp
  dataset.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_mjcf.cpp)
add_library(anv1::head ALIAS anv1_head)
set_target_properties(anv1_head PROPERTIES EXPORT_NAME head POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_head
  PUBLIC anv1::core
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> anv1::imageio mujoco::mujoco PkgConfig::OSMESA opencv_core opencv_imgproc
          opencv_imgcodecs)
anv1_install_component(head anv1_head)
