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
    require_in("Anv1Config.mutation_magnitude", mutation_magnitude, 0.0, kMaxMagnitude);
    resistance.validate("Anv1Config.resistance");
    magnitude.validate("Anv1Config.magnitude", mutation_magnitude, "Anv1Config.mutation_magnitude");
    init.validate("Anv1Config.init");
  }
};

/// ANv1's two schedules as a strategy state holds them: Anv1Strategy's own fields, and the first of
/// Anv2Strategy's. f64 resistance, u8 has-previous, f64 previous metric, and from state version 2 on
/// f64 mutation magnitude. One writer and one reader, so that both states read alike.
struct ScheduleState {
  double resistance = 0.0;
  std::optional<double> previous;
  double magnitude = 0.0;

  static void write(BinaryWriter& w, const MutationResistance& resistance, const AdaptiveMagnitude& magnitude) {
    w.f64(resistance.value());
    w.u8(resistance.previous().has_value());
    w.f64(resistance.previous().value_or(0.0));
    w.f64(magnitude.value());
  }
  /// Reads and validates a state of format `version` for a strategy configured as `cfg`; fails through
  /// `r`. Nothing is adopted here (restore does that once the whole state is valid).
  static ScheduleState read(BinaryReader& r, std::uint32_t version, const Anv1Config& cfg) {
    ScheduleState s;
    s.resistance = r.f64();
    const bool has_prev = r.u8() != 0;
    const double prev = r.f64();
    if (!(s.resistance >= 0.0 && s.resistance <= 1.0))
      r.fail("mutation resistance " + std::to_string(s.resistance) + " outside [0, 1]");
    if (has_prev && !std::isfinite(prev)) r.fail("previous resistance metric is not finite");
    if (has_prev) s.previous = prev;
    // A version-1 state predates the adaptive magnitude: it continues from the configured one.
    s.magnitude = version >= 2 ? r.f64() : cfg.mutation_magnitude;
    const MagnitudeConfig& mc = cfg.magnitude;
    if (mc.adaptation == MagnitudeAdaptation::Off) {
      s.magnitude = cfg.mutation_magnitude;  // a constant magnitude is the config's, whatever the state adapted
    } else if (!(s.magnitude >= mc.min && s.magnitude <= mc.max)) {
      r.fail("mutation magnitude " + format_number(s.magnitude) + " outside this strategy's [" +
             format_number(mc.min) + ", " + format_number(mc.max) + "]");
    }
    return s;
  }
  void restore(MutationResistance& resistance_schedule, AdaptiveMagnitude& magnitude_schedule) const {
    resistance_schedule.restore(resistance, previous);
    magnitude_schedule.restore(magnitude);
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
  // Anv1 state after the common part: the schedules (ScheduleState).
  void save_extra(BinaryWriter& w) const override { ScheduleState::write(w, resistance_, magnitude_); }
  void load_extra(BinaryReader& r, std::uint32_t version) override { loaded_ = ScheduleState::read(r, version, cfg_); }
  void commit_extra() override { loaded_.restore(resistance_, magnitude_); }

 private:
  Anv1Config cfg_;
  MutationResistance resistance_;
  AdaptiveMagnitude magnitude_;
  ScheduleState loaded_;  // read by load_extra, adopted by commit_extra
};

}  // namespace anv1
