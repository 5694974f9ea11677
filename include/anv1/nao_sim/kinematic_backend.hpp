#pragma once
/// \file A SimBackend without physics or MuJoCo, for tests and for serving a NAO where the MuJoCo
/// world is not wanted.

#include <cstdint>
#include <optional>
#include <utility>

#include "anv1/core/nao_spec.hpp"
#include "anv1/nao_sim/sim_backend.hpp"

namespace anv1::nao {

/// The yaw moves at constant speed towards its target and the camera sees a flat scene with one red
/// disc at a fixed bearing (pinhole, the NAO top camera's horizontal field of view).
class KinematicBackend : public SimBackend {
 public:
  /// `object_bearing`: the disc's azimuth in the world, rad (positive = robot's left); `limits`:
  /// HeadYaw's range (min < max, else ConfigError), by default the NAO's.
  explicit KinematicBackend(double object_bearing = 0.3,
                            std::pair<double, double> limits = {nao_spec::kHeadYawMin, nao_spec::kHeadYawMax});
  /// The yaw now, rad.
  double yaw() override { return yaw_; }
  /// Target clamped to the limits; speed = fraction x max_yaw_velocity().
  void set_yaw_target(double target, double fraction_max_speed) override;
  /// Moves the yaw towards its target at the set speed, without overshoot.
  void advance(double seconds) override;
  /// Grey background, the red disc where the pinhole camera sees it.
  Image render(int width, int height) override;
  /// The limits given to the constructor.
  std::pair<double, double> yaw_limits() override { return limits_; }
  /// Head to yaw 0; the disc to the left (+0.35 rad), centre (0) or right (-0.35 rad) of the view,
  /// moved by up to +-0.03 rad by the seed.
  bool reset_scene(StartSide side, std::uint64_t seed) override;
  /// The disc's projected centre and cell (None out of view).
  std::optional<GroundTruth> ground_truth() override;
  /// The disc's bearing from the yaw axis at zero yaw.
  std::optional<double> object_azimuth() override { return bearing_; }
  /// Moves the disc to bearing `rad`.
  bool set_object_azimuth(double rad) override {
    bearing_ = rad;
    return true;
  }

 private:
  double bearing_;
  std::pair<double, double> limits_;
  double yaw_ = 0.0, target_ = 0.0, speed_ = 0.0;
};

}  // namespace anv1::nao
