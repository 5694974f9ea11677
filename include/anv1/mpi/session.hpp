#pragma once
/// \file The MPI process of anv1::mpi: MPI started once, its rank and size, the job ended on failure.

namespace anv1::mpi {

/// The MPI process: initialises MPI (thread level funneled: only the calling thread talks MPI, the
/// evaluation threads compute), finalises it on destruction. One per process.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ends every rank of the job with `code` (MPI_Abort); never returns.
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace anv1::mpi
