#pragma once
/// \file The one vocabulary for checking settings. Every config struct validates itself with these, so
/// every message reads "<field> must be <requirement>, got <value>", e.g.
///   "Anv1Config.population must be in 2..1000000, got 1"
/// and the CLI, which knows which flag set which field, can say the same about the user's flag.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace anv1 {

/// A setting outside its allowed range. An std::invalid_argument whose parts stay readable, so that a
/// caller can name the setting its own way (a CLI flag instead of the struct field).
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string field, std::string requirement, std::string got)
      : std::invalid_argument(field + " must be " + requirement + ", got " + got),
        field_(std::move(field)), requirement_(std::move(requirement)), got_(std::move(got)) {}
  /// "Anv1Config.population"
  const std::string& field() const { return field_; }
  /// "in 2..1000000"
  const std::string& requirement() const { return requirement_; }
  /// "1"
  const std::string& got() const { return got_; }

 private:
  std::string field_, requirement_, got_;
};

/// A number as every message prints it: integers exactly, other values with up to 10 significant digits.
template <class T>
std::string format_number(T x) {
  if constexpr (std::is_integral_v<T>) {
    return std::to_string(x);
  } else {
    std::ostringstream s;
    s.precision(10);
    s << x;
    return s.str();
  }
}

/// Throws ConfigError(field, requirement, got).
[[noreturn]] inline void fail_setting(const std::string& field, const std::string& requirement,
                                      const std::string& got) {
  throw ConfigError(field, requirement, got);
}

/// Requires lo <= value <= hi. Integers print the range as "in lo..hi", floating point as "in [lo, hi]";
/// NaN is always outside.
template <class T>
void require_in(const std::string& field, T value, T lo, T hi) {
  if (value >= lo && value <= hi) return;  // false for NaN
  if constexpr (std::is_integral_v<T>)
    fail_setting(field, "in " + format_number(lo) + ".." + format_number(hi), format_number(value));
  else
    fail_setting(field, "in [" + format_number(lo) + ", " + format_number(hi) + "]", format_number(value));
}

/// Requires lo < value < hi (floating point).
inline void require_open(const std::string& field, double value, double lo, double hi) {
  if (value > lo && value < hi) return;
  fail_setting(field, "in (" + format_number(lo) + ", " + format_number(hi) + ")", format_number(value));
}

/// Requires lo < value <= hi (floating point; NaN is outside): "in (lo, hi]".
inline void require_in_left_open(const std::string& field, double value, double lo, double hi) {
  if (value > lo && value <= hi) return;
  fail_setting(field, "in (" + format_number(lo) + ", " + format_number(hi) + "]", format_number(value));
}

/// Requires lo <= value <= hi milliseconds, printed with the unit: "in lo..hi ms, got N ms".
inline void require_ms_in(const std::string& field, std::chrono::milliseconds value, long long lo, long long hi) {
  const long long ms = value.count();
  if (ms >= lo && ms <= hi) return;
  fail_setting(field, "in " + format_number(lo) + ".." + format_number(hi) + " ms", format_number(ms) + " ms");
}

/// Requires value >= lo (and finite, for floating point).
template <class T>
void require_at_least(const std::string& field, T value, T lo) {
  if constexpr (std::is_integral_v<T>) {
    if (value >= lo) return;
    fail_setting(field, ">= " + format_number(lo), format_number(value));
  } else {
    if (value >= lo && std::isfinite(value)) return;
    fail_setting(field, "finite and >= " + format_number(lo), format_number(value));
  }
}

/// Requires value > lo (and finite).
inline void require_above(const std::string& field, double value, double lo) {
  if (value > lo && std::isfinite(value)) return;
  fail_setting(field, "finite and > " + format_number(lo), format_number(value));
}

/// Requires a finite value.
inline void require_finite(const std::string& field, double value) {
  if (std::isfinite(value)) return;
  fail_setting(field, "finite", format_number(value));
}

/// Requires `ok`; otherwise "<field> must be <requirement>, got <got>".
inline void require(bool ok, const std::string& field, const std::string& requirement, const std::string& got) {
  if (!ok) fail_setting(field, requirement, got);
}

}  // namespace anv1
