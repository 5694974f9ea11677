# One GoogleTest binary per module (a folder each), registered with ctest through gtest_discover_tests.
# Labels: "slow" for tests over a few seconds, "python" for tests that need the .venv peers.
function(anv1_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE anv1_warnings GTest::gtest_main ${T_LIBS})
  # The tests' own code at the CLI's level (the top CMakeLists.txt says why).
  target_compile_options(${name} PRIVATE $<$<NOT:$<CONFIG:Debug>>:${ANV1_ORCHESTRATION_OPT}>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})  # support/*.hpp
  target_compile_definitions(${name} PRIVATE ANV1_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ANV1_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

file(GLOB ANV1_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${ANV1_TEST_DIRS})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
