#pragma once
// Private to src/env/head: the two head servos. Each joint's position actuator follows a set point
// that moves toward the caller's target at a bounded speed (the NAO's joint speed), so a move takes
// as long as on the robot instead of snapping.

#include <mujoco/mujoco.h>

#include "head_model.hpp"

namespace anv1::head_detail {

/// Limits and settling thresholds, from HeadWorldConfig.
struct ServoSettings {
  double yaw_min = 0, yaw_max = 0, pitch_min = 0, pitch_max = 0;  ///< rad; targets are clamped here
  double max_speed = 1.0;         ///< rad/s at a speed fraction of 1
  double settle_tolerance = 0.0;  ///< rad
  double settle_velocity = 0.0;   ///< rad/s
};

class HeadServos {
 public:
  /// `model` must outlive the servos.
  HeadServos(const HeadModel::Impl& model, const ServoSettings& settings);

  /// Puts both joints, set points and targets at (yaw, pitch), clamped, at rest (no kinematics).
  void set_pose(mjData* d, double yaw, double pitch);
  /// The yaw target, clamped, approached at fraction_max_speed (in (0, 1]) * max_speed.
  void set_yaw_target(double rad, double fraction_max_speed);
  /// As set_yaw_target, for the pitch.
  void set_pitch_target(double rad, double fraction_max_speed);
  /// The yaw target (after clamping), rad.
  double yaw_target() const { return yaw_.target; }
  /// Moves the set points one timestep toward their targets and steps the physics once.
  void step(const mjModel* m, mjData* d);
  /// Both set points at their targets, both joints within settle_tolerance of them and slower
  /// than settle_velocity.
  bool settled(const mjData* d) const;

 private:
  struct Drive {
    double target = 0.0;    // where the caller wants the joint
    double setpoint = 0.0;  // the actuator's current set point, moving toward target
    double speed = 1.0;     // rad/s
  };
  double clamp_yaw(double y) const;
  double clamp_pitch(double p) const;

  const HeadModel::Impl& model_;
  ServoSettings settings_;
  Drive yaw_, pitch_;
};

}  // namespace anv1::head_detail
