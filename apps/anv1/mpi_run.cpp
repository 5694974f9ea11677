// `--mpi`: rank 0 runs the command, the other ranks serve its evaluations (anv1::mpi).
#include "mpi_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>

#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "center.hpp"
#include "track.hpp"
#include "cli.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"
#include "lifelong.hpp"
#include "anv1/core/binary.hpp"
#include "anv1/core/files.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/locnet/locnet.hpp"
#ifdef ANV1_HAVE_MPI
#include "anv1/mpi/mpi_task.hpp"
#include "anv1/mpi/errors.hpp"
#include "anv1/mpi/run_jobs.hpp"
#endif

namespace anv1::cli {

namespace fs = std::filesystem;

namespace {

// The launcher's rank variables (Open MPI, PMIx, MPICH/PMI, Slurm's srun).
std::optional<int> launcher_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  return std::nullopt;
}

#ifdef ANV1_HAVE_MPI
std::unique_ptr<mpi::Session> g_session;
bool g_served = false;  // a worker rank that has served: the command returns at once
volatile std::sig_atomic_t g_aborting = 0;
char g_ended_line[1024] = "anv1: error: the MPI job was ended from outside (a rank died, or mpirun was stopped)\n";

// mpirun ends the other ranks with SIGTERM when one dies: rank 0 says so in one line of ours.
extern "C" void on_job_ended(int) {
  if (!g_aborting) {
    ssize_t w = write(STDERR_FILENO, g_ended_line, std::strlen(g_ended_line));
    (void)w;
  }
  _exit(1);
}

mpi::MpiConfig mpi_config() {
  mpi::MpiConfig c;
  // Operational knobs for a cluster (and the tests): neither changes a number, only who computes when.
  if (const char* b = std::getenv("ANV1_MPI_BALANCE")) c.balance = mpi::parse_balance(b);
  if (const char* t = std::getenv("ANV1_MPI_STALL_TIMEOUT")) c.stall_timeout_s = std::atof(t);
  c.validate();
  return c;
}

// A worker rank's copy of rank 0's task, from the options rank 0 resolved.
std::unique_ptr<PartitionedTask> worker_task(const std::string& kind, const std::string& spec, int threads) {
  const nlohmann::json j = nlohmann::json::parse(spec);
  if (kind == "flappy") {
    FlappyTrainOptions o = j.get<FlappyTrainOptions>();
    const FlappyRun run = flappy_run(o, 1);
    return std::make_unique<FlappyTask>(run.game, run.shape);
  }
  if (kind == "center") return make_center_task(j.get<CenterOptions>(), threads);
  if (kind == "track") return make_track_task(j.get<TrackOptions>(), threads);
  return nullptr;
}

// Every file under `dir` (recursively, by '/'-separated relative name), but no atomic-write temporary.
std::vector<mpi::RunFile> files_under(const fs::path& dir) {
  std::vector<mpi::RunFile> files;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    if (!it->is_regular_file() || it->path().filename().string().front() == '.') continue;
    files.push_back({fs::relative(it->path(), dir).generic_string(), read_file(it->path())});
  }
  return files;
}

// A worker rank's whole run: in a scratch folder of its own (node-local), seeded with the files rank 0
// sent, removed once the files the run wrote are read.
std::vector<mpi::RunFile> worker_whole_run(const mpi::RunJob& job) {
  static std::atomic<int> runs{0};
  const fs::path scratch = fs::temp_directory_path() / ("anv1-run-" + std::to_string(::getpid()) + "-" +
                                                         std::to_string(runs++));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{scratch};
  for (const mpi::RunFile& f : job.inputs) {
    const fs::path p = scratch / f.name;
    fs::create_directories(p.parent_path());
    atomic_write_file(p, f.bytes);
  }
  const nlohmann::json spec = nlohmann::json::parse(job.spec);
  // A message names rank 0's folder, not this scratch one, and keeps its kind: bad input stays exit 2.
  const std::string here = scratch.string(), there = spec.value("rank0_dir", here);
  auto on_rank0 = [&](std::string what) {
    for (std::size_t at = what.find(here); at != std::string::npos; at = what.find(here, at + there.size()))
      what.replace(at, here.size(), there);
    return what;
  };
  SilentRuns silent;
  try {
    run_whole_run(job.kind, spec, scratch);
  } catch (const std::exception& e) {
    if (is_bad_input(e)) throw mpi::BadInput(on_rank0(e.what()));
    throw std::runtime_error(on_rank0(e.what()));
  }
  return files_under(scratch);
}
#endif

}  // namespace


std::string mpirun_without_mpi(int argc, char** argv) {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");  // Open MPI's launcher; not Slurm's, set for any step
  if (!size || std::atoi(size) < 2) return "";
  for (int i = 1; i < argc; ++i)
    for (const char* f : {"--mpi", "--help", "-h", "--version"})
      if (std::strcmp(argv[i], f) == 0) return "";
  return "started by mpirun with " + std::string(size) +
         " ranks but without --mpi: every rank would run the whole command; add --mpi (flappy train, flappy "
         "compare, center, track, lifelong, reproduce) or run it without mpirun";
}

bool silent_rank(int argc, char** argv) {
  bool mpi = false;
  for (int i = 1; i < argc; ++i) mpi = mpi || std::strcmp(argv[i], "--mpi") == 0;
  const std::optional<int> r = launcher_rank();
  return (mpi || !mpirun_without_mpi(argc, argv).empty()) && r && *r != 0;
}

#ifdef ANV1_HAVE_MPI

bool mpi_lead(int threads) {
  if (g_served) return false;
  if (!g_session) {
    g_session = std::make_unique<mpi::Session>(nullptr, nullptr);
    if (g_session->rank() == 0 && g_session->size() > 1) std::signal(SIGTERM, on_job_ended);
  }
  if (g_session->rank() == 0) return true;
  const char* fault = std::getenv("ANV1_MPI_TEST_FAULT");
  const int t = resolve_threads(threads);
  mpi::serve(*g_session, [t](const std::string& kind, const std::string& spec) { return worker_task(kind, spec, t); },
             t, fault ? fault : "", worker_whole_run);
  g_served = true;
  return false;
}

struct CommandTask::Impl {
  std::unique_ptr<mpi::MpiTask> task;
};

CommandTask::CommandTask(bool mpi, PartitionedTask& local, const std::string& kind, const nlohmann::json& spec)
    : impl_(std::make_unique<Impl>()), local_(local) {
  if (mpi) {
    if (!g_session) throw std::logic_error("CommandTask: --mpi without mpi_lead");
    impl_->task = std::make_unique<mpi::MpiTask>(*g_session, local, kind, spec.dump(), mpi_config());
  }
}

Task& CommandTask::task() { return impl_->task ? static_cast<Task&>(*impl_->task) : local_; }

nlohmann::json CommandTask::summary() const {
  if (!impl_->task) return nullptr;
  const mpi::MpiStats& s = impl_->task->stats();
  return {{"ranks", g_session->size()},
          {"balance", mpi::balance_name(impl_->task->config().balance)},
          {"evaluations_per_rank", s.evaluations_per_rank},
          {"bytes_sent_by_rank_0", s.bytes_sent},
          {"bytes_received_by_rank_0", s.bytes_received},
          {"evaluation_seconds", s.evaluate_seconds},
          {"rank_0_evaluating_seconds", s.local_seconds}};
}

void mpi_note_run_folder(const std::string& dir) {
  static bool noted = false;  // the command's own folder, not a nested run's (reproduce's experiments)
  if (noted) return;
  noted = true;
  std::snprintf(g_ended_line, sizeof g_ended_line,
                "anv1: error: the MPI job was ended from outside (a rank died, or mpirun was stopped); %s keeps "
                "the last complete generation: continue with --resume %s\n",
                dir.c_str(), dir.c_str());
}

int mpi_finish(int code) {
  if (!g_session) return code;
  if (code != 0 && g_session->size() > 1 && (g_session->rank() != 0 || !mpi::quiescent())) {
    // Ranks may hold work or wait on each other: end them all (our line is already on stderr).
    g_aborting = 1;
    g_session->abort(code);
  }
  if (code != 0 && !mpi::quiescent()) {
    // One rank, with runs still going on its run threads: end before they meet the process's teardown.
    std::fflush(nullptr);
    std::_Exit(code);
  }
  if (g_session->rank() == 0) mpi::stop_workers(*g_session);
  g_session.reset();  // MPI_Finalize
  return code;
}

bool whole_runs_to_ranks(bool mpi, std::size_t runs) {
  return mpi && g_session && runs >= static_cast<std::size_t>(g_session->size());
}

// The files of a run in the order rank 0 writes them: config.json first (a folder run is one once it is
// there: --resume continues it), summary.json last (it is finished once that is there).
void order_for_writing(std::vector<mpi::RunFile>& files) {
  auto place = [](const mpi::RunFile& f) {
    const fs::path name = fs::path(f.name).filename();
    return name == "config.json" ? 0 : name == "summary.json" ? 2 : 1;
  };
  std::stable_sort(files.begin(), files.end(),
                   [&](const mpi::RunFile& a, const mpi::RunFile& b) { return place(a) < place(b); });
}

nlohmann::json run_whole_runs(const std::vector<WholeRun>& runs, const fs::path& dir, int threads, int threads_per_run,
                              const std::function<void(std::size_t)>& on_done) {
  if (!g_session) throw std::logic_error("run_whole_runs: --mpi without mpi_lead");
  // Rank 0's run threads own what they read: a run abandoned after a failure never reaches into this frame.
  auto mine = std::make_shared<std::vector<WholeRun>>(runs);
  std::vector<mpi::RunJob> jobs;
  for (WholeRun& r : *mine) {
    r.spec["rank0_dir"] = dir.string();  // for a worker's messages
    mpi::RunJob j{r.kind, r.spec.dump(), {}};
    for (const std::string& name : r.inputs)
      if (fs::is_regular_file(dir / name)) j.inputs.push_back({name, read_file(dir / name)});
    jobs.push_back(std::move(j));
  }
  mpi::RunStats st;
  try {
    st = mpi::run_jobs(
        *g_session, jobs, threads, threads_per_run,
        [mine, dir](std::size_t i) {
          SilentRuns silent;
          run_whole_run((*mine)[i].kind, (*mine)[i].spec, dir);
        },
        [&](std::size_t i, std::vector<mpi::RunFile> files) {
          order_for_writing(files);
          for (const mpi::RunFile& f : files) {
            const fs::path rel = fs::path(f.name).lexically_normal();
            if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
              throw std::runtime_error("run " + std::to_string(i) + " returned a file outside its folder: " + f.name);
            fs::create_directories((dir / rel).parent_path());
            atomic_write_file(dir / rel, f.bytes);
          }
        },
        on_done, mpi_config().stall_timeout_s);
  } catch (const mpi::RankError& e) {
    if (e.bad_input()) throw UsageError(e.what());
    throw;
  }
  return {{"ranks", g_session->size()},
          {"mode", "runs"},
          {"runs_per_rank", st.runs_per_rank},
          {"rank_of_run", st.rank_of_run},
          {"seconds_per_run", st.seconds_of_run},
          {"bytes_received_by_rank_0", st.bytes_received},
          {"seconds", st.seconds}};
}

#else  // a build without MPI

bool mpi_lead(int) {
  throw UsageError("--mpi: this anv1 was built without MPI (install Open MPI, e.g. libopenmpi-dev, and rebuild)");
}

struct CommandTask::Impl {};
CommandTask::CommandTask(bool mpi, PartitionedTask& local, const std::string&, const nlohmann::json&)
    : impl_(std::make_unique<Impl>()), local_(local) {
  if (mpi) (void)mpi_lead(0);
}
Task& CommandTask::task() { return local_; }
nlohmann::json CommandTask::summary() const { return nullptr; }
void mpi_note_run_folder(const std::string&) {}
int mpi_finish(int code) { return code; }
bool whole_runs_to_ranks(bool, std::size_t) { return false; }
nlohmann::json run_whole_runs(const std::vector<WholeRun>&, const fs::path&, int, int,
                              const std::function<void(std::size_t)>&) {
  throw std::logic_error("run_whole_runs: a build without MPI");
}

#endif

void per_command_run(nlohmann::json& mpi, const std::vector<std::size_t>& handed, std::size_t total) {
  std::vector<int> ranks(total, -1);
  std::vector<double> seconds(total, 0.0);
  for (std::size_t k = 0; k < handed.size(); ++k) {
    ranks[handed[k]] = mpi.at("rank_of_run").at(k).get<int>();
    seconds[handed[k]] = mpi.at("seconds_per_run").at(k).get<double>();
  }
  mpi["rank_of_run"] = ranks;
  mpi["seconds_per_run"] = seconds;
}

CommandTask::~CommandTask() = default;

bool is_bad_input(const std::exception& e) {
#ifdef ANV1_HAVE_MPI
  if (const auto* r = dynamic_cast<const mpi::RankError*>(&e)) return r->bad_input();
#endif
  return dynamic_cast<const UsageError*>(&e) || dynamic_cast<const ConfigError*>(&e) ||
         dynamic_cast<const locnet::ModelCardError*>(&e) || dynamic_cast<const FormatError*>(&e);
}

void run_whole_run(const std::string& kind, const nlohmann::json& spec, const fs::path& dir) {
  if (kind == "flappy-unit") return run_compare_unit(spec, dir);
  if (kind == "lifelong-seed") return run_lifelong_seed(spec, dir);
  // A whole run folder of a head command: a started one (its config.json came with it) continues.
  auto folder_run = [&](auto options, auto run) {
    options.out = (dir / spec.at("folder").get<std::string>()).string();
    options.resume = resume_if_started(options.out);
    options.quiet = true;
    options.mpi = false;
    options.threads = spec.value("threads", 0);  // neither is recorded in config.json
    options.given = spec.value("given", std::set<std::string>{});
    (void)run(options);
  };
  if (kind == "center-run") return folder_run(spec.at("options").get<CenterOptions>(), run_center);
  if (kind == "track-run") return folder_run(spec.at("options").get<TrackOptions>(), run_track);
  throw std::logic_error("no whole run of kind '" + kind + "'");
}

}  // namespace anv1::cli
