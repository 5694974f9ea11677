# The MuJoCo head world (anv1::head): scene, offscreen OSMesa rendering, HeadRobot, and the LocNet
# dataset generator. Links OSMesa only (never libEGL: MuJoCo 2.2 would pick EGL's loader, see
# REFERENCE.md 5).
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
  PUBLIC anv1::evolve
  PRIVATE $<BUILD_INTERFACE:anv1_warnings> mujoco::mujoco PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs)
install(TARGETS anv1_head EXPORT anv1Targets)
