# The evolution core is header-only: Eigen and the standard library (plus POSIX for atomic file writes).
add_library(anv1_evolve INTERFACE)
add_library(anv1::evolve ALIAS anv1_evolve)
set_target_properties(anv1_evolve PROPERTIES EXPORT_NAME evolve)
target_include_directories(anv1_evolve INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(anv1_evolve INTERFACE Eigen3::Eigen Threads::Threads)
target_compile_features(anv1_evolve INTERFACE cxx_std_17)
install(TARGETS anv1_evolve EXPORT anv1Targets)
