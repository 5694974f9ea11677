// HeadWorldConfig's checks.
#include <cmath>

#include "anv1/env/head_world.hpp"
#include "pi.hpp"
#include "validation.hpp"

namespace anv1 {

namespace {

using head_detail::bad;
using head_detail::fmt;
using head_detail::kPi;

void check_range(const char* field, double x, double lo, double hi, const char* range) {
  if (!(x >= lo && x <= hi)) bad(field, range, x);
}

}  // namespace

void validate(const HeadWorldConfig& c) {
  if (c.width < 8 || c.width > 1024) bad("width", "in [8, 1024]", c.width);
  if (c.height < 8 || c.height > 1024) bad("height", "in [8, 1024]", c.height);
  if (!(c.fovy_deg > 1.0 && c.fovy_deg < 170.0)) bad("fovy_deg", "in (1, 170) degrees", c.fovy_deg);
  if (!(c.yaw_increment > 0.0 && c.yaw_increment <= 1.0)) bad("yaw_increment", "in (0, 1] rad", c.yaw_increment);
  check_range("yaw_min", c.yaw_min, -kPi, kPi, "in [-pi, pi] rad");
  check_range("yaw_max", c.yaw_max, -kPi, kPi, "in [-pi, pi] rad");
  if (!(c.yaw_min < c.yaw_max)) bad("yaw_min", "< yaw_max (" + fmt(c.yaw_max) + ")", c.yaw_min);
  check_range("pitch_min", c.pitch_min, -kPi / 2, kPi / 2, "in [-pi/2, pi/2] rad");
  check_range("pitch_max", c.pitch_max, -kPi / 2, kPi / 2, "in [-pi/2, pi/2] rad");
  if (!(c.pitch_min < c.pitch_max)) bad("pitch_min", "< pitch_max (" + fmt(c.pitch_max) + ")", c.pitch_min);
  if (!(c.start_yaw >= c.yaw_min && c.start_yaw <= c.yaw_max))
    bad("start_yaw", "in [yaw_min, yaw_max] = [" + fmt(c.yaw_min) + ", " + fmt(c.yaw_max) + "]", c.start_yaw);
  if (!(c.start_pitch >= c.pitch_min && c.start_pitch <= c.pitch_max))
    bad("start_pitch", "in [pitch_min, pitch_max] = [" + fmt(c.pitch_min) + ", " + fmt(c.pitch_max) + "]",
        c.start_pitch);
  if (!(c.max_speed > 0.0 && c.max_speed <= 50.0)) bad("max_speed", "in (0, 50] rad/s", c.max_speed);
  if (!(c.move_speed_fraction > 0.0 && c.move_speed_fraction <= 1.0))
    bad("move_speed_fraction", "in (0, 1]", c.move_speed_fraction);
  check_range("settle_tolerance", c.settle_tolerance, 1e-6, 0.1, "in [1e-6, 0.1] rad");
  check_range("settle_velocity", c.settle_velocity, 1e-6, 1.0, "in [1e-6, 1] rad/s");
  if (!(c.settle_timeout > 0.0 && c.settle_timeout <= 60.0)) bad("settle_timeout", "in (0, 60] s", c.settle_timeout);
  if (!(c.start_depth_min > 0.1 && c.start_depth_min <= 1.5))
    bad("start_depth_min", "in (0.1, 1.5] m", c.start_depth_min);
  if (!(c.start_depth_max >= c.start_depth_min && c.start_depth_max <= 1.5))
    bad("start_depth_max", "in [start_depth_min, 1.5] m", c.start_depth_max);
  check_range("start_jitter", c.start_jitter, 0.0, 0.1, "in [0, 0.1]");
  if (c.object) validate(*c.object);
  validate(c.look);
}

}  // namespace anv1
