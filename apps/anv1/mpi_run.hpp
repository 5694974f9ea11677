#pragma once
/// \file `--mpi`: a command run as `mpirun -np N anv1 ... --mpi`. Rank 0 runs the command as usual (it
/// alone prints and writes); every other rank serves rank 0's evaluations (anv1::mpi) and stays silent.
/// Each generation is spread over the ranks (the same numbers at any rank count); compare and reproduce
/// run their runs one after another, each spread so.

#include <cstddef>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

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

/// Whether a command of `runs` runs given `mpi` hands whole runs to the ranks: --mpi, and at least as many
/// runs as ranks (fewer runs than ranks would leave ranks idle: their generations are spread instead).
/// Starts MPI (mpi_lead has, on rank 0). False without --mpi.
bool whole_runs_to_ranks(bool mpi, std::size_t runs);

/// One whole run of a command, for run_whole_runs: `kind` names the function that runs it
/// ("flappy-unit", "center-run", "track-run", "lifelong-seed"), `spec` its settings (for a head
/// command's run: {"options", "folder" relative to the command's, "threads"}), `inputs` the files under
/// the command's folder it continues from (relative names).
struct WholeRun {
  std::string kind;
  nlohmann::json spec;
  std::vector<std::string> inputs;
};

/// A head command's run folder `folder` (relative to the command's folder) as a whole run of `kind`
/// ("center-run", "track-run"): its options as config.json records them, the flags given (so that a
/// resume raises a recorded --generations) and the --threads config.json leaves out, and the files it
/// continues from.
template <class O>
WholeRun folder_whole_run(const std::string& kind, const O& options, const std::string& folder) {
  return {kind,
          {{"options", options}, {"given", options.given}, {"threads", options.threads}, {"folder", folder}},
          {folder + "/config.json", folder + "/generations.csv", folder + "/checkpoint.bin"}};
}

/// Runs a whole run into `dir` on this process (what rank 0 does with its share, and a worker rank in a
/// scratch folder of its own).
void run_whole_run(const std::string& kind, const nlohmann::json& spec, const std::filesystem::path& dir);

/// Rank 0: every run of `runs` over the ranks (anv1::mpi::run_jobs): rank 0 runs its share in `dir`, a
/// worker's files are written into `dir` as they arrive (summary.json last). `threads`: rank 0's cores,
/// `threads_per_run` those each run takes. `on_done(i)` after run i ends (progress). Returns summary.json's
/// "mpi": {ranks, mode "runs", runs_per_rank, rank_of_run, seconds_per_run, bytes_received}.
nlohmann::json run_whole_runs(const std::vector<WholeRun>& runs, const std::filesystem::path& dir, int threads,
                              int threads_per_run, const std::function<void(std::size_t)>& on_done = {});

/// run_whole_runs' "mpi" for the runs `handed` (the command's run i for hand-out k is handed[k]) of a
/// command's `total` runs: rank_of_run and seconds_per_run become lists over all `total` runs, in the
/// command's order, -1 and 0 for a run finished before this invocation (not handed out).
void per_command_run(nlohmann::json& mpi, const std::vector<std::size_t>& handed, std::size_t total);

/// Whether `e` is bad usage or bad input (the CLI's exit 2: UsageError, ConfigError, a model card that
/// is not one, a file that is not anv1's, or a rank's BadInput), not a failure at run time (exit 1).
bool is_bad_input(const std::exception& e);

/// Rank 0, for the line printed when the job is ended from outside (a rank died): the run folder whose
/// checkpoint --resume continues.
void mpi_note_run_folder(const std::string& dir);

/// main, after the command: `code` 0 ends the job normally (rank 0 releases the workers); after a
/// failure that left ranks waiting on each other it ends every rank (MPI_Abort with `code`). Returns
/// `code`; does nothing without --mpi.
int mpi_finish(int code);

}  // namespace anv1::cli
