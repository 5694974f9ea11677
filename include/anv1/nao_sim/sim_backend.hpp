#pragma once
/// \file What the simulated NAO needs of a simulated head: the narrow interface between the
/// qi-protocol server (sim_server.hpp) and a world (kinematic_backend.hpp, head_world_backend.hpp).

#include <cstdint>
#include <optional>
#include <utility>

#include "anv1/core/head_robot.hpp"
#include "anv1/core/image.hpp"
#include "anv1/core/nao_spec.hpp"

namespace anv1::nao {

/// A simulated head. Called from the server's thread only.
class SimBackend {
 public:
  virtual ~SimBackend() = default;
  /// Current (sensed) HeadYaw, rad.
  virtual double yaw() = 0;
  /// Starts a move towards `target` (already clamped to yaw_limits) at `fraction_max_speed` of
  /// max_yaw_velocity(); non-blocking, as ALMotion.setAngles.
  virtual void set_yaw_target(double target, double fraction_max_speed) = 0;
  /// Advances the simulation by `seconds` (> 0).
  virtual void advance(double seconds) = 0;
  /// The camera image, RGB, exactly `width` x `height`.
  virtual Image render(int width, int height) = 0;
  /// HeadYaw's range, rad (min, max).
  virtual std::pair<double, double> yaw_limits() = 0;
  /// Current (sensed) HeadPitch, rad, positive down. By default the backend has no pitch joint of
  /// its own: the pitch is where set_pitch_target last put it, at once, and the view ignores it.
  virtual double pitch() { return pitch_; }
  /// Starts a HeadPitch move towards `target` (already clamped to nao_spec's pitch range) at
  /// `fraction_max_speed`; non-blocking. By default the pitch is there at once (see pitch()).
  virtual void set_pitch_target(double target, double /*fraction_max_speed*/) { pitch_ = target; }
  /// HeadYaw's top speed, rad/s; by default the NAO's (nao_spec).
  virtual double max_yaw_velocity() { return nao_spec::kHeadYawMaxVelocity; }
  /// Sets up an experiment's start (head and object), as HeadRobot::reset. Served as
  /// ANV1Simulation.resetScene; false when the backend cannot (the call then gets an Error).
  virtual bool reset_scene(StartSide, std::uint64_t) { return false; }
  /// Where the object really is; served as ANV1Simulation.groundTruth.
  virtual std::optional<GroundTruth> ground_truth() { return std::nullopt; }
  /// The object's azimuth about the head's yaw axis, rad, positive left (HeadWorld::object_azimuth);
  /// served as ANV1Simulation.objectAzimuth. Empty when the backend has no object it can move.
  virtual std::optional<double> object_azimuth() { return std::nullopt; }
  /// Moves the object on its arc to azimuth `rad` (finite); served as ANV1Simulation.setObjectAzimuth.
  /// False when the backend cannot (the call then gets an Error).
  virtual bool set_object_azimuth(double /*rad*/) { return false; }

 private:
  double pitch_ = 0.0;  // the default pitch(): a joint without dynamics or camera
};

}  // namespace anv1::nao
