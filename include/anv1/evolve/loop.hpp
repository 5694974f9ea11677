#pragma once
/// \file The generation loop on top of ask/tell: evaluation on a thread pool, stop criteria, a record
/// per generation, observers, and checkpoints that resume bit-exactly.

#include <algorithm>
#include <chrono>
#include <cmath>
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

/// Why `r`'s metrics are not the same names in the same order as `first`'s, or "" when they are.
/// Every record of one run carries one set of columns (generations.csv, checkpoints).
inline std::string metrics_mismatch(const GenerationRecord& first, const GenerationRecord& r) {
  auto names = [](const GenerationRecord& g) {
    std::string n;
    for (const auto& m : g.metrics) n += (n.empty() ? "" : ",") + m.first;
    return "[" + n + "]";
  };
  bool same = first.metrics.size() == r.metrics.size();
  for (std::size_t i = 0; same && i < r.metrics.size(); ++i) same = first.metrics[i].first == r.metrics[i].first;
  return same ? "" : "has metrics " + names(r) + ", generation " + std::to_string(first.generation) + " has " +
                         names(first);
}

/// Loop settings.
struct EvolutionConfig {
  std::uint64_t seed = 1;       ///< the run's seed, handed to the task (EvalContext::seed)
  int threads = 1;              ///< evaluation threads; results do not depend on it
  /// Stop once the strategy has been told this many generations: for a run from generation 0, after
  /// this many evaluated generations; a run started from a saved strategy state counts that state's too.
  int max_generations = 75;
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

/// What a checkpoint holds besides the strategy's own state (kept as its container bytes).
struct CheckpointState {
  std::uint64_t seed = 0;
  std::vector<GenerationRecord> history;
  bool has_champion = false;
  Genome champion;
  double champion_fitness = -std::numeric_limits<double>::infinity();
  int champion_generation = -1;
  std::string stop_reason;  ///< "" while the run goes on
  bool converged = false;
  std::string strategy_state;  ///< Strategy::state()
};

/// A checkpoint's payload (docs/file_formats.md).
inline std::string encode_checkpoint_payload(const CheckpointState& st) {
  BinaryWriter w;
  w.u64(st.seed);
  w.u64(st.history.size());
  for (const auto& r : st.history) {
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
  w.u8(st.has_champion);
  write_genome(w, st.champion);
  w.f64(st.champion_fitness);
  w.u32(static_cast<std::uint32_t>(st.champion_generation));
  w.str(st.stop_reason);
  w.u8(st.converged);
  w.str(st.strategy_state);
  return w.bytes();
}

/// Reads a checkpoint's payload, a champion of `champion_params` parameters; fails through `r` on its
/// layout only (checkpoint_problem checks what the values mean).
inline CheckpointState decode_checkpoint_payload(BinaryReader& r, Eigen::Index champion_params) {
  auto bounded = [&r](std::uint64_t n, const char* what) {
    if (n > r.remaining()) r.fail(std::string("implausible ") + what + " count " + std::to_string(n));
    return static_cast<std::size_t>(n);
  };
  CheckpointState st;
  st.seed = r.u64();
  st.history.resize(bounded(r.u64(), "history"));
  for (auto& rec : st.history) {
    rec.generation = static_cast<int>(r.u32());
    rec.best = r.f64();
    rec.mean = r.f64();
    rec.min = r.f64();
    rec.winner = static_cast<int>(r.u32());
    rec.resistance = r.f64();
    rec.seconds = r.f64();
    rec.metrics.resize(bounded(r.u64(), "metrics"));
    for (auto& m : rec.metrics) {
      m.first = r.str();
      m.second = r.f64();
    }
  }
  st.has_champion = r.u8() != 0;
  st.champion = read_genome(r, st.has_champion ? champion_params : 0, "champion");
  st.champion_fitness = r.f64();
  st.champion_generation = static_cast<int>(r.u32());
  st.stop_reason = r.str();
  st.converged = r.u8() != 0;
  st.strategy_state = r.str();
  r.expect_end();
  return st;
}

/// Why `st` cannot be the state of a run of `population` individuals, or "" when it can: everything
/// Evolution::step guarantees (consecutive generations from the first, 0 unless the run started from a
/// saved strategy state, a Winner inside the population, finite
/// columns, one set of metric names, the champion the best of the history, a stop state the history
/// allows). Evolution::load_checkpoint refuses a checkpoint with a problem before adopting any of it.
inline std::string checkpoint_problem(const CheckpointState& st, int population) {
  const auto& h = st.history;
  const long long first = h.empty() ? 0 : h.front().generation;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const GenerationRecord& r = h[i];
    const std::string at = "history record " + std::to_string(i) + " ";
    if (r.generation < 0 || r.generation != first + static_cast<long long>(i))
      return at + "is generation " + std::to_string(r.generation) + ", not " + std::to_string(first + static_cast<long long>(i));
    if (r.winner < 0 || r.winner >= population)
      return at + "has Winner " + std::to_string(static_cast<std::uint32_t>(r.winner)) + ", not in 0.." +
             std::to_string(population - 1);
    if (!std::isfinite(r.best) || !std::isfinite(r.mean) || !std::isfinite(r.min) || r.min > r.best)
      return at + "has a non-finite fitness or a min above its best";
    if (!(r.resistance >= 0.0 && r.resistance <= 1.0)) return at + "has a mutation resistance outside [0, 1]";
    if (!(r.seconds >= 0.0) || !std::isfinite(r.seconds)) return at + "has a negative or non-finite time";
    if (std::string p = metrics_mismatch(h.front(), r); !p.empty()) return at + p;
  }
  if (st.has_champion != !h.empty())
    return h.empty() ? "has a champion but no history" : "has a history but no champion";
  if (st.has_champion) {
    const long long g = static_cast<long long>(st.champion_generation) - first;  // index into the history
    if (g < 0 || g >= static_cast<long long>(h.size()))
      return "champion is from generation " + std::to_string(static_cast<std::uint32_t>(st.champion_generation)) +
             ", not in " + std::to_string(first) + ".." + std::to_string(first + static_cast<long long>(h.size()) - 1);
    // step() keeps the first generation whose best beats every earlier one.
    bool best_first = h[static_cast<std::size_t>(g)].best == st.champion_fitness;
    for (std::size_t i = 0; i < h.size() && best_first; ++i)
      best_first = static_cast<long long>(i) < g ? h[i].best < st.champion_fitness : h[i].best <= st.champion_fitness;
    if (!best_first) return "champion fitness " + std::to_string(st.champion_fitness) + " is not the history's best";
  }
  if (st.converged && st.stop_reason.empty()) return "is marked converged without a stop reason";
  if (!st.stop_reason.empty() && h.empty()) return "has stopped ('" + st.stop_reason + "') before any generation";
  return "";
}

/// A checkpoint file's state, its layout checked (not what the values mean: checkpoint_problem), a
/// champion of any length. Throws FileError for a file that cannot be read, FormatError for another kind
/// of file or a damaged one.
inline CheckpointState read_checkpoint(const std::filesystem::path& path) {
  const std::string what = std::string(kCheckpointKind.name) + " '" + path.string() + "'";
  BinaryReader r(decode_container(kCheckpointKind, read_file(path), what), what);
  return decode_checkpoint_payload(r, kAnyLength);
}

/// The strategy state a file holds: a strategy-state container (Strategy::save) as it is, or the state a
/// checkpoint (kCheckpointKind) embeds. Throws FileError for a file that cannot be read, FormatError for
/// one of neither kind or a damaged one; Strategy::restore checks the state against its strategy.
inline std::string read_strategy_state(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (has_container_magic(kCheckpointKind, bytes)) return read_checkpoint(path).strategy_state;  // its shape: the strategy's check
  if (!has_container_magic(kStrategyStateKind, bytes))
    throw FormatError("'" + path.string() + "': neither an anv1 " + kStrategyStateKind.name + " nor a " +
                      kCheckpointKind.name);
  decode_container(kStrategyStateKind, bytes, std::string(kStrategyStateKind.name) + " '" + path.string() + "'");
  return bytes;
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
    rec.metrics = ev.metrics;
    // One set of columns per run: a metric that comes and goes would shift generations.csv's columns.
    if (!history_.empty())
      if (std::string problem = metrics_mismatch(history_.front(), rec); !problem.empty())
        throw std::runtime_error("the task's evaluation of generation " + std::to_string(rec.generation) + " " + problem);
    rec.winner = winner_index(ev.fitness);
    rec.best = ev.fitness[static_cast<std::size_t>(rec.winner)];
    rec.min = *std::min_element(ev.fitness.begin(), ev.fitness.end());
    rec.mean = std::accumulate(ev.fitness.begin(), ev.fitness.end(), 0.0) / static_cast<double>(ev.fitness.size());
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
    else if (strategy_.generation() >= cfg_.max_generations) stop("generation limit", false);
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

  /// The loop's state as a checkpoint would hold it.
  CheckpointState checkpoint_state() const {
    return {cfg_.seed,        history_,    has_champion_, champion_, champion_fitness_, champion_generation_,
            stop_reason_,     converged_,  strategy_.state()};
  }

  /// Writes loop and strategy state atomically as a checkpoint container (kCheckpointKind).
  void save_checkpoint(const std::filesystem::path& path) const {
    write_container_file(path, kCheckpointKind, encode_checkpoint_payload(checkpoint_state()));
  }

  /// Restores a checkpoint written by save_checkpoint for the same seed, strategy kind and shape.
  /// Throws FormatError (and changes nothing) on a missing, truncated, corrupted or mismatched file, and
  /// on one whose checksum is valid but whose state breaks an invariant (checkpoint_problem), all
  /// checked before anything is adopted.
  void load_checkpoint(const std::filesystem::path& path) {
    const std::string what = std::string(kCheckpointKind.name) + " '" + path.string() + "'";
    BinaryReader r(read_container_file(path, kCheckpointKind), what);
    CheckpointState st = decode_checkpoint_payload(r, strategy_.shape().num_params());
    if (st.seed != cfg_.seed)
      r.fail("was written with seed " + std::to_string(st.seed) + ", this run has seed " + std::to_string(cfg_.seed));
    if (std::string problem = checkpoint_problem(st, strategy_.population_size()); !problem.empty()) r.fail(problem);
    // The strategy validates its own part, its generation against the history, and changes nothing
    // when it throws; it is the last thing that can fail.
    const std::uint64_t first = st.history.empty() ? 0 : static_cast<std::uint64_t>(st.history.front().generation);
    strategy_.restore(st.strategy_state, what + ": strategy state", first + st.history.size());
    history_ = std::move(st.history);
    has_champion_ = st.has_champion;
    champion_ = std::move(st.champion);
    champion_fitness_ = st.champion_fitness;
    champion_generation_ = st.champion_generation;
    stop_reason_ = std::move(st.stop_reason);
    converged_ = st.converged;
    // A run that stopped at its old generation limit may continue under a larger one.
    if (!converged_ && strategy_.generation() < cfg_.max_generations) stop_reason_.clear();
  }

 private:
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
/// mutation_resistance,seconds. normalized_score is the mean fitness (the paper's sum / N). Throws
/// std::invalid_argument (and writes nothing) unless every record has the first record's metric names
/// in its order, since the header is taken from the first.
inline void write_generations_csv(const std::filesystem::path& path, const std::vector<GenerationRecord>& history) {
  for (const auto& r : history)
    if (std::string problem = metrics_mismatch(history.front(), r); !problem.empty())
      throw std::invalid_argument("write_generations_csv: generation " + std::to_string(r.generation) + " " + problem);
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
