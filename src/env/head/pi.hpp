#pragma once
// Private to src/env/head: pi, which C++17's standard library does not name.

namespace anv1::head_detail {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace anv1::head_detail
