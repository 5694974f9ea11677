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
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/evolve/io.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/evolve/rng.hpp"

namespace anv1 {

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
    last_fitness_ = fitness;
    ++generation_;
  }
  /// Generations told so far.
  int generation() const { return generation_; }
  int population_size() const { return static_cast<int>(population_.cols()); }
  const MlpShape& shape() const { return shape_; }
  /// Probability that a weight is NOT mutated in the offspring ask() now returns.
  virtual double mutation_resistance() const = 0;

  /// Writes the whole state.
  void save(BinaryWriter& w) const {
    w.str(name());
    w.u64(shape_.sizes.size());
    for (int s : shape_.sizes) w.u32(static_cast<std::uint32_t>(s));
    w.u8(static_cast<std::uint8_t>(shape_.hidden));
    w.u8(static_cast<std::uint8_t>(shape_.output));
    w.u64(static_cast<std::uint64_t>(generation_));
    for (int i = 0; i < 4; ++i) w.u64(rng_.state()[i]);
    w.u64(static_cast<std::uint64_t>(population_.cols()));
    w.f32s(population_.data(), static_cast<std::size_t>(population_.size()));
    w.f64s(last_fitness_);
    save_extra(w);
  }
  /// Reads a state written by save() of a strategy of the same kind, shape and population size;
  /// throws FormatError otherwise. On error the strategy is left unchanged.
  void load(BinaryReader& r) {
    std::string kind = r.str();
    if (kind != name()) r.fail("state is for strategy '" + kind + "', not '" + name() + "'");
    MlpShape s;
    std::uint64_t layers = r.u64();
    if (layers < 2 || layers > 64) r.fail("implausible layer count " + std::to_string(layers));
    for (std::uint64_t i = 0; i < layers; ++i) s.sizes.push_back(static_cast<int>(r.u32()));
    s.hidden = static_cast<Activation>(r.u8());
    s.output = static_cast<Activation>(r.u8());
    if (!(s == shape_)) r.fail("state is for a " + s.describe() + " net, this run uses " + shape_.describe());
    auto gen = static_cast<int>(r.u64());
    std::uint64_t st[4];
    for (auto& x : st) x = r.u64();
    auto cols = static_cast<Eigen::Index>(r.u64());
    if (cols != population_.cols())
      r.fail("state has population " + std::to_string(cols) + ", this run uses " + std::to_string(population_.cols()));
    std::vector<float> pop = r.f32s();
    if (static_cast<Eigen::Index>(pop.size()) != population_.size()) r.fail("population data has the wrong size");
    std::vector<double> last = r.f64s();
    load_extra(r);  // subclasses validate before anything below is committed
    generation_ = gen;
    rng_.set_state(st);
    population_ = Eigen::Map<Population>(pop.data(), population_.rows(), population_.cols());
    last_fitness_ = std::move(last);
  }

 protected:
  /// Produces the next population from the current one and its fitness.
  virtual void breed(const std::vector<double>& fitness) = 0;
  virtual void save_extra(BinaryWriter&) const {}
  virtual void load_extra(BinaryReader&) {}

  MlpShape shape_;
  Rng rng_;
  Population population_;
  std::vector<double> last_fitness_;
  int generation_ = 0;

 private:
  void check_fitness(const std::vector<double>& f) const {
    if (static_cast<Eigen::Index>(f.size()) != population_.cols())
      throw std::invalid_argument("tell: got " + std::to_string(f.size()) + " fitness values for a population of " +
                                  std::to_string(population_.cols()));
    for (std::size_t i = 0; i < f.size(); ++i)
      if (!std::isfinite(f[i]))
        throw std::invalid_argument("tell: fitness of individual " + std::to_string(i) + " is not finite");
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
