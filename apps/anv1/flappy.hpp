#pragma once
/// \file `anv1 flappy train | play | compare` as plain functions, for the CLI, `anv1 reproduce` and tests.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace anv1::cli {

/// ANv1's settings that the paper does not fix, chosen for Flappy Bird (measured on seeds 101-110 and
/// 201-210, disjoint from compare's default seeds 1-10): initial weights and biases ~ U(-30, 30), so
/// that a height difference of ~16 px (0.03 in the baseline's normalised inputs) moves a hidden unit's
/// pre-activation by about 1, the scale at which a sigmoid switches; a mutated weight gets U(-3, 3),
/// a tenth of that range. With the evolve core's generic U(-1, 1) / 0.5 the populations converge on
/// "hover" policies that die at the first pipe, and 0.5 mutations ruin good Winners (see the report).
/// Re-checked on seeds 501-540 (75 generations): runs still trapped at the first pipe in the final
/// generation: U(-1, 1) / 0.5: 26 of 40, U(-3, 3) / 0.3: 18, U(-30, 30) / 3: 15 (the baseline: ~80 of 100).
inline constexpr double kFlappyAnv1InitScale = 30.0;
inline constexpr double kFlappyAnv1MutationMagnitude = 3.0;

/// `anv1 flappy train`: one evolution run into a run folder.
struct FlappyTrainOptions {
  std::string algo = "anv1";  ///< anv1 | batchu
  int pop = 50;
  int hidden = 0;             ///< 0 = the paper's: 50 for anv1, 7 for batchu
  int generations = 75;
  std::uint64_t seed = 1;
  int threads = 0;            ///< 0 = all cores; results do not depend on it
  int max_frames = 10000;     ///< frame cap per game
  double mutation_magnitude = kFlappyAnv1MutationMagnitude;  ///< anv1: a mutated weight gets U(-m, m) (not fixed by the paper)
  double init_scale = kFlappyAnv1InitScale;  ///< anv1: initial parameters ~ U(-s, s) (not fixed by the paper)
  double resistance_floor = 0.0;  ///< anv1: lowest mutation resistance (0: the paper's schedule, no floor)
  std::string crossover = "aliased";  ///< batchu: aliased (the original code as written, kBaselineCrossover) | intended
  std::string out;
  std::string resume;
  bool quiet = false;  ///< do not print the summary
};
/// Runs (or resumes) a training run; returns summary.json's content. Bad input: UsageError before any write.
nlohmann::json run_flappy_train(const FlappyTrainOptions& o);

/// `anv1 flappy play`: one genome on the pipes of generation `generation` of a run with seed `seed`.
struct FlappyPlayOptions {
  std::string genome;
  std::uint64_t seed = 1;
  int generation = 0;
  int max_frames = 10000;
  std::string video;   ///< MJPG .avi to write (must not exist)
  std::string frames;  ///< folder for PNG frames (must not hold frames)
  int scale = 1;
  bool quiet = false;
};
/// Plays and returns {pipes, frames, fitness, death, ...}. Bad input: UsageError before any write.
nlohmann::json run_flappy_play(const FlappyPlayOptions& o);

/// `anv1 flappy compare`: ANv1 (3-50-1) and the baseline (3-7-1) over seeds first_seed, first_seed+1, ...
struct FlappyCompareOptions {
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int generations = 75;
  int pop = 50;
  int max_frames = 10000;
  int threads = 0;
  double anv1_mutation_magnitude = kFlappyAnv1MutationMagnitude;  ///< ANv1: a mutated weight gets U(-m, m)
  double anv1_init_scale = kFlappyAnv1InitScale;  ///< ANv1: initial parameters ~ U(-s, s)
  double anv1_resistance_floor = 0.0;              ///< ANv1: lowest mutation resistance (the paper's: none)
  std::string baseline_crossover = "aliased";      ///< baseline: aliased (the original code as written) | intended
  std::string out;
  bool quiet = false;
};
/// Percentiles lo_q and hi_q of the median of `values` over `resamples` bootstrap resamples (draws
/// with replacement, as many as values), seeded: the spread a median over this many seeds has.
/// Throws std::invalid_argument on empty values, quantiles outside 0 <= lo_q <= hi_q <= 1, resamples < 1.
std::pair<double, double> bootstrap_median_interval(const std::vector<double>& values, double lo_q, double hi_q,
                                                    int resamples, std::uint64_t seed);

/// Runs the comparison; returns summary.json's content (key "ratio").
nlohmann::json run_flappy_compare(const FlappyCompareOptions& o);

}  // namespace anv1::cli
