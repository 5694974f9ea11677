#pragma once
/// \file Pi, which C++17's standard library does not name, for every angle in the project (radians
/// inside, degrees only where a user types them).

namespace anv1 {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace anv1
