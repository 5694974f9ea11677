#include "statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "anv1/core/rng.hpp"

namespace anv1::cli {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::pair<double, double> bootstrap_median_interval(const std::vector<double>& values, double lo_q, double hi_q,
                                                    int resamples, std::uint64_t seed) {
  if (values.empty()) throw std::invalid_argument("bootstrap_median_interval: no values");
  if (!(lo_q >= 0.0 && lo_q <= hi_q && hi_q <= 1.0))
    throw std::invalid_argument("bootstrap_median_interval: need 0 <= lo_q <= hi_q <= 1");
  if (resamples < 1) throw std::invalid_argument("bootstrap_median_interval: resamples must be >= 1");
  Rng rng(seed);
  std::vector<double> medians, sample(values.size());
  medians.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (double& x : sample) x = values[rng.below(values.size())];
    medians.push_back(quantile(sample, 0.5));
  }
  return {quantile(medians, lo_q), quantile(medians, hi_q)};
}

LearningStats learning_stats(const std::vector<std::vector<double>>& best_pipes, double threshold) {
  if (best_pipes.empty()) throw std::invalid_argument("learning_stats: no runs");
  LearningStats s;
  s.threshold = threshold;
  int ever = 0, at_last = 0;
  for (const std::vector<double>& run : best_pipes) {
    if (run.empty()) throw std::invalid_argument("learning_stats: a run without generations");
    const auto first = std::find_if(run.begin(), run.end(), [&](double p) { return p >= threshold; });
    s.generations_to_capable.push_back(first == run.end() ? std::nullopt
                                                          : std::optional<int>(static_cast<int>(first - run.begin())));
    ever += first != run.end();
    at_last += run.back() >= threshold;
  }
  const auto n = static_cast<double>(best_pipes.size());
  s.capable_fraction = ever / n;
  s.capable_at_last_generation = at_last / n;
  return s;
}

}  // namespace anv1::cli
