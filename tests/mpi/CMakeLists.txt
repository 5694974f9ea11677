# The CLI under mpirun (label "mpi"): the same numbers at 1, 2 and 3 ranks as without MPI, every rank's
# share counted, and faults (a rank that throws, a rank killed) that end in bounded time with one line
# and a checkpoint --resume continues. Labelled nosanitize: MPI runs are left to the Release pass, since
# LeakSanitizer reports Open MPI's own allocations (tools/test.sh, README).
if(TARGET anv1::mpi AND TARGET anv1_cli)
  anv1_add_test(anv1_mpi_tests SOURCES mpi_cli_test.cpp plan_chunks_test.cpp LIBS anv1::mpi nlohmann_json::nlohmann_json
    LABELS "mpi;nosanitize")
  target_compile_definitions(anv1_mpi_tests PRIVATE ANV1_CLI="$<TARGET_FILE:anv1_cli>"
    ANV1_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(anv1_mpi_tests anv1_cli)
endif()
