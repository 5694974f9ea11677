# The installed package as an outside project sees it: install once (a fixture), then build and run
# consumers against it: one that asks for everything, one that asks for the ANv1 core alone on a
# machine where OpenCV, Box2D, MuJoCo and pkg-config cannot be found, and (where anv1 is built with MPI)
# one that asks for anv1::mpi alone on such a machine.
set(ANV1_TEST_PREFIX ${PROJECT_BINARY_DIR}/test-install)
add_test(NAME install_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${ANV1_TEST_PREFIX}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
set_tests_properties(install_package PROPERTIES FIXTURES_SETUP anv1_installed LABELS "install;slow" TIMEOUT 300)

add_test(NAME consume_all_components
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCBUILD=${PROJECT_BINARY_DIR}/test-consumer
          -DPREFIX=${ANV1_TEST_PREFIX} -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/consume.cmake)
set_tests_properties(consume_all_components PROPERTIES FIXTURES_REQUIRED anv1_installed LABELS "install;slow"
  TIMEOUT 300)

add_test(NAME consume_evolve_only
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer_evolve
          -DCBUILD=${PROJECT_BINARY_DIR}/test-consumer-evolve -DPREFIX=${ANV1_TEST_PREFIX}
          -DGENERATOR=${CMAKE_GENERATOR} -DHIDE_PACKAGES=OpenCV,box2d,mujoco,PkgConfig -P ${CMAKE_CURRENT_SOURCE_DIR}/consume.cmake)
set_tests_properties(consume_evolve_only PROPERTIES FIXTURES_REQUIRED anv1_installed LABELS "install;slow"
  TIMEOUT 300)

if(TARGET anv1::mpi)
  add_test(NAME consume_mpi_only
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer_mpi
            -DCBUILD=${PROJECT_BINARY_DIR}/test-consumer-mpi -DPREFIX=${ANV1_TEST_PREFIX}
            -DGENERATOR=${CMAKE_GENERATOR} -DHIDE_PACKAGES=OpenCV,box2d,mujoco,PkgConfig
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consume.cmake)
  # nosanitize: it starts MPI (left to the Release pass, like tests/mpi).
  set_tests_properties(consume_mpi_only PROPERTIES FIXTURES_REQUIRED anv1_installed LABELS "install;slow;mpi;nosanitize"
    TIMEOUT 300)
endif()

# The package config's generated part, on made-up components (configure only): the text it writes,
# and its refusals of a third-party target it cannot find and of components out of order.
foreach(case ok unknown order)
  add_test(NAME package_components_${case}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package_components
            -DCBUILD=${PROJECT_BINARY_DIR}/test-package-components-${case}
            -DANV1_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCASE=${case} -DGENERATOR=${CMAKE_GENERATOR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_only.cmake)
  set_tests_properties(package_components_${case} PROPERTIES LABELS install TIMEOUT 120)
endforeach()
set_tests_properties(package_components_unknown PROPERTIES
  PASS_REGULAR_EXPRESSION "component 'odd' links 'Unknown::Unknown', which")
set_tests_properties(package_components_order PROPERTIES
  PASS_REGULAR_EXPRESSION "component 'image' links 'base', which is registered after it")
