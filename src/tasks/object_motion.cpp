// The tracking task's object motions (anv1/tasks/object_motion.hpp).
#include "anv1/tasks/object_motion.hpp"

#include <cmath>
#include <stdexcept>

#include "anv1/core/angles.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"

namespace anv1 {

Motion parse_motion(const std::string& s) {
  if (s == "sine") return Motion::Sine;
  if (s == "walk") return Motion::Walk;
  if (s == "sweep") return Motion::Sweep;
  throw std::invalid_argument("motion must be sine, walk or sweep, got '" + s + "'");
}

const char* motion_name(Motion m) {
  switch (m) {
    case Motion::Sine: return "sine";
    case Motion::Walk: return "walk";
    case Motion::Sweep: return "sweep";
  }
  return "?";
}

void MotionConfig::validate() const {
  require(motion == Motion::Sine || motion == Motion::Walk || motion == Motion::Sweep, "MotionConfig.motion",
          "sine, walk or sweep", std::to_string(static_cast<int>(motion)));
  require_in("MotionConfig.speed", speed, 0.0, 4.0);
  require(increment > 0.0 && increment <= 1.0, "MotionConfig.increment", "in (0, 1]", format_number(increment));
  require(range > 0.0 && range <= kPi / 2, "MotionConfig.range", "in (0, pi/2]", format_number(range));
  require_in("MotionConfig.walk_persistence", walk_persistence, 0.0, 1.0);
}

double reflect(double x, double limit) {
  if (!(limit > 0.0) || !std::isfinite(x)) throw std::invalid_argument("reflect: needs a finite x and limit > 0");
  // Unfold onto a circle of length 4 * limit: [0, 2 limit] is the way up, [2 limit, 4 limit] back down.
  double t = std::fmod(x + limit, 4.0 * limit);
  if (t < 0) t += 4.0 * limit;
  return (t <= 2.0 * limit ? t : 4.0 * limit - t) - limit;
}

std::vector<double> object_path(const MotionConfig& c, int steps, std::uint64_t seed) {
  c.validate();
  if (steps < 0) throw std::invalid_argument("object_path: steps must be >= 0, got " + std::to_string(steps));
  std::vector<double> path;
  path.reserve(static_cast<std::size_t>(steps));
  Rng rng(derive_seed(seed, {0x0b1ec7}));
  const double direction = rng.uniform() < 0.5 ? 1.0 : -1.0;  // which way it sets off: left or right
  const double v = c.step();
  double x = 0.0, d = direction;
  for (int k = 1; k <= steps; ++k) {
    switch (c.motion) {
      case Motion::Sweep:
        x = reflect(direction * v * k, c.range);
        break;
      case Motion::Sine:
        x = direction * c.range * std::sin(v * k / c.range);
        break;
      case Motion::Walk:
        if (k > 1 && rng.uniform() >= c.walk_persistence) d = -d;
        x += d * v;
        if (std::abs(x) > c.range) {  // bounce off the end, and go on the other way
          x = reflect(x, c.range);
          d = -d;
        }
        break;
    }
    path.push_back(x);
  }
  return path;
}

}  // namespace anv1
