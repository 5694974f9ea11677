#pragma once
/// \file The statistics `anv1 flappy compare` reports over seeds.

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace anv1::cli {

/// Quantile q (0..1) of `values` by linear interpolation between the order statistics (R's type 7);
/// values must not be empty.
double quantile(std::vector<double> values, double q);

/// Percentiles lo_q and hi_q of the median of `values` over `resamples` bootstrap resamples (draws
/// with replacement, as many as values), seeded: the spread a median over this many seeds has.
/// Throws std::invalid_argument on empty values, quantiles outside 0 <= lo_q <= hi_q <= 1, resamples < 1.
std::pair<double, double> bootstrap_median_interval(const std::vector<double>& values, double lo_q, double hi_q,
                                                    int resamples, std::uint64_t seed);

/// How often runs learned to reach `threshold` (pipes passed by a generation's best bird), over runs
/// given as their best pipes per generation (generation 0 first): the ratio of mean fitness hides a
/// run that never leaves the first pipes.
struct LearningStats {
  double threshold = 0;
  /// Share of runs whose best bird reached >= threshold in any generation up to the last.
  double capable_fraction = 0;
  /// Per run, the first (0-based) generation whose best bird reached >= threshold; nullopt: none did.
  std::vector<std::optional<int>> generations_to_capable;
  /// Share of runs whose last generation's best bird reached >= threshold.
  double capable_at_last_generation = 0;
};
/// LearningStats of `best_pipes` (one history per run). Throws std::invalid_argument when there is no
/// run or a run has no generation.
LearningStats learning_stats(const std::vector<std::vector<double>>& best_pipes, double threshold);

}  // namespace anv1::cli
