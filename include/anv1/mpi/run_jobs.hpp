#pragma once
/// \file Whole runs over MPI ranks (anv1::mpi): for a sweep of many independent runs (seeds, algorithms,
/// starts), each rank runs whole runs one after another, which wastes nothing on a generation too small to
/// spread (MpiTask's case: a 15-individual generation cannot be cut into 64 parts).
///
/// Rank 0 keeps the list. It runs some of the runs itself, in the run's own folder, on its run threads;
/// it sends the others to the worker ranks, each as its settings and the files it continues from; a worker
/// runs it (with its own RunFactory, wherever that puts the files) and returns every file the run wrote,
/// which rank 0 hands to the caller to write. So rank 0 alone writes the run folder, as it does for
/// MpiTask, and a run's numbers are the single-process run's: the same code runs it, from the same
/// settings and files, on whichever rank.
///
/// Runs are handed out as ranks free a slot, in the list's order (the longest first balances best). A
/// rank has `threads / threads_per_run` slots (at least one): its --threads cores, each run using
/// `threads_per_run` of them.
///
/// Faults: a run that throws on a worker is sent to rank 0, which throws it as RankError ("rank 1: ...",
/// errors.hpp; a BadInput there stays bad input); a run that throws on rank 0 is rethrown there. The
/// caller then ends the job (Session::abort). A rank that dies is ended by the MPI runtime; every run
/// whose files had reached rank 0 is kept, so `--resume` runs only the rest. A rank that hangs: a worker
/// says it is alive while its runs go on (however long they take), and one that holds runs and has said
/// nothing for `stall_timeout_s` makes rank 0 throw.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "anv1/mpi/errors.hpp"
#include "anv1/mpi/session.hpp"

namespace anv1::mpi {

/// A file of a run, by its path relative to the run's folder ('/'-separated).
struct RunFile {
  std::string name;
  std::string bytes;
};

/// One whole run: what a worker rank needs to run it.
struct RunJob {
  std::string kind;             ///< which run it is, for the worker's RunFactory
  std::string spec;             ///< its settings, as text (the CLI sends JSON)
  std::vector<RunFile> inputs;  ///< the files it continues from (an interrupted run's CSV and checkpoint)
};

/// A worker rank runs `job` to its end and returns every file the run wrote. Called on a run thread of
/// the worker (several at once when the rank has several slots).
using RunFactory = std::function<std::vector<RunFile>(const RunJob& job)>;

/// Where the runs went.
struct RunStats {
  std::vector<int> runs_per_rank;  ///< runs each rank ran (rank 0's own first)
  std::vector<int> rank_of_run;    ///< per job, the rank that ran it
  std::vector<double> seconds_of_run;  ///< per job, wall seconds from hand-out to its files on rank 0
  long long bytes_received = 0;    ///< files returned to rank 0
  double seconds = 0;              ///< wall seconds of run_jobs
};

/// Rank 0: runs every job of `jobs`, on every rank, and returns when all have ended. `run_here(i)` runs
/// job i on rank 0 (in its folder), on one of rank 0's run threads, from a copy of the function: what it
/// refers to must outlive the process's runs (own it, e.g. by a shared_ptr). On the calling thread,
/// `arrived(i, files)` receives the files a worker's run of job i wrote, and `on_done(i)` follows the end
/// of every run. `threads`: rank 0's cores for runs; each run takes `threads_per_run` of them (every
/// rank's slot count is its own cores over this). The first failure is thrown at once: a worker's as
/// RankError, rank 0's own run's, `arrived`'s or MPI's as they are, a stalled worker's as
/// std::runtime_error ("rank 1 holding runs sent nothing for 600 s; the job is ended"). The caller then
/// ends the job (the runs still going on rank 0's threads end with the process).
RunStats run_jobs(const Session& session, const std::vector<RunJob>& jobs, int threads, int threads_per_run,
                  const std::function<void(std::size_t index)>& run_here,
                  const std::function<void(std::size_t index, std::vector<RunFile> files)>& arrived,
                  const std::function<void(std::size_t index)>& on_done = {}, double stall_timeout_s = 600.0);

}  // namespace anv1::mpi
