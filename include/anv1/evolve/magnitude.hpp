#pragma once
/// \file ANv1's optional adaptive mutation magnitude (the paper's future work): Rechenberg's 1/5th success
/// rule, applied to the Winner.
///
/// Why this rule: ANv1 is elitist, a (1 + lambda) scheme around its Winner, which is the setting the
/// 1/5th rule was made for, and the rule needs one number of state (the magnitude), not a sigma per
/// genome. Why "success" is judged inside one generation: on Flappy every generation flies a new pipe
/// sequence, so comparing this Winner's fitness with the last one's mostly measures the pipes. The kept
/// Winner (slot 0) flies the same pipes as its offspring, so "an offspring beat the kept Winner" is a fair
/// comparison: a generation is a success when its Winner is not the kept one (ties go to the kept one,
/// slot 0). Update, as the 1/5th rule is usually implemented for a (1+1)-ES (e.g. Kern et al. 2004):
///   success:  m <- m * increase                       (default increase exp(1/3))
///   failure:  m <- m * increase^(-target / (1 - target))   (target 1/5: exp(-1/12))
/// so m is steady when a fraction `target` of generations succeed, grows when more do (steps too cautious)
/// and shrinks when fewer do (steps overshoot); then m is clamped to [min, max].

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anv1/core/validate.hpp"

namespace anv1 {

/// The largest magnitude bound accepted (far beyond any useful weight perturbation).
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
  double increase = 1.3956124250860895;  ///< factor on a success, exp(1/3)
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
  /// The factor on a failure: increase^(-target / (1 - target)).
  double decrease() const { return std::pow(increase, -target / (1.0 - target)); }
};

/// The magnitude schedule: one update per generation, from whether it was a success.
class AdaptiveMagnitude {
 public:
  AdaptiveMagnitude(MagnitudeConfig cfg, double start) : cfg_(cfg), value_(start) {}

  double value() const { return value_; }
  const MagnitudeConfig& config() const { return cfg_; }

  /// Feeds one generation's outcome; the new value applies to the next generation's offspring. Does
  /// nothing when the rule is off.
  void update(bool success) {
    if (cfg_.adaptation == MagnitudeAdaptation::Off) return;
    value_ = std::clamp(value_ * (success ? cfg_.increase : cfg_.decrease()), cfg_.min, cfg_.max);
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
