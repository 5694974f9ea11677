#pragma once
/// \file The statistics `anv1 flappy compare` reports over seeds.

#include <cstdint>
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

}  // namespace anv1::cli
