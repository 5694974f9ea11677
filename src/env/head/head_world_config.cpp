// HeadWorldConfig's checks: "HeadWorldConfig.<field> must be <requirement>, got <value>".
#include <string>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/core/angles.hpp"
#include "scene_checks.hpp"

namespace anv1 {

namespace {


std::string field(const char* name) { return std::string("HeadWorldConfig.") + name; }

// lo < x <= hi, as "in (lo, hi]".
void require_left_open(const char* name, double x, double lo, double hi) {
  require(x > lo && x <= hi, field(name), "in (" + format_number(lo) + ", " + format_number(hi) + "]",
          format_number(x));
}

// lo <= x <= hi, where the bounds are named (pi, other fields) rather than printed.
void require_named_range(const char* name, double x, double lo, double hi, const std::string& range) {
  require(x >= lo && x <= hi, field(name), "in " + range, format_number(x));
}

}  // namespace

void HeadWorldConfig::validate() const {
  require_in(field("width"), width, 8, 1024);
  require_in(field("height"), height, 8, 1024);
  require_open(field("fovy_deg"), fovy_deg, 1.0, 170.0);
  require_left_open("yaw_increment", yaw_increment, 0.0, 1.0);
  require_left_open("pitch_increment", pitch_increment, 0.0, 1.0);
  require_named_range("yaw_min", yaw_min, -kPi, kPi, "[-pi, pi]");
  require_named_range("yaw_max", yaw_max, -kPi, kPi, "[-pi, pi]");
  require(yaw_min < yaw_max, field("yaw_min"), "< yaw_max (" + format_number(yaw_max) + ")", format_number(yaw_min));
  require_named_range("pitch_min", pitch_min, -kPi / 2, kPi / 2, "[-pi/2, pi/2]");
  require_named_range("pitch_max", pitch_max, -kPi / 2, kPi / 2, "[-pi/2, pi/2]");
  require(pitch_min < pitch_max, field("pitch_min"), "< pitch_max (" + format_number(pitch_max) + ")",
          format_number(pitch_min));
  require_named_range("start_yaw", start_yaw, yaw_min, yaw_max,
                      "[yaw_min, yaw_max] = [" + format_number(yaw_min) + ", " + format_number(yaw_max) + "]");
  require_named_range("start_pitch", start_pitch, pitch_min, pitch_max,
                      "[pitch_min, pitch_max] = [" + format_number(pitch_min) + ", " + format_number(pitch_max) + "]");
  require_left_open("max_speed", max_speed, 0.0, 50.0);
  require_left_open("move_speed_fraction", move_speed_fraction, 0.0, 1.0);
  require_in(field("settle_tolerance"), settle_tolerance, 1e-6, 0.1);
  require_in(field("settle_velocity"), settle_velocity, 1e-6, 1.0);
  require_left_open("settle_timeout", settle_timeout, 0.0, 60.0);
  require_left_open("start_depth_min", start_depth_min, 0.1, 1.5);
  require_named_range("start_depth_max", start_depth_max, start_depth_min, 1.5,
                      "[start_depth_min, 1.5] = [" + format_number(start_depth_min) + ", 1.5]");
  require_in(field("start_jitter"), start_jitter, 0.0, 0.1);
  if (object) head_detail::check_object(*object, field("object"));
  head_detail::check_look(look, field("look"));
}


}  // namespace anv1
