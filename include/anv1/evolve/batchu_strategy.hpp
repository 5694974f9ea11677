#pragma once
/// \file The paper's baseline, the "Batchu 2017" Flappy Bird GA ported rule by rule
/// (docs/baseline.md lists the rules and where each is implemented).

#include <algorithm>
#include <numeric>

#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/strategy.hpp"

namespace anv1 {

/// The baseline's settings; the defaults are the original's.
struct BatchuConfig {
  int population = 50;
  double mutation_probability = 0.15;  ///< per mutation site (row of a weight array, bias element)
  double mutation_magnitude = 0.5;     ///< one U(-0.5, 0.5) added to the whole site
  int swap_layer = 0;                  ///< the weight matrix exchanged by crossover (input->hidden)
  LayerSwapMode swap_mode = LayerSwapMode::Intended;  ///< Aliased = the original's as-written slip
  InitConfig init{InitKind::GlorotUniform, 1.0};      ///< Keras' Dense defaults

  /// Throws ConfigError naming the field (BatchuConfig.<field>) and the allowed range.
  void validate() const {
    require_in("BatchuConfig.population", population, 2, 1000000);
    require_in("BatchuConfig.mutation_probability", mutation_probability, 0.0, 1.0);
    require_in("BatchuConfig.mutation_magnitude", mutation_magnitude, 0.0, kMaxMagnitude);
    require_at_least("BatchuConfig.swap_layer", swap_layer, 0);
    init.validate("BatchuConfig.init");
  }
};

/// Fitness-proportional ("roulette") draw: index i with probability f_i / sum f. Negative values are
/// shifted so that the lowest is 0; when every value is equal (e.g. all 0) the draw is uniform.
inline int roulette_select(const std::vector<double>& fitness, Rng& rng) {
  const double lo = std::min(0.0, *std::min_element(fitness.begin(), fitness.end()));
  double total = 0.0;
  for (double f : fitness) total += f - lo;
  if (!(total > 0.0)) return static_cast<int>(rng.below(fitness.size()));
  double x = rng.uniform() * total;
  for (std::size_t i = 0; i < fitness.size(); ++i) {
    x -= fitness[i] - lo;
    if (x < 0.0) return static_cast<int>(i);
  }
  // Rounding can leave x at >= 0 after the last subtraction: the draw belongs to the last non-zero slot.
  for (std::size_t i = fitness.size(); i-- > 0;)
    if (fitness[i] - lo > 0.0) return static_cast<int>(i);
  return static_cast<int>(fitness.size()) - 1;
}

/// The baseline: N/2 pairs, each parent drawn independently by roulette (a parent can be drawn twice),
/// layer-swap crossover gives two children, each mutated per row; no elitism, the whole population is
/// replaced. An odd N drops the last pair's second child (its draws are still made, as the original's).
/// With LayerSwapMode::Aliased the two children share the swapped matrix, as in the original as
/// written: child 1 = a with b's W_layer, child 2 = b, and every row mutation of W_layer in either
/// child shows in both.
class BatchuStrategy : public Strategy {
 public:
  BatchuStrategy(BatchuConfig cfg, MlpShape shape, std::uint64_t seed) : Strategy(std::move(shape), seed), cfg_(cfg) {
    cfg_.validate();
    require_in("BatchuConfig.swap_layer", cfg_.swap_layer, 0, shape_.num_layers() - 1);
    population_ = random_population(shape_, cfg_.population, cfg_.init, rng_);
  }
  std::string name() const override { return "batchu"; }
  double mutation_resistance() const override { return 1.0 - cfg_.mutation_probability; }
  const BatchuConfig& config() const { return cfg_; }

 protected:
  void breed(const std::vector<double>& fitness) override {
    const int n = cfg_.population;
    Population next(population_.rows(), n);
    for (int slot = 0; slot < n; slot += 2) {
      const int a = roulette_select(fitness, rng_);
      const int b = roulette_select(fitness, rng_);
      auto kids = layer_swap_crossover(shape_, population_.col(a), population_.col(b), cfg_.swap_layer, cfg_.swap_mode);
      mutate_rows(shape_, kids.first, cfg_.mutation_probability, cfg_.mutation_magnitude, rng_);
      if (cfg_.swap_mode == LayerSwapMode::Aliased) share_swapped_matrix(kids.first, kids.second);
      mutate_rows(shape_, kids.second, cfg_.mutation_probability, cfg_.mutation_magnitude, rng_);
      if (cfg_.swap_mode == LayerSwapMode::Aliased) share_swapped_matrix(kids.second, kids.first);
      next.col(slot) = kids.first;
      if (slot + 1 < n) next.col(slot + 1) = kids.second;
    }
    population_.swap(next);
  }

 private:
  // In the original as written both children hold the same W_layer array, so the row mutations of
  // either land on both: copy the swapped matrix across after each child's mutation.
  void share_swapped_matrix(const Genome& from, Genome& to) const {
    const Eigen::Index off = shape_.weight_offset(cfg_.swap_layer), len = shape_.weight_count(cfg_.swap_layer);
    to.segment(off, len) = from.segment(off, len);
  }

  BatchuConfig cfg_;
};

}  // namespace anv1
