cmake_minimum_required(VERSION 3.22)
project(anv1 VERSION 0.2.0 DESCRIPTION "Accelerated Neuroevolution for robot learning" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A project that adds anv1 with add_subdirectory or FetchContent gets the libraries, not our tests.
option(ANV1_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(ANV1_BUILD_BENCH "Build the benchmarks in bench/" ${PROJECT_IS_TOP_LEVEL})
option(ANV1_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ANV1_WERROR "Treat warnings as errors" OFF)
option(ANV1_PYTHON "Build the Python package's extension modules (pip install . turns it on)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${PROJECT_SOURCE_DIR}/cmake/anv1_package_components.cmake)

# Each component's third-party packages; the package config finds those its components link, with
# the same arguments (ANV1_FIND_<Package>, cmake/anv1_package_components.cmake).
find_package(${ANV1_FIND_Threads} REQUIRED)                               # core
find_package(${ANV1_FIND_Eigen3} REQUIRED)                                # evolve
# OpenCV: auto takes the one tools/setup-opencv.sh built (.cache/opencv/install, stamped when complete;
# its DNN runs LocNet ~1.7x faster than Debian 12's 4.6) when it is there, else find_package's own search;
# system always searches (set OpenCV_DIR for another one; -UOpenCV_DIR after switching from auto).
set(ANV1_OPENCV auto CACHE STRING "auto: tools/setup-opencv.sh's OpenCV if built, else the system's; system: the system's")
set_property(CACHE ANV1_OPENCV PROPERTY STRINGS auto system)
set(ANV1_OPENCV_CACHE "${PROJECT_SOURCE_DIR}/.cache/opencv/install" CACHE PATH "where tools/setup-opencv.sh installs OpenCV")
if(ANV1_OPENCV STREQUAL "auto" AND EXISTS "${ANV1_OPENCV_CACHE}/.anv1-recipe")
  set(OpenCV_DIR "${ANV1_OPENCV_CACHE}/lib/cmake/opencv4" CACHE PATH "OpenCV's package folder" FORCE)
endif()
find_package(${ANV1_FIND_OpenCV} REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn)  # imageio, plot, flappy, head, locnet
message(STATUS "anv1: OpenCV ${OpenCV_VERSION} from ${OpenCV_DIR}")
# The installed package asks for this very OpenCV: the static libraries are compiled against its headers.
set(ANV1_FIND_OpenCV OpenCV ${OpenCV_VERSION} EXACT HINTS "\"${OpenCV_DIR}\"")
# Installed binaries and extension modules find an OpenCV outside the system's folders through their run path.
get_target_property(_anv1_cv_configs opencv_core IMPORTED_CONFIGURATIONS)
if(_anv1_cv_configs)
  list(GET _anv1_cv_configs 0 _anv1_cv_config)
  get_target_property(_anv1_cv_lib opencv_core IMPORTED_LOCATION_${_anv1_cv_config})
  get_filename_component(_anv1_cv_libdir "${_anv1_cv_lib}" DIRECTORY)
  if(_anv1_cv_lib AND NOT _anv1_cv_libdir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
    list(APPEND CMAKE_INSTALL_RPATH "${_anv1_cv_libdir}")
  endif()
endif()
find_package(${ANV1_FIND_OpenSSL} REQUIRED)                               # nao (tcps://)
find_package(${ANV1_FIND_box2d} REQUIRED)                                 # flappy
find_package(${ANV1_FIND_mujoco} REQUIRED)                                # head
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET ${ANV1_PKG_OSMESA})     # head
find_package(CLI11 REQUIRED)                                              # the CLI
find_package(nlohmann_json 3.11 REQUIRED)                                 # locnet, head (private), the CLI

# Warnings and sanitizers apply to our own targets only, through this interface library.
add_library(anv1_warnings INTERFACE)
target_compile_options(anv1_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${ANV1_WERROR}>:-Werror>)
# Every target links it as $<BUILD_INTERFACE:anv1_warnings>, so it never reaches the installed package.
if(ANV1_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The optimisation of the code that orchestrates (the CLI, the tests): the hot loops are the libraries'.
# -O1 in a normal build (apps/anv1/CMakeLists.txt says why); under the sanitizers -O0, where the
# instrumentation makes optimising these header-heavy files (CLI11, nlohmann, GoogleTest) cost three
# times the compile time (clang 14: 19 s against 41 s for apps/anv1/center.cpp) for code the tests
# spend little of their time in.
if(ANV1_SANITIZE)
  set(ANV1_ORCHESTRATION_OPT -O0)
else()
  set(ANV1_ORCHESTRATION_OPT -O1)
endif()

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/anv1/version.hpp @ONLY)

# Where a run finds the shipped model by default, when none is given.
set(ANV1_MODELS_DIR_BUILD "${PROJECT_SOURCE_DIR}/models")
set(ANV1_MODELS_DIR_INSTALL "${CMAKE_INSTALL_FULL_DATADIR}/anv1/models")

# The package's components, bottom to top. Each installs its targets into an export set of its own
# (anv1-<component>-targets.cmake), which the package config loads when the component is asked for.
function(anv1_install_component component target)
  install(TARGETS ${target} EXPORT anv1-${component}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT anv1-${component}-targets NAMESPACE anv1:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/anv1)
  anv1_register_component(${component} ${target})
endfunction()
add_subdirectory(src/core)
add_subdirectory(src/evolve)
add_subdirectory(src/imageio)
add_subdirectory(src/plot)
add_subdirectory(src/env)
add_subdirectory(src/locnet)
add_subdirectory(src/nao)
add_subdirectory(src/nao_sim)
add_subdirectory(src/tasks)
# anv1::mpi, optional: evaluation over MPI ranks. Off, with a message, where MPI is not found.
option(ANV1_MPI "Build anv1::mpi and the CLI's --mpi when MPI is found" ON)
if(ANV1_MPI)
  find_package(${ANV1_FIND_MPI})                                          # mpi
  if(NOT MPI_CXX_FOUND)
    message(STATUS "anv1: MPI (C++) not found: building without anv1::mpi; --mpi will be refused")
    set(ANV1_MPI OFF)
  endif()
endif()
if(ANV1_MPI)
  add_subdirectory(src/mpi)
endif()
add_subdirectory(apps/anv1)
add_subdirectory(fuzz)  # libFuzzer targets; adds nothing unless the compiler is clang
if(ANV1_PYTHON)
  add_subdirectory(python)
endif()

if(ANV1_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ANV1_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# --- install and the CMake package -------------------------------------------------------------
install(DIRECTORY include/anv1 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/anv1/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/anv1)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/anv1/models)
anv1_package_components()  # ANV1_CONFIG_COMPONENTS, ANV1_CONFIG_FIND: what each component needs
configure_package_config_file(cmake/anv1Config.cmake.in ${PROJECT_BINARY_DIR}/anv1Config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/anv1)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/anv1ConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/anv1Config.cmake ${PROJECT_BINARY_DIR}/anv1ConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/anv1)
