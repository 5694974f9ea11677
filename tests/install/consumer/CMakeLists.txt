# A tiny outside project, built against the *installed* package: find_package(anv1 CONFIG) must give
# anv1::evolve and the other targets. The ctest installs into the build tree first.
cmake_minimum_required(VERSION 3.22)
project(anv1_consumer LANGUAGES CXX)
find_package(anv1 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE anv1::evolve anv1::plot)
