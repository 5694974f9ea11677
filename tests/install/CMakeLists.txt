# The installed package as an outside project sees it: install once (a fixture), then build and run
# consumers against it: one that asks for everything, and on a machine where OpenCV, Box2D, MuJoCo
# and pkg-config cannot be found, ones that ask for the ANv1 core alone, for the head tasks alone, for
# the kinematic simulated NAO alone and (where anv1 is built with MPI) for anv1::mpi alone. Last, a
# project that adds anv1's source with add_subdirectory gets no anv1 tests or benchmarks.
set(ANV1_TEST_PREFIX ${PROJECT_BINARY_DIR}/test-install)
add_test(NAME install_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${ANV1_TEST_PREFIX}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
set_tests_properties(install_package PROPERTIES FIXTURES_SETUP anv1_installed LABELS "install;slow" TIMEOUT 300)

# anv1_consumer_test(<test> <folder> [HIDE <Pkg>...] [LABELS <label>...]): builds and runs the
# consumer project in <folder> against the installed package, with the HIDE packages unfindable.
set(ANV1_HIDDEN OpenCV box2d mujoco PkgConfig)  # everything but Eigen and Threads
function(anv1_consumer_test name folder)
  cmake_parse_arguments(C "" "" "HIDE;LABELS" ${ARGN})
  string(REPLACE ";" "," hide "${C_HIDE}")
  string(REPLACE "_" "-" build ${folder})
  set(labels install slow ${C_LABELS})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${folder}
            -DCBUILD=${PROJECT_BINARY_DIR}/test-${build} -DPREFIX=${ANV1_TEST_PREFIX}
            -DGENERATOR=${CMAKE_GENERATOR} -DHIDE_PACKAGES=${hide} -DSANITIZE=${ANV1_SANITIZE}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consume.cmake)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED anv1_installed LABELS "${labels}" TIMEOUT 300)
endfunction()

anv1_consumer_test(consume_all_components consumer)
anv1_consumer_test(consume_evolve_only consumer_evolve HIDE ${ANV1_HIDDEN})
# anv1::tasks without Box2D: the Flappy task, which needs it, is anv1::flappy_task.
anv1_consumer_test(consume_tasks_only consumer_tasks HIDE ${ANV1_HIDDEN})
# anv1::nao_sim without MuJoCo: the MuJoCo backend, which needs it, is anv1::nao_sim_mujoco.
anv1_consumer_test(consume_nao_sim_only consumer_nao_sim HIDE ${ANV1_HIDDEN})
if(TARGET anv1::mpi)
  # nosanitize: it starts MPI (left to the Release pass, like tests/mpi).
  anv1_consumer_test(consume_mpi_only consumer_mpi HIDE ${ANV1_HIDDEN} LABELS mpi nosanitize)
endif()

# anv1_configure_only_test(<test> <folder> TIMEOUT <s> [CASE <case>]): configures the project in <folder>
# (never built) in a fresh build folder, with anv1's source tree and the case handed on; the project's own
# checks are the test (configure_only.cmake).
function(anv1_configure_only_test name folder)
  cmake_parse_arguments(C "" "CASE;TIMEOUT" "" ${ARGN})
  set(case_arg "")
  if(C_CASE)
    set(case_arg -DCASE=${C_CASE})
  endif()
  string(REPLACE "_" "-" build ${name})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${folder} -DCBUILD=${PROJECT_BINARY_DIR}/test-${build}
            -DANV1_SOURCE_DIR=${PROJECT_SOURCE_DIR} ${case_arg} -DGENERATOR=${CMAKE_GENERATOR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_only.cmake)
  set_tests_properties(${name} PROPERTIES LABELS install TIMEOUT ${C_TIMEOUT})
endfunction()

# The package config's generated part, on made-up components: the text it writes, and its refusals of a
# third-party target it cannot find and of components out of order.
foreach(case ok unknown order)
  anv1_configure_only_test(package_components_${case} package_components CASE ${case} TIMEOUT 120)
endforeach()
set_tests_properties(package_components_unknown PROPERTIES
  PASS_REGULAR_EXPRESSION "component 'odd' links 'Unknown::Unknown', which")
set_tests_properties(package_components_order PROPERTIES
  PASS_REGULAR_EXPRESSION "component 'image' links 'base', which is registered after it")

# Which OpenCV the build takes (tools/setup-opencv.sh's when stamped, else the system's) and that the
# package config asks for the same one, on a stand-in OpenCV.
foreach(case stamped unstamped system)
  anv1_configure_only_test(opencv_choice_${case} opencv_choice CASE ${case} TIMEOUT 300)
endforeach()

# tools/setup-opencv.sh offline: the fallback named on one line, exit 0, an older build unstamped.
add_test(NAME setup_opencv_offline
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup_opencv_offline.sh ${PROJECT_SOURCE_DIR}/tools/setup-opencv.sh)
set_tests_properties(setup_opencv_offline PROPERTIES LABELS install TIMEOUT 120)

# anv1 as another project's subproject, from this source tree.
anv1_configure_only_test(subproject_has_no_tests subproject TIMEOUT 300)
