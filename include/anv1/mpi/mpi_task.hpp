#pragma once
/// \file Evaluation of a generation over MPI ranks (anv1::mpi): rank 0 runs Evolution and the strategy
/// with an MpiTask; every other rank runs serve() until rank 0 stops it.
///
/// Per generation, rank 0 sends each rank chunks of the population (the genome columns, with their
/// indices, generation and seed); a rank evaluates a chunk with its own local PartitionedTask (on its own
/// thread pool) and returns one record per individual; rank 0 places the records by index and combines
/// them with the task's own combine(). Since a PartitionedTask's records do not depend on the subset an
/// individual is evaluated in, the Evaluation is the single-process one at any rank count, chunking and
/// balance.
///
/// Faults: an exception on a worker rank is sent to rank 0, which throws it as a RankError ("rank 1: ...",
/// errors.hpp); a rank that stops answering for `stall_timeout_s` makes rank 0 throw too. The caller then
/// ends the job (Session::abort). A rank that dies is ended by the MPI runtime (mpirun kills the job).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/partitioned_task.hpp"
#include "anv1/mpi/mpi_config.hpp"
#include "anv1/mpi/run_jobs.hpp"
#include "anv1/mpi/session.hpp"

namespace anv1::mpi {

/// What the ranks exchanged and did, summed over the task's generations.
struct MpiStats {
  std::vector<long long> evaluations_per_rank;  ///< individuals each rank evaluated
  long long bytes_sent = 0;                     ///< by rank 0: genomes and headers
  long long bytes_received = 0;                 ///< by rank 0: records
  long long chunks_sent = 0;                    ///< work messages rank 0 sent
  double evaluate_seconds = 0;                  ///< rank 0's wall time inside evaluate()
  double local_seconds = 0;                     ///< of it, rank 0 evaluating its own chunks
  int generations = 0;
};

/// Rank 0's Task: evaluates each generation over every rank of the session. `kind` and `spec` tell the
/// worker ranks' factory (serve) how to build the same local task; `local` evaluates rank 0's chunks.
/// Not thread-safe: one evaluate() at a time, from the thread that made the Session.
class MpiTask : public Task {
 public:
  MpiTask(const Session& session, PartitionedTask& local, std::string kind, std::string spec, MpiConfig config = {});
  /// Tells the workers to drop their copy of the task.
  ~MpiTask() override;
  MpiTask(const MpiTask&) = delete;
  MpiTask& operator=(const MpiTask&) = delete;

  Evaluation evaluate(const Population& population, const EvalContext& ctx) override;
  const MpiStats& stats() const { return stats_; }
  const MpiConfig& config() const { return config_; }

 private:
  const Session& session_;
  PartitionedTask& local_;
  MpiConfig config_;
  std::uint32_t id_;
  MpiStats stats_;
};

/// Builds a worker rank's local task from an MpiTask's kind and spec.
using TaskFactory = std::function<std::unique_ptr<PartitionedTask>(const std::string& kind, const std::string& spec)>;

/// A worker rank (rank != 0): evaluates what rank 0 sends (MpiTask's chunks, on a pool of `threads`; whole
/// runs of run_jobs, with `run_factory`, as many at once as `threads` allows) until rank 0 says stop (then
/// returns). An exception while building or evaluating a task, or in a run, is reported to rank 0 (which
/// ends the job) and rethrown. `fault`, for tests, is ANV1_MPI_TEST_FAULT's value:
/// "throw:rank=R:generation=G" or "kill:rank=R:generation=G" makes rank R throw, or die of SIGKILL, on
/// receiving generation G's work; "throw|kill:rank=R:run=K" on receiving its K-th whole run (0-based),
/// and "stop:rank=R:run=K" makes it hang there (SIGSTOP).
void serve(const Session& session, const TaskFactory& factory, int threads, const std::string& fault = "",
           const RunFactory& run_factory = {});

/// Whether the ranks are in step: no evaluation under way and no rank failed, so that stop_workers ends
/// the job normally even after rank 0 failed (e.g. a refused option); otherwise only Session::abort can.
bool quiescent();

/// Rank 0: tells every worker rank to return from serve(). Call once, after the last MpiTask is done.
void stop_workers(const Session& session);

}  // namespace anv1::mpi
