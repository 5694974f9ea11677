# An outside project that asks for anv1::mpi alone (on a machine without OpenCV, Box2D, MuJoCo or
# pkg-config): the component finds MPI and the evolve core, nothing else.
cmake_minimum_required(VERSION 3.22)
project(anv1_consumer_mpi LANGUAGES CXX)
find_package(anv1 CONFIG REQUIRED COMPONENTS mpi)
if(TARGET anv1::flappy OR TARGET anv1::head)
  message(FATAL_ERROR "COMPONENTS mpi loaded more than mpi and what it needs")
endif()
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anv1::mpi)
