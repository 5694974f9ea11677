# An outside project that uses the head tasks alone: find_package(anv1 COMPONENTS tasks) must need
# the evolve core and nothing else, Box2D least of all (the Flappy task is anv1::flappy_task). The test
# configures it with OpenCV, Box2D, MuJoCo and pkg-config disabled; the checks below prove they really
# are absent, and that no other component was loaded.
cmake_minimum_required(VERSION 3.22)
project(anv1_consumer_tasks LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../consumer_checks.cmake)

anv1_expect_unfindable(OpenCV box2d mujoco PkgConfig)
find_package(anv1 CONFIG REQUIRED COMPONENTS tasks)
anv1_expect_no_targets("find_package(anv1 COMPONENTS tasks)"
  anv1::imageio anv1::flappy anv1::flappy_task anv1::head anv1::env anv1::locnet anv1::nao anv1::nao_sim
  box2d::box2d mujoco::mujoco opencv_core PkgConfig::OSMESA)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anv1::tasks)
