#pragma once
/// \file The Flappy experiment's settings, one definition for every front end: `anv1 flappy train` and
/// `compare` build their runs from these, and the Python package offers them by name (anv1.flappy).

#include <algorithm>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/behaviour.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
#include "anv1/evolve/mlp.hpp"

namespace anv1 {

/// Hidden neurons the paper uses: 50 for ANv1, 7 for the baseline.
inline constexpr int kFlappyAnv1Hidden = 50;
inline constexpr int kFlappyBatchuHidden = 7;
/// ANv1's Royal Family on Flappy (the paper's 4; fewer for a population below 5).
inline constexpr int kFlappyRoyalFamily = 4;

/// ANv1's settings that the paper does not fix, chosen for Flappy Bird (measured on seeds 101-110 and
/// 201-210, disjoint from compare's default seeds 1-10): initial weights and biases ~ U(-30, 30), so
/// that a height difference of ~16 px (0.03 in the baseline's normalised inputs) moves a hidden unit's
/// pre-activation by about 1, the scale at which a sigmoid switches; a mutated weight gets U(-3, 3),
/// a tenth of that range. With the evolve core's generic U(-1, 1) / 0.5 the populations converge on
/// "hover" policies that die at the first pipe, and 0.5 mutations ruin good Winners (see the report).
/// Historical check (commit e6ae28a, seeds 501-540, 75 generations; its definition of "trapped" was not
/// recorded): runs trapped at the first pipe in the final generation: U(-1, 1) / 0.5: 26 of 40,
/// U(-3, 3) / 0.3: 18, U(-30, 30) / 3: 15 (the baseline: ~80 of 100). Re-measured with compare's
/// learning keys (docs/flappy_trap.md), the same seeds: best bird >= 50 pipes in some generation
/// U(-1, 1) / 0.5: 28 of 40, U(-30, 30) / 3: 15 of 40; in the last generation 6 and 8; no pipe passed by
/// the last generation's best bird 0 and 7. U(-1, 1) / 0.5 finds 50 pipes more often but keeps it less
/// often, and its mean score (the paper's measure) is lower: ratio 1.11 against 1.66.
inline constexpr double kFlappyAnv1InitScale = 30.0;
inline constexpr double kFlappyAnv1MutationMagnitude = 3.0;
/// Bounds of the adaptive magnitude (`--adaptive-magnitude`, off by default) on Flappy, chosen on seeds
/// 2001-2010 only, against [0.3, 30] (docs/adaptive_magnitude.md).
inline constexpr double kFlappyMagnitudeMin = 1.0;
inline constexpr double kFlappyMagnitudeMax = 9.0;

/// The adaptive magnitude as the CLI runs it: the 1/5th rule with its library factors, or off.
inline MagnitudeConfig flappy_magnitude_config(bool adaptive, double min = kFlappyMagnitudeMin,
                                               double max = kFlappyMagnitudeMax) {
  MagnitudeConfig m;
  m.adaptation = adaptive ? MagnitudeAdaptation::OneFifth : MagnitudeAdaptation::Off;
  m.min = min;
  m.max = max;
  return m;
}

/// The Flappy policy: the baseline's 3 inputs, `hidden` sigmoid units, one sigmoid output (flap at <= 0.5);
/// `memory` (none: the paper's) makes it remember within a game.
inline MlpShape flappy_policy_shape(int hidden, MlpMemory memory = {}) {
  return MlpShape({3, hidden, 1}, Activation::Sigmoid, Activation::Sigmoid, memory);
}

/// ANv1 as `anv1 flappy train --algo anv1` runs it. Validated (ConfigError naming Anv1Config.<field>).
inline Anv1Config flappy_anv1_config(int population, double mutation_magnitude = kFlappyAnv1MutationMagnitude,
                                     double init_scale = kFlappyAnv1InitScale, double resistance_floor = 0.0,
                                     MagnitudeConfig magnitude = {}) {
  Anv1Config c;
  c.population = population;
  c.royal_family = std::min(kFlappyRoyalFamily, std::max(population, 1) - 1);  // max: no overflow for a bad population
  c.mutation_magnitude = mutation_magnitude;
  c.init = InitConfig{InitKind::Uniform, init_scale};
  c.resistance.floor = resistance_floor;
  c.magnitude = magnitude;
  c.validate();
  return c;
}

/// The probe inputs ANv2 compares Flappy policies on: 64 points of the baseline's input box (each input
/// in [-0.5, 0.5]), the same for every run.
inline Eigen::MatrixXf flappy_probes(const MlpShape& shape) { return random_probes(shape, 64, -0.5, 0.5, 0xf1a9); }

/// The baseline as the paper ran it (`anv1 flappy train --algo batchu`): the original code as written,
/// whose crossover aliases its second child (LayerSwapMode::Aliased). Validated.
inline BatchuConfig flappy_batchu_config(int population, LayerSwapMode crossover = LayerSwapMode::Aliased) {
  BatchuConfig c;
  c.population = population;
  c.swap_mode = crossover;
  c.validate();
  return c;
}

}  // namespace anv1
