// One Flappy generation (population 2000 of 3-50-1 policies: generation 5 of an ANv1 run) evaluated five ways in one MPI job
// of 2 ranks, rounds interleaved so that a slow moment of a shared host hits every way alike:
//   1 rank x 1 thread (rank 1 idle), 1 rank x 2 threads, 2 ranks x 1 thread dynamic and static
//   (anv1::MpiTask), and the same exchange with a task that computes nothing (communication alone: the
//   default chunks, and one individual per message, from which a per-message and a per-byte cost follow).
// Also rank 0's serial part per generation (ANv1's ask + tell). Prints JSON: the fastest and median of
// --rounds rounds per way, strong-scaling efficiency, bytes per generation, and a projection (a model
// fed by these measurements, not a measurement) of the efficiency at 8, 64 and 512 ranks.
//   mpirun -np 2 mpi_bench [--pop 2000] [--frames 500] [--rounds 5] [--evolve 5]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <mpi.h>

#include "anv1/core/rng.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/mpi/mpi_task.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "bench_args.hpp"

using namespace anv1;
using Clock = std::chrono::steady_clock;

namespace {

// Records of zeros, at once: what remains of a generation is the exchange itself.
class NullTask : public PartitionedTask {
 public:
  int record_width() const override { return 3; }
  void evaluate_subset(const Population& g, const std::vector<int>&, const EvalContext&, double* r) override {
    std::fill(r, r + g.cols() * 3, 0.0);
  }
  Evaluation combine(const std::vector<double>&, int n) const override {
    Evaluation e;
    e.fitness.assign(static_cast<std::size_t>(n), 0.0);
    return e;
  }
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A task that adds the CPU time its evaluations take (one thread per rank here): the busy time of each
// rank, which other processes on a shared host do not inflate the way they inflate wall time.
class Timed : public PartitionedTask {
 public:
  explicit Timed(std::unique_ptr<PartitionedTask> inner) : inner_(std::move(inner)) {}
  int record_width() const override { return inner_->record_width(); }
  void evaluate_subset(const Population& g, const std::vector<int>& i, const EvalContext& c, double* r) override {
    const double t0 = thread_cpu_seconds();
    inner_->evaluate_subset(g, i, c, r);
    cpu += thread_cpu_seconds() - t0;
  }
  Evaluation combine(const std::vector<double>& r, int n) const override { return inner_->combine(r, n); }
  double cpu = 0;

 private:
  std::unique_ptr<PartitionedTask> inner_;
};

FlappyConfig game(int frames) {
  FlappyConfig c;
  c.max_frames = frames;
  return c;
}
const MlpShape kShape({3, 50, 1});

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The host's 1-minute load average: on a shared host, the context every number here needs.
double load_average() {
  double l = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

// Rank 0's CPU seconds (all its threads): against wall time, how much of a core it got.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Way {
  std::string name;
  std::vector<double> seconds;
  std::vector<double> cpu;  // rank 0's CPU seconds per round
  mpi::MpiStats stats;  // of its last round
  nlohmann::json summary() const {
    const auto k = static_cast<std::size_t>(std::min_element(seconds.begin(), seconds.end()) - seconds.begin());
    nlohmann::json j = {{"fastest_s", seconds[k]},
                        {"median_s", median(seconds)},
                        {"rounds_s", seconds},
                        {"rank_0_cpu_over_wall_fastest", cpu[k] / seconds[k]}};
    if (!stats.evaluations_per_rank.empty()) {
      j["evaluations_per_rank"] = stats.evaluations_per_rank;
      j["bytes_sent_by_rank_0"] = stats.bytes_sent;
      j["bytes_received_by_rank_0"] = stats.bytes_received;
      j["work_messages"] = stats.chunks_sent;
    }
    return j;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: mpirun -np 2 mpi_bench [--pop N] [--frames F] [--rounds R] [--evolve G]\n";
  if (bench::wants_help(argc, argv)) {  // before MPI starts: every rank would print it
    std::printf("%s", usage);
    return 0;
  }
  mpi::Session session(&argc, &argv);
  int pop = 2000, frames = 500, rounds = 5, evolve = 5;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--pop" && i + 1 < argc) pop = bench::int_arg("--pop", argv[++i], 8);
      else if (a == "--frames" && i + 1 < argc) frames = bench::int_arg("--frames", argv[++i], 1);
      else if (a == "--rounds" && i + 1 < argc) rounds = bench::int_arg("--rounds", argv[++i], 1);
      else if (a == "--evolve" && i + 1 < argc) evolve = bench::int_arg("--evolve", argv[++i], 0);
      else {
        if (session.rank() == 0) std::fprintf(stderr, "%s", usage);
        return 2;
      }
    }
  } catch (const bench::UsageError& e) {
    if (session.rank() == 0) std::fprintf(stderr, "mpi_bench: %s\n", e.what());
    return 2;
  }
  if (session.size() != 2) {
    if (session.rank() == 0) std::fprintf(stderr, "mpi_bench: run with mpirun -np 2\n");
    return 2;
  }
  if (session.rank() != 0) {
    std::vector<Timed*> made;  // in the order rank 0 made its MpiTasks
    mpi::serve(session, [frames, &made](const std::string& kind, const std::string&) -> std::unique_ptr<PartitionedTask> {
      auto t = std::make_unique<Timed>(kind == "null" ? std::unique_ptr<PartitionedTask>(std::make_unique<NullTask>())
                                                      : std::make_unique<FlappyTask>(game(frames), kShape));
      made.push_back(t.get());
      return t;
    }, 1);
    // serve() released the tasks when rank 0's MpiTasks were destroyed: rank 0 keeps them to the end.
    std::vector<double> cpu;
    for (Timed* t : made) cpu.push_back(t->cpu);
    MPI_Send(cpu.data(), static_cast<int>(cpu.size()), MPI_DOUBLE, 0, 99, MPI_COMM_WORLD);
    return 0;
  }

  // The population an ANv1 run really evaluates: generation --evolve of a run (Flappy's settings, seed
  // 7), whose games end at very different frames and whose order is ANv1's (Winner, Royal Family, then
  // children of better parents first), so a static split gives one rank the long games.
  FlappyTask flappy(game(frames), kShape);
  Anv1Config ac;
  ac.population = pop;
  ac.init.scale = 30.0;  // the Flappy commands' settings (kFlappyAnv1InitScale, ...MutationMagnitude)
  ac.mutation_magnitude = 3.0;
  ac.resistance.floor = 0.0;
  Anv1Strategy strategy(ac, kShape, 7);
  ThreadPool one(1), two(2);
  for (int g = 0; g < evolve; ++g) strategy.tell(flappy.evaluate(strategy.ask(), EvalContext{7, g, &two}).fitness);
  const Population population = strategy.ask();
  const int generation = evolve;
  // Rank 0's copies, timed like rank 1's: one per way, so that each way's busy time is its own.
  Timed local1(std::make_unique<FlappyTask>(game(frames), kShape)), local_dyn(std::make_unique<FlappyTask>(game(frames), kShape)),
      local_stat(std::make_unique<FlappyTask>(game(frames), kShape));
  Timed null_local(std::make_unique<NullTask>()), null_local_fine(std::make_unique<NullTask>());
  PartitionedTask& local = local1;
  const EvalContext ctx1{7, generation, &one}, ctx2{7, generation, &two};

  mpi::MpiConfig dyn, stat, null_fine;
  stat.balance = mpi::Balance::Static;
  null_fine.chunk = 1;  // one message per individual, all to rank 1: the per-message cost
  null_fine.rank0_evaluates = false;
  mpi::MpiTask mpi_dynamic(session, local_dyn, "flappy", "", dyn), mpi_static(session, local_stat, "flappy", "", stat);
  mpi::MpiTask mpi_null(session, null_local, "null", "", dyn), mpi_null_fine(session, null_local_fine, "null", "", null_fine);

  std::vector<Way> ways;
  for (const char* name : {"1_rank_x_1_thread", "1_rank_x_2_threads", "2_ranks_x_1_thread_dynamic",
                           "2_ranks_x_1_thread_static", "communication_only_dynamic", "communication_only_fine_chunks"})
    ways.push_back({name, {}, {}, {}});
  const double load_before = load_average();
  std::vector<double> reference;
  bool identical = true;
  auto check = [&](const Evaluation& e) {
    if (reference.empty()) reference = e.fitness;
    identical = identical && e.fitness == reference;
  };
  std::vector<double> serial;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    double c0 = cpu_seconds();
    check(local.evaluate(population, ctx1));
    ways[0].seconds.push_back(seconds_since(t0));
    ways[0].cpu.push_back(cpu_seconds() - c0);
    t0 = Clock::now();
    c0 = cpu_seconds();
    check(flappy.evaluate(population, ctx2));  // untimed: its CPU is spread over two threads
    ways[1].seconds.push_back(seconds_since(t0));
    ways[1].cpu.push_back(cpu_seconds() - c0);
    int k = 2;
    for (mpi::MpiTask* t : {&mpi_dynamic, &mpi_static, &mpi_null, &mpi_null_fine}) {
      const mpi::MpiStats before = t->stats();
      t0 = Clock::now();
      c0 = cpu_seconds();
      const Evaluation e = t->evaluate(population, ctx1);
      ways[static_cast<std::size_t>(k)].seconds.push_back(seconds_since(t0));
      ways[static_cast<std::size_t>(k)].cpu.push_back(cpu_seconds() - c0);
      if (k < 4) check(e);
      mpi::MpiStats d = t->stats();  // this round's share
      for (std::size_t q = 0; q < d.evaluations_per_rank.size(); ++q)
        d.evaluations_per_rank[q] -= before.evaluations_per_rank[q];
      d.bytes_sent -= before.bytes_sent;
      d.bytes_received -= before.bytes_received;
      d.chunks_sent -= before.chunks_sent;
      ways[static_cast<std::size_t>(k)].stats = d;
      ++k;
    }
    // Rank 0's serial part: breeding the next generation from this one's fitness (on a copy, so that
    // every round measures the same population).
    Anv1Strategy breeder(ac, kShape, 7);
    breeder.restore(strategy.state(), "bench state", static_cast<std::size_t>(evolve));
    t0 = Clock::now();
    breeder.tell(reference);
    breeder.ask();
    serial.push_back(seconds_since(t0));
  }
  mpi::stop_workers(session);
  std::vector<double> rank1_cpu(4, 0.0);
  MPI_Recv(rank1_cpu.data(), 4, MPI_DOUBLE, 1, 99, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  // Busy CPU seconds per round: 1 rank, then rank 0 and rank 1 of each 2-rank way.
  const double busy1 = local1.cpu / rounds;
  const double dyn0 = local_dyn.cpu / rounds, dyn1 = rank1_cpu[0] / rounds;
  const double st0 = local_stat.cpu / rounds, st1 = rank1_cpu[1] / rounds;

  auto fastest = [&](int k) { return *std::min_element(ways[static_cast<std::size_t>(k)].seconds.begin(),
                                                       ways[static_cast<std::size_t>(k)].seconds.end()); };
  const double t1 = fastest(0), t1x2 = fastest(1), td = fastest(2), ts = fastest(3);
  const double tserial = *std::min_element(serial.begin(), serial.end());
  // Communication model t = per_message x messages + per_byte x bytes: the per-message cost from the
  // run of one-individual messages (its bytes are the same genomes, so it is an upper bound), the
  // per-byte cost from what remains of the coarse run.
  const auto& sa = ways[4].stats;
  const auto& sb = ways[5].stats;
  const double per_message = fastest(5) / static_cast<double>(sb.chunks_sent);
  const double per_byte = std::max(0.0, fastest(4) - per_message * static_cast<double>(sa.chunks_sent)) /
                          static_cast<double>(sa.bytes_sent + sa.bytes_received);
  const double total_bytes = static_cast<double>(kShape.num_params()) * 4.0 * pop + 3.0 * 8.0 * pop;
  const double eval = t1;  // one rank's evaluation, the part that divides
  nlohmann::json projection = nlohmann::json::array();
  for (int n : {2, 8, 64, 512}) {
    // Every chunk but rank 0's goes out and comes back; count them all (an upper bound).
    const double messages = static_cast<double>(mpi::plan_chunks(pop, n, dyn).size());
    const double comm = per_message * messages + per_byte * total_bytes * (n - 1) / n;
    const double tn = tserial + eval / n + comm;
    projection.push_back({{"ranks", n},
                          {"efficiency_with_serial_part", (tserial + eval) / (n * tn)},
                          {"efficiency_evaluation_only", eval / (n * (eval / n + comm))},
                          {"modelled_seconds_per_generation", tn}});
  }
  nlohmann::json by_way = nlohmann::json::object();
  for (const Way& w : ways) by_way[w.name] = w.summary();
  const nlohmann::json j = {
      {"bench", "mpi"},
      {"population", pop},
      {"population_is", "generation " + std::to_string(evolve) + " of an ANv1 run (seed 7, Flappy's settings)"},
      {"frames_cap", frames},
      {"policy", kShape.describe()},
      {"rounds", rounds},
      {"host", "2 ranks on one host (shared-memory transport)"},
      {"host_load_average_1min", {{"before", load_before}, {"after", load_average()}}},
      {"same_fitness_every_way", identical},
      {"ways", by_way},
      {"strong_scaling_efficiency_2_ranks_dynamic", t1 / (2 * td)},
      {"busy_cpu_s_per_round",
       {{"1_rank", busy1}, {"dynamic", {dyn0, dyn1}}, {"static", {st0, st1}},
        {"note", "CPU seconds inside evaluate_subset per rank (one thread each): the work, which other "
                 "processes on a shared host do not inflate the way they inflate wall time"}}},
      {"cpu_time_estimate_efficiency_2_ranks_dynamic", busy1 / (2 * (std::max(dyn0, dyn1) + fastest(4)))},
      {"cpu_time_estimate_efficiency_2_ranks_static", busy1 / (2 * (std::max(st0, st1) + fastest(4)))},
      {"cpu_time_estimate_note",
       "the efficiency two free cores would give: 1-rank busy time / (2 x (the busier rank's busy time + the "
       "measured communication)); an estimate from CPU times, not a wall-clock measurement"},
      {"strong_scaling_efficiency_2_ranks_static", t1 / (2 * ts)},
      {"threads_efficiency_1_rank_x_2_threads", t1 / (2 * t1x2)},
      {"ratio_2_ranks_dynamic_to_1_rank_x_2_threads", td / t1x2},
      {"dynamic_over_static", td / ts},
      {"per_generation",
       {{"bytes_sent_by_rank_0", ways[2].stats.bytes_sent},
        {"bytes_received_by_rank_0", ways[2].stats.bytes_received},
        {"communication_us", fastest(4) * 1e6},
        {"evaluation_us_1_rank", t1 * 1e6},
        {"communication_fraction_of_2_rank_generation", fastest(4) / td},
        {"serial_us_ask_tell", tserial * 1e6},
        {"serial_fraction_of_1_rank_generation", tserial / (tserial + t1)}}},
      {"communication_model", {{"per_message_us", per_message * 1e6}, {"per_byte_ns", per_byte * 1e9}}},
      {"projection_note",
       "a projection, not a measurement: T(N) = serial + evaluation_1_rank / N + per_message x chunks(N) + "
       "per_byte x bytes x (N-1)/N, from this run's numbers; it assumes perfect balance, this host's "
       "shared-memory costs and rank 0 sending every chunk itself"},
      {"projection", projection}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
