# The MPI evaluator's benchmark: an MPI program, run through run.sh (mpirun -np 2). Built with anv1::mpi.
if(TARGET anv1::mpi)
  add_executable(mpi_bench mpi_bench.cpp)
  target_link_libraries(mpi_bench PRIVATE anv1_warnings anv1::mpi anv1::flappy_task anv1::evolve nlohmann_json::nlohmann_json)
endif()
