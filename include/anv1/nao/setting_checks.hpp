#pragma once
/// \file Two checks the NAO settings need beside anv1/core/validate.hpp's, in its vocabulary
/// ("<field> must be <requirement>, got <value>"): a duration in milliseconds, printed with its
/// unit, and a range open at its low end.

#include <chrono>
#include <string>

#include "anv1/core/validate.hpp"

namespace anv1::nao {

/// Requires lo <= value <= hi milliseconds: "<field> must be in lo..hi ms, got N ms".
inline void require_ms_in(const std::string& field, std::chrono::milliseconds value, long long lo, long long hi) {
  const long long ms = value.count();
  require(ms >= lo && ms <= hi, field, "in " + format_number(lo) + ".." + format_number(hi) + " ms",
          format_number(ms) + " ms");
}

/// Requires lo < value <= hi (NaN is outside): "<field> must be in (lo, hi], got x".
inline void require_in_left_open(const std::string& field, double value, double lo, double hi) {
  require(value > lo && value <= hi, field, "in (" + format_number(lo) + ", " + format_number(hi) + "]",
          format_number(value));
}

}  // namespace anv1::nao
