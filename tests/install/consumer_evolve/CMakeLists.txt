# An outside project that uses the ANv1 core alone: find_package(anv1 COMPONENTS evolve) must need
# Eigen and Threads and nothing else. The test configures it with OpenCV, Box2D, MuJoCo and pkg-config
# disabled; the checks below prove they really are absent, and that no other component was loaded.
cmake_minimum_required(VERSION 3.22)
project(anv1_consumer_evolve LANGUAGES CXX)

foreach(pkg OpenCV box2d mujoco PkgConfig)
  find_package(${pkg} QUIET)
  if(${pkg}_FOUND)
    message(FATAL_ERROR "${pkg} was found: this test must run with CMAKE_DISABLE_FIND_PACKAGE_${pkg}=ON")
  endif()
endforeach()

find_package(anv1 CONFIG REQUIRED COMPONENTS evolve)

foreach(t anv1::imageio anv1::plot anv1::flappy anv1::head anv1::locnet anv1::nao anv1::nao_sim anv1::tasks
          opencv_core box2d::box2d mujoco::mujoco PkgConfig::OSMESA)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(anv1 COMPONENTS evolve) defined ${t}")
  endif()
endforeach()
if(NOT TARGET anv1::evolve OR NOT TARGET anv1::core)
  message(FATAL_ERROR "anv1::evolve or anv1::core is missing")
endif()

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anv1::evolve)
