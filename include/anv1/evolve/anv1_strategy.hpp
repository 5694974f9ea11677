#pragma once
/// \file ANv1 (Aly & Dugan): Winner kept, a Royal Family of mutated Winner clones, every other slot a
/// checkered crossover of the Winner with another individual then mutated, with adaptive mutation
/// resistance.

#include <algorithm>
#include <numeric>

#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/resistance.hpp"
#include "anv1/evolve/strategy.hpp"

namespace anv1 {

/// ANv1's settings. The paper fixes population, Royal Family, and the resistance schedule; the mutation
/// magnitude and the initialisation are ours (documented defaults).
struct Anv1Config {
  int population = 50;
  int royal_family = 4;                    ///< Winner x Winner children, then mutated
  double mutation_magnitude = 0.5;         ///< constant perturbation size
  MutationKind mutation_kind = MutationKind::Uniform;
  ResistanceConfig resistance{};
  InitConfig init{InitKind::Uniform, 1.0};

  /// Throws std::invalid_argument naming the field and the allowed range.
  void validate() const {
    if (population < 2 || population > 1000000)
      throw std::invalid_argument("anv1.population must be in 2..1000000, got " + std::to_string(population));
    if (royal_family < 0 || royal_family > population - 1)
      throw std::invalid_argument("anv1.royal_family must be in 0..population-1 (" + std::to_string(population - 1) +
                                  "), got " + std::to_string(royal_family));
    if (!(mutation_magnitude >= 0.0) || !std::isfinite(mutation_magnitude))
      throw std::invalid_argument("anv1.mutation_magnitude must be finite and >= 0, got " +
                                  std::to_string(mutation_magnitude));
    resistance.validate();
    init.validate();
  }
};

/// The ANv1 strategy. Next generation from the told one (N individuals, Winner w = highest fitness):
///   slot 0            the Winner, unchanged
///   slots 1..k        Royal Family: checkered_crossover(w, w) (= w) mutated
///   slots k+1..N-1    partners = the other individuals by fitness, best first (ties by index), so the
///                     k worst are dropped; slot k+1+j uses partners[j] and takes the first checkered
///                     child (starting with the Winner) for even j, the second for odd j; then mutated.
/// Mutation: each weight with probability 1 - resistance gets U(-m, m) (or N(0, m^2)).
class Anv1Strategy : public Strategy {
 public:
  Anv1Strategy(Anv1Config cfg, MlpShape shape, std::uint64_t seed)
      : Strategy(std::move(shape), seed), cfg_(cfg), resistance_(cfg.resistance) {
    cfg_.validate();
    population_ = random_population(shape_, cfg_.population, cfg_.init, rng_);
  }
  std::string name() const override { return "anv1"; }
  double mutation_resistance() const override { return resistance_.value(); }
  const Anv1Config& config() const { return cfg_; }
  const MutationResistance& resistance() const { return resistance_; }

 protected:
  void breed(const std::vector<double>& fitness) override {
    const int n = cfg_.population;
    const int w = winner_index(fitness);
    double metric = fitness[static_cast<std::size_t>(w)];
    if (cfg_.resistance.metric == ResistanceMetric::Mean)
      metric = std::accumulate(fitness.begin(), fitness.end(), 0.0) / n;
    resistance_.update(metric);
    const double p = resistance_.mutation_probability();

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
      mutate(child, p, cfg_.mutation_magnitude, rng_, cfg_.mutation_kind);
      next.col(r) = child;
    }
    for (int slot = cfg_.royal_family + 1, j = 0; slot < n; ++slot, ++j) {
      auto kids = checkered_crossover(winner, population_.col(partners[static_cast<std::size_t>(j)]));
      Genome child = (j % 2 == 0) ? std::move(kids.first) : std::move(kids.second);
      mutate(child, p, cfg_.mutation_magnitude, rng_, cfg_.mutation_kind);
      next.col(slot) = child;
    }
    population_.swap(next);
  }
  void save_extra(BinaryWriter& w) const override {
    w.f64(resistance_.value());
    w.u8(resistance_.previous().has_value());
    w.f64(resistance_.previous().value_or(0.0));
    w.u8(resistance_.last_stagnant());
  }
  void load_extra(BinaryReader& r) override {
    double v = r.f64();
    bool has_prev = r.u8() != 0;
    double prev = r.f64();
    bool stagnant = r.u8() != 0;
    if (!(v >= 0.0 && v <= 1.0)) r.fail("mutation resistance " + std::to_string(v) + " outside [0, 1]");
    resistance_.restore(v, has_prev ? std::optional<double>(prev) : std::nullopt, stagnant);
  }

 private:
  Anv1Config cfg_;
  MutationResistance resistance_;
};

}  // namespace anv1
