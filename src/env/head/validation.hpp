#pragma once
// Private to src/env/head: the config checks' wording, shared by the world and the dataset renderer.

#include <sstream>
#include <stdexcept>
#include <string>

namespace anv1::head_detail {

inline std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// Throws std::invalid_argument("<field> must be <range>, got <value>").
[[noreturn]] inline void bad(const std::string& field, const std::string& range, double got) {
  throw std::invalid_argument(field + " must be " + range + ", got " + fmt(got));
}

}  // namespace anv1::head_detail
