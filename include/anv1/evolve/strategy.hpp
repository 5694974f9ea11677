#pragma once
/// \file The ask/tell interface both strategies implement, and the state they share.
///
///   auto& pop = strategy.ask();          // (params x N)
///   strategy.tell(task.evaluate(pop));   // one fitness per column, higher is better
///
/// A strategy's whole state (population, RNG, schedule, generation) saves and loads, so a run resumed
/// from a checkpoint continues bit-exactly.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/core/container.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/evolve/records.hpp"

namespace anv1 {

/// Strategy states, alone (Strategy::save) or embedded in a checkpoint. Payload: str kind, shape
/// record, u64 generation, 4 x u64 RNG state, u64 population size, genome record of the population
/// (column after column), then the strategy's own fields (docs/file_formats.md). Version 2 added anv1's
/// mutation magnitude; version 1 states still load (their magnitude is the configured one). Version 3
/// writes the net's memory in the shape (shape record 2); older states are of feedforward nets.
inline constexpr ContainerKind kStrategyStateKind{"ANV1STAT", 3, "strategy state", 1};

/// What is wrong with `fitness` as the result of a population of `n`: "" when it is one finite value
/// per individual, else the first problem ("3 fitness values for a population of 5", "the fitness of
/// individual 2 is not finite"). Strategies and the evolution loop check with this one function.
inline std::string fitness_problem(const std::vector<double>& fitness, Eigen::Index n) {
  if (static_cast<Eigen::Index>(fitness.size()) != n)
    return std::to_string(fitness.size()) + " fitness values for a population of " + std::to_string(n);
  for (std::size_t i = 0; i < fitness.size(); ++i)
    if (!std::isfinite(fitness[i])) return "the fitness of individual " + std::to_string(i) + " is not finite";
  return "";
}

/// A population-based optimiser over genomes of a fixed MLP shape.
class Strategy {
 public:
  Strategy(MlpShape shape, std::uint64_t seed) : shape_(std::move(shape)), rng_(derive_seed(seed, {0x5eed})) {
    shape_.validate();
  }
  virtual ~Strategy() = default;

  /// "anv1" or "batchu".
  virtual std::string name() const = 0;
  /// The population to evaluate now, (params x N).
  const Population& ask() const { return population_; }
  /// Takes one finite fitness per individual of ask()'s population and breeds the next generation.
  /// Throws std::invalid_argument (and changes nothing) on a wrong count or a non-finite value.
  void tell(const std::vector<double>& fitness) {
    check_fitness(fitness);
    breed(fitness);
    ++generation_;
  }
  /// Generations told so far.
  int generation() const { return generation_; }
  int population_size() const { return static_cast<int>(population_.cols()); }
  const MlpShape& shape() const { return shape_; }
  /// Probability that a weight is NOT mutated in the offspring ask() now returns.
  virtual double mutation_resistance() const = 0;

  /// The whole state (kind, shape, generation, RNG, population and the subclass's own) as the bytes of
  /// a strategy-state container; checkpoints embed it, save() writes it alone.
  std::string state() const {
    BinaryWriter w;
    w.str(name());
    write_shape(w, shape_);
    w.u64(static_cast<std::uint64_t>(generation_));
    for (int i = 0; i < 4; ++i) w.u64(rng_.state()[i]);
    w.u64(static_cast<std::uint64_t>(population_.cols()));
    write_genome(w, Eigen::Map<const Genome>(population_.data(), population_.size()));
    save_extra(w);
    return encode_container(kStrategyStateKind, w.bytes());
  }
  /// Restores a state() of a strategy of the same kind, shape and population size (and, when given,
  /// generation). Throws FormatError starting with `what` otherwise; on any error the strategy is left
  /// unchanged.
  void restore(const std::string& state_bytes, const std::string& what = "strategy state",
               std::optional<std::uint64_t> expected_generation = std::nullopt) {
    std::uint32_t version = 0;
    const std::string payload = decode_container(kStrategyStateKind, state_bytes, what, &version);
    restore_payload(payload, version, what, expected_generation);
  }
  /// Writes state() to `path` atomically.
  void save(const std::filesystem::path& path) const { atomic_write_file(path, state()); }
  /// Restores the state saved at `path` (see restore()).
  void load(const std::filesystem::path& path) {
    std::uint32_t version = 0;
    const std::string payload = read_container_file(path, kStrategyStateKind, &version);
    restore_payload(payload, version, std::string(kStrategyStateKind.name) + " '" + path.string() + "'");
  }

 protected:
  /// Produces the next population from the current one and its fitness.
  virtual void breed(const std::vector<double>& fitness) = 0;
  /// Appends the subclass's own state to state()'s payload.
  virtual void save_extra(BinaryWriter&) const {}
  /// Reads and validates what save_extra wrote in state format `version`, keeping it aside: nothing
  /// may change yet.
  virtual void load_extra(BinaryReader&, std::uint32_t /*version*/) {}
  /// Adopts what load_extra read, once the whole state has been validated.
  virtual void commit_extra() {}

  MlpShape shape_;
  Rng rng_;
  Population population_;
  int generation_ = 0;

 private:
  // Reads a state payload; every field is validated before anything of this strategy changes.
  void restore_payload(const std::string& payload, std::uint32_t version, const std::string& what,
                       std::optional<std::uint64_t> expected_generation = std::nullopt) {
    BinaryReader r(payload, what);
    std::string kind = r.str();
    if (kind != name()) r.fail("state is for strategy '" + kind + "', not '" + name() + "'");
    MlpShape s = read_shape(r, version >= 3 ? 2 : 1);
    if (!(s == shape_)) r.fail("state is for a " + s.describe() + " net, this run uses " + shape_.describe());
    const std::uint64_t gen = r.u64();
    if (gen > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      r.fail("implausible generation " + std::to_string(gen));
    if (expected_generation && gen != *expected_generation)
      r.fail("state is at generation " + std::to_string(gen) + ", the history continues at generation " +
             std::to_string(*expected_generation));
    std::uint64_t st[4];
    for (auto& x : st) x = r.u64();
    const std::uint64_t cols = r.u64();
    if (cols != static_cast<std::uint64_t>(population_.cols()))
      r.fail("state has population " + std::to_string(cols) + ", this run uses " + std::to_string(population_.cols()));
    Genome pop = read_genome(r, population_.size(), "population");
    load_extra(r, version);  // subclasses validate before anything below is committed
    r.expect_end();
    generation_ = static_cast<int>(gen);
    rng_.set_state(st);
    population_ = Eigen::Map<Population>(pop.data(), population_.rows(), population_.cols());
    commit_extra();
  }
  void check_fitness(const std::vector<double>& f) const {
    if (std::string problem = fitness_problem(f, population_.cols()); !problem.empty())
      throw std::invalid_argument("tell: " + problem);
  }
};

/// Index of the highest fitness; ties go to the lowest index.
inline int winner_index(const std::vector<double>& fitness) {
  int w = 0;
  for (std::size_t i = 1; i < fitness.size(); ++i)
    if (fitness[i] > fitness[static_cast<std::size_t>(w)]) w = static_cast<int>(i);
  return w;
}

}  // namespace anv1
