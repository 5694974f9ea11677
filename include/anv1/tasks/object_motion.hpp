#pragma once
/// \file How the tracking task's object moves: plain, pure functions of (config, step, seed), with no
/// robot or simulator, so that each motion is testable on its own (tests/tasks/object_motion_test.cpp).
///
/// The object moves on an arc around the head's yaw axis: only its bearing changes, as an offset from
/// where it started (the head starts pointed at it). The offset stays within +-range, reflecting at
/// the ends. The speed is in head increments per perceive-act step (1.0: the head's own 10 deg step).
///   - sweep: constant bearing speed, direction drawn from the seed, reflecting at +-range;
///   - sine:  back and forth, range * sin(speed * increment * k / range): its peak speed is the sweep's,
///            it turns smoothly at +-range, direction drawn from the seed;
///   - walk:  a seeded random walk: each step moves speed * increment, keeping its direction with
///            probability walk_persistence (else turning back), reflecting at +-range. A walk that
///            turned at random every step would mostly jitter in place; persistence gives it runs
///            whose direction a controller can infer from its previous action.

#include <cstdint>
#include <string>
#include <vector>

namespace anv1 {

/// The object's motion.
enum class Motion {
  Sine,   ///< back and forth, smoothly
  Walk,   ///< seeded random walk
  Sweep   ///< constant bearing speed, reflecting at the ends
};
/// "sine" | "walk" | "sweep"; throws std::invalid_argument otherwise.
Motion parse_motion(const std::string& s);
const char* motion_name(Motion m);

/// Settings of the object's motion; validate() names the field and its range.
struct MotionConfig {
  Motion motion = Motion::Sweep;
  double speed = 0.5;                          ///< head increments per step, [0, 4]
  double increment = 0.17453292519943295;      ///< the head's step, rad, (0, 1]; 10 deg as HeadWorldConfig
  double range = 1.0471975511965976;           ///< largest |offset|, rad, (0, pi/2]; 60 deg
  double walk_persistence = 0.75;              ///< walk: chance to keep the direction each step, [0, 1]

  /// Throws ConfigError ("MotionConfig.<field> must be ..., got ...") for the first field out of range.
  void validate() const;
  /// The bearing change per step at full speed, rad: speed * increment.
  double step() const { return speed * increment; }
};

/// `x` folded into [-limit, limit] by reflecting at the ends (as a ball between two walls), for any
/// finite x; limit > 0.
double reflect(double x, double limit);

/// The object's bearing offsets from its start, rad, after each of `steps` steps: element k is where
/// the object is after step k + 1 (it starts at 0). The same (config, seed) gives the same path; every
/// element is within +-range. Validates `config`; steps >= 0.
std::vector<double> object_path(const MotionConfig& config, int steps, std::uint64_t seed);

}  // namespace anv1
