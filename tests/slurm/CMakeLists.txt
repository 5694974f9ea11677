# A one-node Slurm cluster of Debian's daemons on loopback, private to the test (label "slurm"):
# sbatch + srun --mpi=pmix, sbatch + mpirun and srun --mpi=pmix jobs of `anv1 flappy compare --mpi`
# over 2 tasks give the numbers of the run without MPI, and a cancelled job continues with --resume
# (docs/slurm.md). Configured with MPI only, like tests/mpi; labelled mpi too, so tools/test.sh's ASan
# pass (-LE "nosanitize|mpi") leaves it to the Release pass. Skips (77) when not root.
if(TARGET anv1::mpi AND TARGET anv1_cli)
  add_test(NAME anv1_slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:anv1_cli> ${CMAKE_CURRENT_BINARY_DIR}/work
      ${MPIEXEC_EXECUTABLE})
  set_tests_properties(anv1_slurm PROPERTIES LABELS "slurm;mpi" TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
