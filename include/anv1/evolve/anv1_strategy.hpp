#pragma once
/// \file ANv1 (Aly & Dugan): Winner kept, a Royal Family of mutated Winner clones, every other slot a
/// checkered crossover of the Winner with another individual then mutated, with adaptive mutation
/// resistance.

#include <algorithm>
#include <numeric>
#include <optional>
#include <utility>

#include "anv1/evolve/magnitude.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/resistance.hpp"
#include "anv1/evolve/strategy.hpp"

namespace anv1 {

/// ANv1's settings. The paper fixes population, Royal Family, and the resistance schedule; the mutation
/// magnitude and the initialisation are ours (documented defaults).
struct Anv1Config {
  int population = 50;
  int royal_family = 4;                    ///< mutated copies of the Winner
  double mutation_magnitude = 0.5;         ///< perturbation size (the initial one when `magnitude` adapts)
  MagnitudeConfig magnitude{};             ///< adaptive magnitude, off by default (the paper's: constant)
  MutationKind mutation_kind = MutationKind::Uniform;
  ResistanceConfig resistance{};
  InitConfig init{InitKind::Uniform, 1.0};

  /// Throws ConfigError naming the field (Anv1Config.<field>) and the allowed range.
  void validate() const {
    require_in("Anv1Config.population", population, 2, 1000000);
    require_in("Anv1Config.royal_family", royal_family, 0, population - 1);
    require_at_least("Anv1Config.mutation_magnitude", mutation_magnitude, 0.0);
    resistance.validate("Anv1Config.resistance");
    magnitude.validate("Anv1Config.magnitude", mutation_magnitude, "Anv1Config.mutation_magnitude");
    init.validate("Anv1Config.init");
  }
};

/// The ANv1 strategy. Next generation from the told one (N individuals, Winner w = highest fitness):
///   slot 0            the Winner, unchanged
///   slots 1..k        Royal Family: copies of w, mutated
///   slots k+1..N-1    partners = the other individuals by fitness, best first (ties by index), so the
///                     k worst are dropped; slot k+1+j uses partners[j] and takes the first checkered
///                     child (starting with the Winner) for even j, the second for odd j; then mutated.
/// Mutation: each weight with probability 1 - resistance gets U(-m, m) (or N(0, m^2)); m is the
/// configured magnitude, or with MagnitudeAdaptation::OneFifth the one adapted so far (magnitude.hpp):
/// from the second generation told on, its success rate is the fraction of the N - 1 offspring (slots
/// 1..N-1) whose fitness is above the kept Winner's (slot 0) in the same evaluation.
class Anv1Strategy : public Strategy {
 public:
  Anv1Strategy(Anv1Config cfg, MlpShape shape, std::uint64_t seed)
      : Strategy(std::move(shape), seed),
        cfg_(cfg),
        resistance_(cfg.resistance),
        magnitude_(cfg.magnitude, cfg.mutation_magnitude) {
    cfg_.validate();
    population_ = random_population(shape_, cfg_.population, cfg_.init, rng_);
  }
  std::string name() const override { return "anv1"; }
  double mutation_resistance() const override { return resistance_.value(); }
  const Anv1Config& config() const { return cfg_; }
  const MutationResistance& resistance() const { return resistance_; }
  /// The mutation magnitude that bred the offspring ask() now returns (the configured one unless it adapts).
  double mutation_magnitude() const { return magnitude_.value(); }

 protected:
  void breed(const std::vector<double>& fitness) override {
    const int n = cfg_.population;
    const int w = winner_index(fitness);
    double metric = fitness[static_cast<std::size_t>(w)];
    if (cfg_.resistance.metric == ResistanceMetric::Mean)
      metric = std::accumulate(fitness.begin(), fitness.end(), 0.0) / n;
    resistance_.update(metric);
    const double p = resistance_.mutation_probability();
    // Slot 0 holds the kept Winner only after a first breeding; generation 0 is all random.
    if (generation_ > 0) {
      const auto beat = std::count_if(fitness.begin() + 1, fitness.end(), [&](double f) { return f > fitness[0]; });
      magnitude_.update(static_cast<double>(beat) / (n - 1));
    }
    const double m = magnitude_.value();

    const Genome winner = population_.col(w);
    std::vector<int> partners;
    for (int i = 0; i < n; ++i)
      if (i != w) partners.push_back(i);
    std::stable_sort(partners.begin(), partners.end(), [&](int a, int b) {
      return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
    });

    Population next(population_.rows(), n);
    next.col(0) = winner;
    for (int r = 1; r <= cfg_.royal_family; ++r) {
      Genome child = winner;  // the Winner crossed with itself
      mutate(child, p, m, rng_, cfg_.mutation_kind);
      next.col(r) = child;
    }
    for (int slot = cfg_.royal_family + 1, j = 0; slot < n; ++slot, ++j) {
      auto kids = checkered_crossover(winner, population_.col(partners[static_cast<std::size_t>(j)]));
      Genome child = (j % 2 == 0) ? std::move(kids.first) : std::move(kids.second);
      mutate(child, p, m, rng_, cfg_.mutation_kind);
      next.col(slot) = child;
    }
    population_.swap(next);
  }
  // Anv1 state after the common part: f64 resistance, u8 has-previous, f64 previous metric, and from
  // state version 2 on f64 mutation magnitude.
  void save_extra(BinaryWriter& w) const override {
    w.f64(resistance_.value());
    w.u8(resistance_.previous().has_value());
    w.f64(resistance_.previous().value_or(0.0));
    w.f64(magnitude_.value());
  }
  void load_extra(BinaryReader& r, std::uint32_t version) override {
    const double v = r.f64();
    const bool has_prev = r.u8() != 0;
    const double prev = r.f64();
    if (!(v >= 0.0 && v <= 1.0)) r.fail("mutation resistance " + std::to_string(v) + " outside [0, 1]");
    if (has_prev && !std::isfinite(prev)) r.fail("previous resistance metric is not finite");
    loaded_resistance_ = {v, has_prev ? std::optional<double>(prev) : std::nullopt};
    // A version-1 state predates the adaptive magnitude: it continues from the configured one.
    double m = version >= 2 ? r.f64() : cfg_.mutation_magnitude;
    const MagnitudeConfig& mc = cfg_.magnitude;
    if (mc.adaptation == MagnitudeAdaptation::Off) {
      m = cfg_.mutation_magnitude;  // a constant magnitude is the config's, whatever the state adapted
    } else if (!(m >= mc.min && m <= mc.max)) {
      r.fail("mutation magnitude " + format_number(m) + " outside this strategy's [" + format_number(mc.min) + ", " +
             format_number(mc.max) + "]");
    }
    loaded_magnitude_ = m;
  }
  void commit_extra() override {
    resistance_.restore(loaded_resistance_.first, loaded_resistance_.second);
    magnitude_.restore(loaded_magnitude_);
  }

 private:
  Anv1Config cfg_;
  MutationResistance resistance_;
  AdaptiveMagnitude magnitude_;
  std::pair<double, std::optional<double>> loaded_resistance_;  // read by load_extra, adopted by commit_extra
  double loaded_magnitude_ = 0.0;                                // likewise
};

}  // namespace anv1
