#pragma once
/// \file `--mpi`: a command run as `mpirun -np N anv1 ... --mpi`. Rank 0 runs the command as usual (it
/// alone prints and writes); every other rank serves rank 0's evaluations (anv1::mpi) and stays silent.
/// Each generation is spread over the ranks (the same numbers at any rank count); compare and reproduce
/// run their runs one after another, each spread so.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include <CLI/CLI.hpp>

#include "anv1/evolve/partitioned_task.hpp"

namespace anv1::cli {

/// Whether this process must stay silent: an MPI rank other than 0 (read from the launcher's
/// environment, so it holds before MPI starts, e.g. for a parse error every rank makes).
bool silent_rank(int argc, char** argv);

/// Why this process must not run `argv`'s command, or "": started by mpirun with several ranks but
/// without --mpi, every rank would run the whole command into the same folder.
std::string mpirun_without_mpi(int argc, char** argv);

/// For a command given --mpi: a UsageError in a build without MPI; otherwise starts MPI (once). On
/// rank 0 returns true: the command goes on. On the other ranks serves rank 0 until the job is done,
/// then returns false: the command returns at once. `threads`: the rank's --threads (0 = all cores).
bool mpi_lead(int threads);

/// Rank 0's Task for `local`: `local` itself without --mpi, else `local` spread over the ranks; the
/// worker ranks build their copy from `kind` ("flappy": FlappyTrainOptions, "center": CenterOptions)
/// and `spec` (those options as config.json writes them).
class CommandTask {
 public:
  CommandTask(bool mpi, PartitionedTask& local, const std::string& kind, const nlohmann::json& spec);
  ~CommandTask();
  Task& task();
  /// summary.json's "mpi": {ranks, balance, evaluations_per_rank, bytes, seconds}; null without --mpi.
  nlohmann::json summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PartitionedTask& local_;
};

/// Rank 0, for the line printed when the job is ended from outside (a rank died): the run folder whose
/// checkpoint --resume continues.
void mpi_note_run_folder(const std::string& dir);

/// main, after the command: `code` 0 ends the job normally (rank 0 releases the workers); after a
/// failure that left ranks waiting on each other it ends every rank (MPI_Abort with `code`). Returns
/// `code`; does nothing without --mpi.
int mpi_finish(int code);

}  // namespace anv1::cli
