// MpiTask (rank 0) and serve (the other ranks): chunks of genomes out, per-individual records back.
#include "anv1/mpi/mpi_task.hpp"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <list>
#include <map>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "anv1/core/thread_pool.hpp"
#include "anv1/core/validate.hpp"
#include "run_slots.hpp"
#include "wire.hpp"

namespace anv1::mpi {

using namespace wire;

namespace {

std::atomic<std::uint32_t> g_next_task_id{0};

}  // namespace

MpiTask::MpiTask(const Session& session, PartitionedTask& local, std::string kind, std::string spec, MpiConfig config)
    : session_(session), local_(local), config_(config), id_(g_next_task_id++) {
  config_.validate();
  stats_.evaluations_per_rank.assign(static_cast<std::size_t>(session_.size()), 0);
  // Every worker builds its copy now: a spec it cannot build fails before the first generation.
  Buffer b;
  b.put(id_);
  b.put(static_cast<std::uint64_t>(kind.size()));
  b.put(kind.data(), kind.size());
  b.put(spec.data(), spec.size());
  for (int r = 1; r < session_.size(); ++r) send_now(r, kTagTask, b);
  stats_.bytes_sent += static_cast<long long>(b.bytes.size()) * (session_.size() - 1);
}

MpiTask::~MpiTask() {
  if (g_failed) return;
  Buffer b;
  b.put(id_);
  try {
    for (int r = 1; r < session_.size(); ++r) send_now(r, kTagRelease, b);
  } catch (const std::exception&) {
    // The job is failing (g_failed is set): whoever caught the first error ends it.
  }
}

Evaluation MpiTask::evaluate(const Population& population, const EvalContext& ctx) {
  const auto t0 = Clock::now();
  g_in_flight = true;
  const int n = static_cast<int>(population.cols()), ranks = session_.size();
  const int width = local_.record_width();
  const auto rows = static_cast<std::size_t>(population.rows());
  std::vector<double> records(static_cast<std::size_t>(n) * static_cast<std::size_t>(width));

  const std::vector<std::pair<int, int>> chunks = plan_chunks(n, ranks, config_);
  const int num_chunks = static_cast<int>(chunks.size());

  std::list<Outgoing> out;
  std::vector<int> held(static_cast<std::size_t>(ranks), 0);  // chunks out at each worker
  auto assign = [&](int rank, int c) {
    const auto [b, e] = chunks[static_cast<std::size_t>(c)];
    Buffer buf;
    const std::uint64_t header[6] = {id_, static_cast<std::uint64_t>(c), static_cast<std::uint64_t>(ctx.generation),
                                     ctx.seed, rows, static_cast<std::uint64_t>(e - b)};
    buf.put(header, 6);
    std::vector<std::int32_t> idx(static_cast<std::size_t>(e - b));
    std::iota(idx.begin(), idx.end(), b);
    buf.put(idx.data(), idx.size());
    buf.put(population.col(b).data(), rows * static_cast<std::size_t>(e - b));  // columns are contiguous
    stats_.bytes_sent += static_cast<long long>(send_later(out, rank, kTagWork, std::move(buf)));
    ++held[static_cast<std::size_t>(rank)];
    ++stats_.chunks_sent;
  };
  auto evaluate_here = [&](int c) {
    const auto tl = Clock::now();
    const auto [b, e] = chunks[static_cast<std::size_t>(c)];
    if (e == b) return;
    std::vector<int> idx(static_cast<std::size_t>(e - b));
    std::iota(idx.begin(), idx.end(), b);
    const Population part = population.middleCols(b, e - b);
    local_.evaluate_subset(part, idx, ctx, &records[static_cast<std::size_t>(b) * static_cast<std::size_t>(width)]);
    stats_.evaluations_per_rank[0] += e - b;
    stats_.local_seconds += std::chrono::duration<double>(Clock::now() - tl).count();
  };

  int next = 0, done = 0;
  if (config_.balance == Balance::Static) {
    for (int r = 1; r < ranks; ++r)
      if (chunks[static_cast<std::size_t>(r)].second > chunks[static_cast<std::size_t>(r)].first) assign(r, r);
      else ++done;  // an empty block (fewer individuals than ranks)
    next = num_chunks;
    evaluate_here(0);
    ++done;
  } else {
    for (int d = 0; d < config_.depth; ++d)
      for (int r = 1; r < ranks && next < num_chunks; ++r) assign(r, next++);
  }

  auto last_news = Clock::now();
  int idle_rounds = 0;
  while (done < num_chunks) {
    // Every result that has arrived, each answered with the next chunk.
    bool news = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      ok(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
      if (!flag) break;
      const std::vector<char> msg = receive(st);
      stats_.bytes_received += static_cast<long long>(msg.size());
      if (st.MPI_TAG == kTagError) throw rank_error(st.MPI_SOURCE, msg);
      if (st.MPI_TAG != kTagResult)
        throw std::logic_error("anv1::mpi: unexpected tag " + std::to_string(st.MPI_TAG) + " from rank " +
                               std::to_string(st.MPI_SOURCE));
      Reader rd{msg};
      const auto c = static_cast<int>(rd.get<std::uint64_t>());
      const auto [b, e] = chunks.at(static_cast<std::size_t>(c));
      rd.get(&records[static_cast<std::size_t>(b) * static_cast<std::size_t>(width)],
             static_cast<std::size_t>(e - b) * static_cast<std::size_t>(width));
      stats_.evaluations_per_rank[static_cast<std::size_t>(st.MPI_SOURCE)] += e - b;
      --held[static_cast<std::size_t>(st.MPI_SOURCE)];
      ++done;
      news = true;
      if (next < num_chunks) assign(st.MPI_SOURCE, next++);
    }
    reap(out);
    if (news) {
      last_news = Clock::now();
      idle_rounds = 0;
      continue;
    }
    if (next < num_chunks && (config_.rank0_evaluates || ranks == 1)) {  // nothing came: rank 0 takes one
      evaluate_here(next++);
      ++done;
      last_news = Clock::now();
      continue;
    }
    if (std::chrono::duration<double>(Clock::now() - last_news).count() > config_.stall_timeout_s) {
      g_failed = true;
      int slow = 1;
      while (slow < ranks && held[static_cast<std::size_t>(slow)] == 0) ++slow;
      throw std::runtime_error("rank " + std::to_string(slow) + " sent no result for " +
                               seconds_text(config_.stall_timeout_s) + " s in generation " +
                               std::to_string(ctx.generation) + "; the job is ended");
    }
    pause(idle_rounds);
  }
  for (auto& o : out) ok(MPI_Wait(&o.request, MPI_STATUS_IGNORE), "MPI_Wait");  // results in hand: sends are done
  stats_.evaluate_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  ++stats_.generations;
  g_in_flight = false;
  return local_.combine(records, n);
}

void serve(const Session& session, const TaskFactory& factory, int threads, const std::string& fault_spec,
           const RunFactory& run_factory) {
  const Fault fault = parse_fault(fault_spec);
  ThreadPool pool(threads);
  RunSlots runs(run_factory, threads, fault, session.rank());
  std::map<std::uint32_t, std::unique_ptr<PartitionedTask>> tasks;
  std::list<Outgoing> out;
  int idle_rounds = 0;
  try {
    for (;;) {
      int flag = 0;
      MPI_Status st;
      ok(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
      runs.poll();
      if (!flag) {
        reap(out);
        pause(idle_rounds);
        continue;
      }
      idle_rounds = 0;
      const std::vector<char> msg = receive(st);
      Reader rd{msg};
      if (st.MPI_TAG == kTagStop) {
        for (auto& o : out) ok(MPI_Wait(&o.request, MPI_STATUS_IGNORE), "MPI_Wait");
        return;
      }
      if (st.MPI_TAG == kTagTask) {
        const auto id = rd.get<std::uint32_t>();
        std::string kind(rd.get<std::uint64_t>(), '\0');
        rd.get(kind.data(), kind.size());
        const std::string spec(msg.begin() + static_cast<std::ptrdiff_t>(rd.at), msg.end());
        tasks[id] = factory(kind, spec);
        if (!tasks[id]) throw std::runtime_error("no task of kind '" + kind + "' on this rank");
      } else if (st.MPI_TAG == kTagRelease) {
        tasks.erase(rd.get<std::uint32_t>());
      } else if (st.MPI_TAG == kTagRunsOpen) {
        runs.open(rd);
      } else if (st.MPI_TAG == kTagRun) {
        runs.start(rd);
      } else if (st.MPI_TAG == kTagWork) {
        std::uint64_t h[6];
        rd.get(h, 6);
        const auto it = tasks.find(static_cast<std::uint32_t>(h[0]));
        if (it == tasks.end()) throw std::logic_error("anv1::mpi: work for unknown task " + std::to_string(h[0]));
        const auto count = static_cast<std::size_t>(h[5]);
        const int generation = static_cast<int>(h[2]);
        std::vector<std::int32_t> idx32(count);
        rd.get(idx32.data(), count);
        Population genomes(static_cast<Eigen::Index>(h[4]), static_cast<Eigen::Index>(count));
        rd.get(genomes.data(), static_cast<std::size_t>(genomes.size()));
        if (fault.fires_at_generation(session.rank(), generation)) fault.fire("generation " + std::to_string(generation));
        const std::vector<int> idx(idx32.begin(), idx32.end());
        PartitionedTask& task = *it->second;
        std::vector<double> records(count * static_cast<std::size_t>(task.record_width()));
        EvalContext ctx{h[3], generation, &pool};
        task.evaluate_subset(genomes, idx, ctx, records.data());
        Buffer b;
        b.put(h[1]);
        b.put(records.data(), records.size());
        send_later(out, 0, kTagResult, std::move(b));
      } else {
        throw std::logic_error("anv1::mpi: unexpected tag " + std::to_string(st.MPI_TAG));
      }
    }
  } catch (const std::exception& e) {
    // Rank 0 reports it (one line) and ends the job; should it not within a while, the caller does.
    send_now(0, kTagError, error_message(dynamic_cast<const BadInput*>(&e) != nullptr, e.what()));
    const auto t0 = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - t0).count() < 30.0)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    throw;
  }
}

bool quiescent() { return !g_failed && !g_in_flight; }

void stop_workers(const Session& session) {
  if (g_failed) return;
  const Buffer b;
  for (int r = 1; r < session.size(); ++r) send_now(r, kTagStop, b);
}

}  // namespace anv1::mpi
