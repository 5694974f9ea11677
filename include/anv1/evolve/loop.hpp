#pragma once
/// \file The generation loop on top of ask/tell: evaluation on a thread pool, stop criteria, a record
/// per generation, observers, and checkpoints that resume bit-exactly.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "anv1/core/container.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/evolve/records.hpp"
#include "anv1/evolve/strategy.hpp"
#include "anv1/evolve/task.hpp"

namespace anv1 {

/// Checkpoints. Payload: u64 seed, the generation records, the champion, the stop state, then the
/// strategy-state container as a string (docs/file_formats.md). Version 2 is the anv1 container;
/// version 1 (anv1 0.1) kept a max column equal to best and a checksum over the payload only.
inline constexpr ContainerKind kCheckpointKind{"ANV1CKPT", 2, "checkpoint"};

/// What happened in one generation.
struct GenerationRecord {
  int generation = 0;       ///< 0-based
  double best = 0.0;        ///< Winner's fitness
  double mean = 0.0;        ///< the paper's normalized generational score: sum of fitness / N
  double min = 0.0;         ///< the lowest fitness
  int winner = 0;           ///< index of the Winner in this generation
  double resistance = 0.0;  ///< mutation resistance that bred this generation's offspring
  double seconds = 0.0;     ///< wall-clock time of the evaluation (the only non-reproducible column)
  std::vector<std::pair<std::string, double>> metrics;  ///< the task's extra columns
};

/// The task's metric `name` in a generation's record; 0 when the task reported none by that name.
inline double metric(const GenerationRecord& r, const std::string& name) {
  for (const auto& m : r.metrics)
    if (m.first == name) return m.second;
  return 0.0;
}

/// Loop settings.
struct EvolutionConfig {
  std::uint64_t seed = 1;       ///< the run's seed, handed to the task (EvalContext::seed)
  int threads = 1;              ///< evaluation threads; results do not depend on it
  int max_generations = 75;     ///< stop after this many evaluated generations
  std::optional<double> target_fitness;  ///< stop once the Winner reaches it
  /// Extra stop rule on a generation's evaluation, e.g. "7 of 15 at the maximum".
  std::function<bool(const Evaluation&)> stop_when;
  std::string stop_when_description = "stop rule";

  void validate() const {
    require_in("EvolutionConfig.threads", threads, 1, 1024);
    require_at_least("EvolutionConfig.max_generations", max_generations, 1);
  }
};

/// A stop rule: at least `count` individuals with fitness >= `value`.
inline std::function<bool(const Evaluation&)> stop_when_count_at_least(double value, int count) {
  return [value, count](const Evaluation& e) {
    return std::count_if(e.fitness.begin(), e.fitness.end(), [value](double f) { return f >= value; }) >= count;
  };
}

/// Runs a Strategy on a Task. Not copyable; holds references to both, which must outlive it.
class Evolution {
 public:
  using Observer = std::function<void(const Evolution&, const GenerationRecord&)>;

  Evolution(Strategy& strategy, Task& task, EvolutionConfig cfg)
      : strategy_(strategy), task_(task), cfg_(std::move(cfg)) {
    cfg_.validate();
    pool_ = std::make_unique<ThreadPool>(cfg_.threads);
  }

  /// Called after every generation (after its checkpointable state is complete).
  void add_observer(Observer o) { observers_.push_back(std::move(o)); }

  /// Evaluates the current population, records it, tells the strategy, checks the stop rules.
  const GenerationRecord& step() {
    if (done()) throw std::logic_error("Evolution::step called after the run stopped (" + stop_reason_ + ")");
    const Population& pop = strategy_.ask();
    GenerationRecord rec;
    rec.generation = strategy_.generation();
    rec.resistance = strategy_.mutation_resistance();
    EvalContext ctx{cfg_.seed, rec.generation, pool_.get()};
    auto t0 = std::chrono::steady_clock::now();
    Evaluation ev = task_.evaluate(pop, ctx);
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (std::string problem = fitness_problem(ev.fitness, pop.cols()); !problem.empty())
      throw std::runtime_error("the task's evaluation: " + problem);
    rec.winner = winner_index(ev.fitness);
    rec.best = ev.fitness[static_cast<std::size_t>(rec.winner)];
    rec.min = *std::min_element(ev.fitness.begin(), ev.fitness.end());
    rec.mean = std::accumulate(ev.fitness.begin(), ev.fitness.end(), 0.0) / static_cast<double>(ev.fitness.size());
    rec.metrics = ev.metrics;
    if (!has_champion_ || rec.best > champion_fitness_) {
      has_champion_ = true;
      champion_ = pop.col(rec.winner);
      champion_fitness_ = rec.best;
      champion_generation_ = rec.generation;
    }
    strategy_.tell(ev.fitness);
    history_.push_back(rec);
    if (cfg_.stop_when && cfg_.stop_when(ev)) stop(cfg_.stop_when_description, true);
    else if (cfg_.target_fitness && rec.best >= *cfg_.target_fitness) stop("target fitness reached", true);
    else if (static_cast<int>(history_.size()) >= cfg_.max_generations) stop("generation limit", false);
    for (auto& o : observers_) o(*this, history_.back());
    return history_.back();
  }

  /// Steps until a stop rule holds.
  void run() {
    while (!done()) step();
  }

  bool done() const { return !stop_reason_.empty(); }
  /// Why the run stopped ("" while it runs).
  const std::string& stop_reason() const { return stop_reason_; }
  /// Whether a success rule (stop_when or target) stopped it, rather than the generation limit.
  bool converged() const { return converged_; }
  const std::vector<GenerationRecord>& history() const { return history_; }
  /// Best individual seen in any generation, and when.
  const Genome& champion() const { return champion_; }
  double champion_fitness() const { return champion_fitness_; }
  int champion_generation() const { return champion_generation_; }
  bool has_champion() const { return has_champion_; }
  const Strategy& strategy() const { return strategy_; }
  const EvolutionConfig& config() const { return cfg_; }

  /// Writes loop and strategy state atomically as a checkpoint container (kCheckpointKind).
  void save_checkpoint(const std::filesystem::path& path) const {
    BinaryWriter w;
    w.u64(cfg_.seed);
    w.u64(history_.size());
    for (const auto& r : history_) {
      w.u32(static_cast<std::uint32_t>(r.generation));
      w.f64(r.best);
      w.f64(r.mean);
      w.f64(r.min);
      w.u32(static_cast<std::uint32_t>(r.winner));
      w.f64(r.resistance);
      w.f64(r.seconds);
      w.u64(r.metrics.size());
      for (const auto& m : r.metrics) {
        w.str(m.first);
        w.f64(m.second);
      }
    }
    w.u8(has_champion_);
    write_genome(w, champion_);
    w.f64(champion_fitness_);
    w.u32(static_cast<std::uint32_t>(champion_generation_));
    w.str(stop_reason_);
    w.u8(converged_);
    w.str(strategy_.state());
    write_container_file(path, kCheckpointKind, w.bytes());
  }

  /// Restores a checkpoint written by save_checkpoint for the same seed, strategy kind and shape.
  /// Throws FormatError (and changes nothing) on a missing, truncated, corrupted or mismatched file.
  void load_checkpoint(const std::filesystem::path& path) {
    const std::string what = std::string(kCheckpointKind.name) + " '" + path.string() + "'";
    BinaryReader r(read_container_file(path, kCheckpointKind), what);
    if (std::uint64_t seed = r.u64(); seed != cfg_.seed)
      r.fail("was written with seed " + std::to_string(seed) + ", this run has seed " + std::to_string(cfg_.seed));
    std::vector<GenerationRecord> hist(static_cast<std::size_t>(bounded(r.u64(), r, "history")));
    for (auto& rec : hist) {
      rec.generation = static_cast<int>(r.u32());
      rec.best = r.f64();
      rec.mean = r.f64();
      rec.min = r.f64();
      rec.winner = static_cast<int>(r.u32());
      rec.resistance = r.f64();
      rec.seconds = r.f64();
      rec.metrics.resize(static_cast<std::size_t>(bounded(r.u64(), r, "metrics")));
      for (auto& m : rec.metrics) {
        m.first = r.str();
        m.second = r.f64();
      }
    }
    const bool has_champ = r.u8() != 0;
    Genome champ = read_genome(r, has_champ ? strategy_.shape().num_params() : 0, "champion");
    const double champ_fit = r.f64();
    const auto champ_gen = static_cast<int>(r.u32());
    std::string reason = r.str();
    const bool conv = r.u8() != 0;
    const std::string state = r.str();
    r.expect_end();
    // The strategy validates its own part and changes nothing when it throws.
    strategy_.restore(state, what + ": strategy state");
    history_ = std::move(hist);
    has_champion_ = has_champ;
    champion_ = std::move(champ);
    champion_fitness_ = champ_fit;
    champion_generation_ = champ_gen;
    stop_reason_ = reason;
    converged_ = conv;
    // A run that stopped at its old generation limit may continue under a larger one.
    if (!converged_ && static_cast<int>(history_.size()) < cfg_.max_generations) stop_reason_.clear();
  }

 private:
  static std::uint64_t bounded(std::uint64_t n, BinaryReader& r, const char* what) {
    if (n > r.remaining()) r.fail(std::string("implausible ") + what + " count " + std::to_string(n));
    return n;
  }
  void stop(std::string why, bool success) {
    stop_reason_ = std::move(why);
    converged_ = success;
  }

  Strategy& strategy_;
  Task& task_;
  EvolutionConfig cfg_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Observer> observers_;
  std::vector<GenerationRecord> history_;
  Genome champion_;
  double champion_fitness_ = -std::numeric_limits<double>::infinity();
  int champion_generation_ = -1;
  bool has_champion_ = false;
  std::string stop_reason_;
  bool converged_ = false;
};

/// Writes the history as CSV, atomically: generation,best,normalized_score,min,<metrics...>,
/// mutation_resistance,seconds. normalized_score is the mean fitness (the paper's sum / N).
inline void write_generations_csv(const std::filesystem::path& path, const std::vector<GenerationRecord>& history) {
  std::ostringstream out;
  out << std::setprecision(10);
  out << "generation,best,normalized_score,min";
  if (!history.empty())
    for (const auto& m : history.front().metrics) out << ',' << m.first;
  out << ",mutation_resistance,seconds\n";
  for (const auto& r : history) {
    out << r.generation << ',' << r.best << ',' << r.mean << ',' << r.min;
    for (const auto& m : r.metrics) out << ',' << m.second;
    out << ',' << r.resistance << ',' << std::setprecision(4) << r.seconds << std::setprecision(10) << '\n';
  }
  atomic_write_file(path, out.str());
}

}  // namespace anv1
