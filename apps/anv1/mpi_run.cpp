// `--mpi`: rank 0 runs the command, the other ranks serve its evaluations (anv1::mpi).
#include "mpi_run.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "center.hpp"
#include "track.hpp"
#include "cli.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"
#ifdef ANV1_HAVE_MPI
#include "anv1/mpi/mpi_task.hpp"
#endif

namespace anv1::cli {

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
         "compare, center, track, reproduce) or run it without mpirun";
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
             t, fault ? fault : "");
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
  if (g_session->rank() == 0) mpi::stop_workers(*g_session);
  g_session.reset();  // MPI_Finalize
  return code;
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

#endif

CommandTask::~CommandTask() = default;

}  // namespace anv1::cli
