#pragma once
/// \file ANv1's adaptive mutation resistance: the probability that a weight does NOT mutate.

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "anv1/core/validate.hpp"

namespace anv1 {

/// Which per-generation number the resistance schedule watches.
enum class ResistanceMetric {
  Winner,  ///< the Winner's fitness (the paper)
  Mean     ///< the generation's mean fitness
};

/// The schedule's settings; defaults are the paper's.
struct ResistanceConfig {
  double start = 0.95;            ///< initial and reset value
  double step = 0.05;             ///< drop per stagnant generation
  double floor = 0.5;             ///< lowest value (not in the paper: keeps the mutation rate <= 50%)
  double stagnation_low = -0.05;  ///< a relative change in [low, high] is stagnation
  double stagnation_high = 0.10;
  ResistanceMetric metric = ResistanceMetric::Winner;

  /// Throws std::invalid_argument naming the field and the allowed range.
  /// Throws ConfigError naming `prefix`.<field> and its allowed range.
  void validate(const std::string& prefix = "ResistanceConfig") const {
    require_in(prefix + ".start", start, 0.0, 1.0);
    require_in(prefix + ".step", step, 0.0, 1.0);
    require_in(prefix + ".floor", floor, 0.0, start);
    require_finite(prefix + ".stagnation_low", stagnation_low);
    require_finite(prefix + ".stagnation_high", stagnation_high);
    require(stagnation_low <= stagnation_high, prefix + ".stagnation_low", "<= stagnation_high (" +
            format_number(stagnation_high) + ")", format_number(stagnation_low));
  }
};

/// Relative change from `prev` to `cur`: (cur - prev) / |prev|; 0 when both are 0, +-infinity when only
/// prev is 0 (any change from nothing is a jump).
inline double relative_change(double prev, double cur) {
  if (prev == 0.0) {
    if (cur == 0.0) return 0.0;
    return cur > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  }
  return (cur - prev) / std::abs(prev);
}

/// The schedule: a stagnant generation lowers the resistance by `step` (down to `floor`) for the next
/// generation, cumulatively; a change outside the interval resets it to `start`.
class MutationResistance {
 public:
  explicit MutationResistance(ResistanceConfig cfg = {}) : cfg_(cfg), value_(cfg.start) { cfg_.validate(); }

  /// Current resistance; the mutation probability is 1 - value().
  double value() const { return value_; }
  double mutation_probability() const { return 1.0 - value_; }
  const ResistanceConfig& config() const { return cfg_; }
  /// The metric of the last generation seen, if any.
  std::optional<double> previous() const { return prev_; }

  /// Feeds this generation's metric; the new value applies to the next generation's offspring.
  /// The first generation has nothing to compare with and leaves the value unchanged.
  void update(double metric) {
    if (!std::isfinite(metric)) throw std::invalid_argument("MutationResistance: metric must be finite");
    if (prev_) {
      double change = relative_change(*prev_, metric);
      if (change >= cfg_.stagnation_low && change <= cfg_.stagnation_high) {
        // Round to 1e-9 so that 0.95 - 9 * 0.05 lands exactly on 0.5 and not on 0.49999999999999994.
        value_ = std::max(cfg_.floor, std::round((value_ - cfg_.step) * 1e9) / 1e9);
      } else {
        value_ = cfg_.start;
      }
    }
    prev_ = metric;
  }

  /// Restores state saved by the accessors (checkpoints).
  void restore(double value, std::optional<double> previous) {
    if (!(value >= 0.0 && value <= 1.0)) throw std::invalid_argument("MutationResistance: value outside [0, 1]");
    value_ = value;
    prev_ = previous;
  }

 private:
  ResistanceConfig cfg_;
  double value_;
  std::optional<double> prev_;
};

}  // namespace anv1
