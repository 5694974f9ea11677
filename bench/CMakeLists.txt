# Benchmarks print JSON with a reference measured in the same run. Not run by ctest (tests/bench checks
# only their command lines). support/ holds what they share: the playing genomes, the argument checks.
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)
file(GLOB ANV1_BENCH_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${ANV1_BENCH_DIRS})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
