#pragma once
// The benchmarks' round statistics: every bench reports the median of its interleaved rounds.

#include <algorithm>
#include <vector>

namespace anv1::bench {

/// The median of `v` (the mean of the middle two for an even count); 0 for none.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

}  // namespace anv1::bench
