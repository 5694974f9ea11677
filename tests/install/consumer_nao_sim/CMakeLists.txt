# An outside project that serves the kinematic simulated NAO: find_package(anv1 COMPONENTS nao_sim)
# must need the NAOqi client and nothing else, MuJoCo least of all (the MuJoCo backend is
# anv1::nao_sim_mujoco). The test configures it with MuJoCo, pkg-config (OSMesa), OpenCV and Box2D
# disabled; the checks below prove they really are absent, and that no other component was loaded.
cmake_minimum_required(VERSION 3.22)
project(anv1_consumer_nao_sim LANGUAGES CXX)
include(${CMAKE_CURRENT_LIST_DIR}/../consumer_checks.cmake)

anv1_expect_unfindable(mujoco PkgConfig OpenCV box2d)
find_package(anv1 CONFIG REQUIRED COMPONENTS nao_sim)
anv1_expect_no_targets("find_package(anv1 COMPONENTS nao_sim)"
  anv1::head anv1::nao_sim_mujoco anv1::imageio anv1::env anv1::flappy anv1::evolve anv1::tasks
  mujoco::mujoco PkgConfig::OSMESA opencv_core box2d::box2d)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anv1::nao_sim)
