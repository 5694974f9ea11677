#pragma once
// A worker rank's side of run_jobs (internal): serve() hands it the whole-run messages, and polls it
// for runs that have ended.

#include <memory>
#include <vector>

#include "anv1/mpi/run_jobs.hpp"
#include "wire.hpp"

namespace anv1::mpi {

class RunSlots {
 public:
  /// `threads`: this rank's cores for runs; `rank`: this rank (for the test faults).
  RunSlots(RunFactory factory, int threads, const wire::Fault& fault, int rank);
  /// Runs still going are abandoned (detached): the process is ending after a failure.
  ~RunSlots();
  RunSlots(const RunSlots&) = delete;
  RunSlots& operator=(const RunSlots&) = delete;

  /// kTagRunsOpen: answers rank 0 with this rank's slot count for the batch's threads per run.
  void open(wire::Reader& message);
  /// kTagRun: starts the run on a thread of its own.
  void start(wire::Reader& message);
  /// Sends the files of every run that has ended; rethrows the first run's exception. While runs go on,
  /// says so to rank 0 every `alive_every_s` of the batch (kTagRunsAlive), so that a rank that hangs is
  /// told from one whose runs are long.
  void poll();

 private:
  struct Running;
  RunFactory factory_;
  int threads_;
  wire::Fault fault_;
  int rank_;
  int received_ = 0;
  std::vector<std::unique_ptr<Running>> running_;
  double alive_every_s_ = 1.0;
  wire::Clock::time_point last_sent_ = wire::Clock::now();
};

}  // namespace anv1::mpi
