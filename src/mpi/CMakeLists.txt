# anv1::mpi: a generation's evaluation spread over MPI ranks (rank 0 runs the loop, the others serve), or
# whole runs handed to the ranks (run_jobs.hpp).
# Links MPI publicly: its header is private, but a static library's consumers link MPI's libraries.
add_library(anv1_mpi STATIC session.cpp mpi_config.cpp mpi_task.cpp run_jobs.cpp)
add_library(anv1::mpi ALIAS anv1_mpi)
set_target_properties(anv1_mpi PROPERTIES EXPORT_NAME mpi POSITION_INDEPENDENT_CODE ON)
target_link_libraries(anv1_mpi PUBLIC anv1::evolve MPI::MPI_CXX PRIVATE $<BUILD_INTERFACE:anv1_warnings>)
anv1_install_component(mpi anv1_mpi)
