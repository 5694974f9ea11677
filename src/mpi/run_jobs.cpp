// run_jobs (rank 0) and RunSlots (the other ranks): whole runs out, the files they wrote back.
#include "anv1/mpi/run_jobs.hpp"

#include <climits>
#include <exception>
#include <memory>
#include <thread>

#include "run_slots.hpp"
#include "wire.hpp"

namespace anv1::mpi {

namespace {

using wire::Buffer;
using wire::Clock;
using wire::Reader;

std::uint32_t g_next_batch = 0;

// A run going on a thread of this rank; the thread holds the state, so that an abandoned run may go on.
struct RunState {
  std::size_t index = 0;
  std::uint32_t batch = 0;
  std::atomic<bool> done{false};
  std::exception_ptr error;
  std::vector<RunFile> files;
  Clock::time_point started = Clock::now();
};

// Runs `run` on a detached thread that holds `state`: a run abandoned after a failure may go on until the
// process ends without touching anything of its starter's.
void launch(const std::shared_ptr<RunState>& state, std::function<std::vector<RunFile>()> run) {
  std::thread([state, run = std::move(run)] {
    try {
      state->files = run();
    } catch (...) {
      state->error = std::current_exception();
    }
    state->done = true;
  }).detach();
}

void put_files(Buffer& b, const std::vector<RunFile>& files) {
  b.put(static_cast<std::uint64_t>(files.size()));
  for (const RunFile& f : files) {
    b.put_string(f.name);
    b.put_string(f.bytes);
  }
}

std::vector<RunFile> get_files(Reader& rd) {
  const auto n = rd.get<std::uint64_t>();
  if (n > rd.bytes.size()) throw std::runtime_error("anv1::mpi: truncated message");
  std::vector<RunFile> files(static_cast<std::size_t>(n));
  for (RunFile& f : files) {
    f.name = rd.get_string();
    f.bytes = rd.get_string();
  }
  return files;
}

// MPI counts bytes in an int: a run's files must fit one message.
void check_size(const Buffer& b, const std::string& what) {
  if (b.bytes.size() > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(what + " is " + std::to_string(b.bytes.size()) + " bytes, more than one MPI message holds (" +
                             std::to_string(INT_MAX) + ")");
}

int slots_of(int threads, int threads_per_run) { return std::max(1, threads / std::max(1, threads_per_run)); }

// How often a worker with runs going says so: four times per stall timeout, at most every 30 s.
double alive_every(double stall_timeout_s) { return std::min(30.0, stall_timeout_s / 4); }

}  // namespace

// ---- rank 0 ----

RunStats run_jobs(const Session& session, const std::vector<RunJob>& jobs, int threads, int threads_per_run,
                  const std::function<void(std::size_t)>& run_here,
                  const std::function<void(std::size_t, std::vector<RunFile>)>& arrived,
                  const std::function<void(std::size_t)>& on_done, double stall_timeout_s) {
  if (!(stall_timeout_s > 0)) throw std::invalid_argument("run_jobs: stall_timeout_s must be > 0");
  const auto t0 = Clock::now();
  const int ranks = session.size();
  const std::size_t n = jobs.size();
  RunStats stats;
  stats.runs_per_rank.assign(static_cast<std::size_t>(ranks), 0);
  stats.rank_of_run.assign(n, -1);
  stats.seconds_of_run.assign(n, 0.0);
  std::vector<Clock::time_point> handed(n);
  wire::g_in_flight = true;
  const std::uint32_t batch = g_next_batch++;
  {
    Buffer b;
    b.put(batch);
    b.put(static_cast<std::uint32_t>(threads_per_run));
    b.put(alive_every(stall_timeout_s));
    for (int r = 1; r < ranks; ++r) wire::send_now(r, wire::kTagRunsOpen, b);
  }
  // Per rank: the runs it holds, and when it last said anything (a worker holding runs must speak).
  std::vector<int> held(static_cast<std::size_t>(ranks), 0);
  std::vector<Clock::time_point> heard(static_cast<std::size_t>(ranks), t0);
  std::vector<int> free(static_cast<std::size_t>(ranks), 0);  // workers: known once they answer
  free[0] = slots_of(threads, threads_per_run);
  // Nothing is handed out before every worker has said its slots, and nothing returns before: the
  // workers get the first (longest) runs, and no answer is left to arrive in the next exchange.
  int answers = 0;
  std::vector<std::shared_ptr<RunState>> local;
  std::list<wire::Outgoing> out;
  std::size_t next = 0, done = 0;
  auto hand_out = [&](int rank, std::size_t i) {
    handed[i] = Clock::now();
    stats.rank_of_run[i] = rank;
    --free[static_cast<std::size_t>(rank)];
    if (held[static_cast<std::size_t>(rank)]++ == 0) heard[static_cast<std::size_t>(rank)] = handed[i];
    if (rank == 0) {
      auto state = std::make_shared<RunState>();
      state->index = i;
      local.push_back(state);
      launch(state, [run_here, i] {
        run_here(i);
        return std::vector<RunFile>();
      });
      return;
    }
    Buffer b;
    b.put(batch);
    b.put(static_cast<std::uint64_t>(i));
    b.put_string(jobs[i].kind);
    b.put_string(jobs[i].spec);
    put_files(b, jobs[i].inputs);
    check_size(b, "run " + std::to_string(i) + "'s settings and files");
    wire::send_later(out, rank, wire::kTagRun, std::move(b));
  };
  auto finished = [&](int rank, std::size_t i) {
    ++free[static_cast<std::size_t>(rank)];
    --held[static_cast<std::size_t>(rank)];
    ++stats.runs_per_rank[static_cast<std::size_t>(rank)];
    stats.seconds_of_run[i] = std::chrono::duration<double>(Clock::now() - handed[i]).count();
    ++done;
    if (on_done) on_done(i);
  };

  int idle_rounds = 0;
  try {
    while (done < n || answers < ranks - 1) {
      bool news = false;
      for (;;) {
        int flag = 0;
        MPI_Status st;
        wire::ok(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
        if (!flag) break;
        news = true;
        const std::vector<char> msg = wire::receive(st);
        Reader rd{msg};
        heard[static_cast<std::size_t>(st.MPI_SOURCE)] = Clock::now();
        if (st.MPI_TAG == wire::kTagError) throw wire::rank_error(st.MPI_SOURCE, msg);
        if (st.MPI_TAG == wire::kTagRunsAlive) {
          if (rd.get<std::uint32_t>() != batch) throw std::logic_error("anv1::mpi: a sign of life for another batch");
        } else if (st.MPI_TAG == wire::kTagRunsReady) {
          if (rd.get<std::uint32_t>() != batch) throw std::logic_error("anv1::mpi: a slot count for another batch");
          free[static_cast<std::size_t>(st.MPI_SOURCE)] += static_cast<int>(rd.get<std::uint32_t>());
          ++answers;
        } else if (st.MPI_TAG == wire::kTagRunDone) {
          if (rd.get<std::uint32_t>() != batch) throw std::logic_error("anv1::mpi: a run of another batch");
          const auto i = static_cast<std::size_t>(rd.get<std::uint64_t>());
          if (i >= n || stats.rank_of_run[i] != st.MPI_SOURCE)
            throw std::logic_error("anv1::mpi: rank " + std::to_string(st.MPI_SOURCE) + " returned a run it was not given");
          stats.bytes_received += static_cast<long long>(msg.size());
          arrived(i, get_files(rd));
          finished(st.MPI_SOURCE, i);
        } else {
          throw std::logic_error("anv1::mpi: unexpected tag " + std::to_string(st.MPI_TAG) + " from rank " +
                                 std::to_string(st.MPI_SOURCE));
        }
      }
      for (auto it = local.begin(); it != local.end();) {
        if (!(*it)->done) {
          ++it;
          continue;
        }
        const std::shared_ptr<RunState> s = *it;
        it = local.erase(it);
        if (s->error) std::rethrow_exception(s->error);
        finished(0, s->index);
        news = true;
      }
      // Hand out in order, to the workers first: rank 0 also carries the messages.
      for (int r = 1; r <= ranks && next < n && answers == ranks - 1; ++r) {
        const int rank = r % ranks;
        while (next < n && free[static_cast<std::size_t>(rank)] > 0) hand_out(rank, next++), news = true;
      }
      wire::reap(out);
      const auto now = Clock::now();
      for (int r = 1; r < ranks; ++r)
        if (held[static_cast<std::size_t>(r)] > 0 &&
            std::chrono::duration<double>(now - heard[static_cast<std::size_t>(r)]).count() > stall_timeout_s)
          throw std::runtime_error("rank " + std::to_string(r) + " holding " +
                                   std::to_string(held[static_cast<std::size_t>(r)]) + " run(s) sent nothing for " +
                                   wire::seconds_text(stall_timeout_s) + " s; the job is ended");
      if (news) idle_rounds = 0;
      else wire::pause(idle_rounds);
    }
  } catch (...) {
    // The runs still going here are left to end with the process (each thread holds its own state and
    // a copy of run_here): the caller ends the job at once rather than after the longest of them.
    wire::g_failed = true;
    throw;
  }
  for (auto& o : out) wire::ok(MPI_Wait(&o.request, MPI_STATUS_IGNORE), "MPI_Wait");
  wire::g_in_flight = false;
  stats.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return stats;
}

// ---- the other ranks ----

struct RunSlots::Running {
  std::shared_ptr<RunState> state;
};

RunSlots::RunSlots(RunFactory factory, int threads, const wire::Fault& fault, int rank)
    : factory_(std::move(factory)), threads_(threads), fault_(fault), rank_(rank) {}

RunSlots::~RunSlots() = default;  // the threads are detached; each holds its own state

void RunSlots::open(Reader& rd) {
  const auto batch = rd.get<std::uint32_t>();
  const auto per_run = rd.get<std::uint32_t>();
  alive_every_s_ = rd.get<double>();
  Buffer b;
  b.put(batch);
  b.put(static_cast<std::uint32_t>(slots_of(threads_, static_cast<int>(per_run))));
  wire::send_now(0, wire::kTagRunsReady, b);
}

void RunSlots::start(Reader& rd) {
  auto state = std::make_shared<RunState>();
  state->batch = rd.get<std::uint32_t>();
  state->index = static_cast<std::size_t>(rd.get<std::uint64_t>());
  RunJob job;
  job.kind = rd.get_string();
  job.spec = rd.get_string();
  job.inputs = get_files(rd);
  if (fault_.fires_at_run(rank_, received_))
    fault_.fire("run " + std::to_string(received_) + " of rank " + std::to_string(rank_));
  ++received_;
  if (!factory_) throw std::runtime_error("this rank runs no whole runs (no run factory)");
  if (running_.empty()) last_sent_ = wire::Clock::now();
  running_.push_back(std::make_unique<Running>(Running{state}));
  launch(state, [job = std::move(job), factory = factory_] { return factory(job); });
}

void RunSlots::poll() {
  for (auto it = running_.begin(); it != running_.end();) {
    const std::shared_ptr<RunState> s = (*it)->state;
    if (!s->done) {
      ++it;
      continue;
    }
    it = running_.erase(it);
    if (s->error) std::rethrow_exception(s->error);
    Buffer b;
    b.put(s->batch);
    b.put(static_cast<std::uint64_t>(s->index));
    put_files(b, s->files);
    check_size(b, "the files of run " + std::to_string(s->index));
    // Sent at once: a rank killed after this has delivered its run.
    wire::send_now(0, wire::kTagRunDone, b);
    last_sent_ = wire::Clock::now();
  }
  // Only while runs go on, so that this rank's last message of the batch is its last run's files: rank 0
  // stops listening once it has them all.
  if (!running_.empty() &&
      std::chrono::duration<double>(wire::Clock::now() - last_sent_).count() >= alive_every_s_) {
    Buffer b;
    b.put(running_.front()->state->batch);
    wire::send_now(0, wire::kTagRunsAlive, b);
    last_sent_ = wire::Clock::now();
  }
}

}  // namespace anv1::mpi
