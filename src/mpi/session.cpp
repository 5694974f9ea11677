// Session: MPI_Init_thread (funneled) and MPI_Finalize, one per process.
#include "anv1/mpi/session.hpp"

#include <mpi.h>

#include <cstdlib>
#include <stdexcept>

namespace anv1::mpi {

Session::Session(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI does not provide MPI_THREAD_FUNNELED, which threads inside a rank need");
  }
  // Errors come back as codes, which MpiTask and serve turn into exceptions (then our line, the end).
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

void Session::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; this is for the compiler and odd implementations
}

}  // namespace anv1::mpi
