# The robustness suite (label "robustness"): one case per way a user can break the CLI or the library,
# each asserting the exit code, a one-line message, and that nothing the user had was lost or changed.
# Every *_test.cpp here joins the one binary; new commands and flags add their cases in a file here.
file(GLOB ANV1_ROBUSTNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET anv1_cli AND ANV1_ROBUSTNESS_SOURCES)
  anv1_add_test(anv1_robustness_tests SOURCES ${ANV1_ROBUSTNESS_SOURCES}
    LIBS anv1::evolve anv1::tasks anv1::flappy_task anv1::imageio anv1::nao anv1::nao_sim nlohmann_json::nlohmann_json OpenSSL::Crypto
    LABELS robustness)
  target_compile_definitions(anv1_robustness_tests PRIVATE ANV1_CLI="$<TARGET_FILE:anv1_cli>")
  add_dependencies(anv1_robustness_tests anv1_cli)
  if(TARGET anv1::mpi)  # the --mpi cases: runs without mpirun, or the refusal of a build without MPI
    target_compile_definitions(anv1_robustness_tests PRIVATE ANV1_CLI_HAS_MPI=1)
  endif()
endif()
