#pragma once
/// \file ANv1's optional adaptive mutation magnitude (the paper's future work): Rechenberg's 1/5th success
/// rule, applied to the Winner.
///
/// Why this rule: ANv1 is elitist, a (1 + lambda) scheme around its Winner, which is the setting the
/// 1/5th rule was made for (Rechenberg: about a fifth of the mutations should succeed), and it needs one
/// number of state, not a sigma per genome. What "success" means: on Flappy every generation flies a new
/// pipe sequence, so comparing this Winner's fitness with the last one's mostly measures the pipes. The
/// kept Winner (slot 0) flies the same pipes as its offspring, so "an offspring scored above the kept
/// Winner" is a fair comparison; a generation's success rate p is the fraction of its N - 1 offspring
/// that did (a tie is no success). (Counting a generation as one success whenever any offspring won
/// saturates the rule with 49 offspring: some offspring nearly always out-fly a Winner on new pipes.)
/// Update, the rule's usual multiplicative form (as for a (1+1)-ES, e.g. Kern et al. 2004), generalised
/// to a rate:
///   m <- m * increase^((p - target) / (1 - target))     (default increase exp(1/3), target 1/5)
/// so p = 1 multiplies by `increase`, p = 0 by increase^(-1/4), and m is steady at p = target: it grows
/// while more offspring than that improve (steps too cautious) and shrinks while fewer do (steps
/// overshoot); then m is clamped to [min, max].

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anv1/core/validate.hpp"

namespace anv1 {

/// The largest magnitude bound, initial weight range and mutation size accepted: far beyond any useful
/// weight, and far below what a float genome holds (1e308 made infinite weights).
inline constexpr double kMaxMagnitude = 1e6;

/// Whether and how ANv1's mutation magnitude adapts.
enum class MagnitudeAdaptation {
  Off,      ///< the paper's ANv1: a constant magnitude
  OneFifth  ///< Rechenberg's success rule on the Winner (see the file comment)
};

/// The rule's settings; with Off only min <= max is checked, the magnitude stays the configured one.
struct MagnitudeConfig {
  MagnitudeAdaptation adaptation = MagnitudeAdaptation::Off;
  double min = 1e-3;                   ///< lowest magnitude
  double max = 1e3;                    ///< highest magnitude
  double increase = 1.3956124250860895;  ///< factor when every offspring succeeds, exp(1/3)
  double target = 0.2;                 ///< success rate at which the magnitude is steady (the 1/5th)

  /// Throws ConfigError naming `prefix`.<field>; `start` (the initial magnitude, named `start_field`)
  /// must lie in [min, max] when the rule is on.
  void validate(const std::string& prefix, double start, const std::string& start_field) const {
    require_above(prefix + ".min", min, 0.0);
    require_in(prefix + ".max", max, min, kMaxMagnitude);
    require_above(prefix + ".increase", increase, 1.0);
    require_open(prefix + ".target", target, 0.0, 1.0);
    if (adaptation != MagnitudeAdaptation::Off) require_in(start_field, start, min, max);
  }
  /// The factor for success rate `p` in [0, 1]: increase^((p - target) / (1 - target)).
  double factor(double p) const { return std::pow(increase, (p - target) / (1.0 - target)); }
};

/// The magnitude schedule: one update per generation, from its success rate.
class AdaptiveMagnitude {
 public:
  AdaptiveMagnitude(MagnitudeConfig cfg, double start) : cfg_(cfg), value_(start) {}

  double value() const { return value_; }
  const MagnitudeConfig& config() const { return cfg_; }

  /// Feeds one generation's success rate (the fraction of offspring that beat their parent, in [0, 1]);
  /// the new value applies to the next generation's offspring. Does nothing when the rule is off.
  void update(double success_rate) {
    if (!(success_rate >= 0.0 && success_rate <= 1.0))
      throw std::invalid_argument("AdaptiveMagnitude: success rate must be in [0, 1]");
    if (cfg_.adaptation == MagnitudeAdaptation::Off) return;
    value_ = std::clamp(value_ * cfg_.factor(success_rate), cfg_.min, cfg_.max);
  }
  /// Restores a value saved from value() (checkpoints); it must be finite and > 0.
  void restore(double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument("AdaptiveMagnitude: value must be finite and > 0");
    value_ = value;
  }

 private:
  MagnitudeConfig cfg_;
  double value_;
};

}  // namespace anv1
