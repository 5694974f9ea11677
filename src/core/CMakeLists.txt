# anv1::core (header-only; the standard library and POSIX): rng, whole-file I/O, the binary container,
# the thread pool, Image, Cell, HeadRobot, the validation vocabulary and the NAO spec constants.
add_library(anv1_core INTERFACE)
add_library(anv1::core ALIAS anv1_core)
set_target_properties(anv1_core PROPERTIES EXPORT_NAME core)
target_include_directories(anv1_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(anv1_core INTERFACE Threads::Threads)
target_compile_features(anv1_core INTERFACE cxx_std_17)
anv1_install_component(core anv1_core)
