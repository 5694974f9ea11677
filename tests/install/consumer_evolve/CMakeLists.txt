# An outside project that uses the ANv1 core alone: find_package(anv1 COMPONENTS evolve) must need
# Eigen and Threads and nothing else. The test configures it with OpenCV, Box2D, MuJoCo and pkg-config
# disabled; the checks below prove they really are absent, and that no other component was loaded.
cmake_minimum_required(VERSION 3.22)
project(anv1_consumer_evolve LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../consumer_checks.cmake)

anv1_expect_unfindable(OpenCV box2d mujoco PkgConfig)
find_package(anv1 CONFIG REQUIRED COMPONENTS evolve)
anv1_expect_no_targets("find_package(anv1 COMPONENTS evolve)"
  anv1::imageio anv1::plot anv1::flappy anv1::head anv1::locnet anv1::nao anv1::nao_sim anv1::nao_sim_mujoco
  anv1::tasks anv1::flappy_task opencv_core box2d::box2d mujoco::mujoco PkgConfig::OSMESA)
if(NOT TARGET anv1::evolve OR NOT TARGET anv1::core)
  message(FATAL_ERROR "anv1::evolve or anv1::core is missing")
endif()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anv1::evolve)
