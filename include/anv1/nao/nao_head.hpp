#pragma once
/// \file NaoHead: the HeadRobot interface on a real NAO (or anything speaking NAOqi, such as
/// `anv1 nao sim`). The yaw increment is applied as the paper does: read HeadYaw, add the
/// increment, send the new angle at a gentle fractionMaxSpeed, then wait until the encoders show
/// the head has arrived (or a timeout) before the next frame.
///
/// Use from the centering experiment (`anv1 center --robot URL`):
/// \code
///   anv1::nao::ScopedInterrupt ctrl_c;                 // Ctrl-C aborts waits cleanly
///   anv1::nao::NaoHeadConfig cfg;                      // defaults suit a NAO V5/V6
///   cfg.session.cancel = &ctrl_c.flag();
///   cfg.yaw_increment = 0.1;                           // rad; use the simulator's increment
///   auto robot = anv1::nao::make_nao_head("tcp://nao.local:9559", cfg,
///       [](anv1::StartSide s) { /* ask a person to place the object, wait for Enter */ });
///   robot->reset(anv1::StartSide::Left, seed);        // head to cfg.start_yaw, then place_object
///   anv1::Image frame = robot->observe();
///   robot->apply(anv1::HeadCommand::MoveLeft);
/// \endcode
/// Destroying the NaoHead releases the camera subscription, also during exception unwinding.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "anv1/core/head_robot.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/scoped_interrupt.hpp"  // the cancel flag its users pass (see the example above)
#include "anv1/nao/session.hpp"

namespace anv1::nao {

/// NaoHead settings; validated by the NaoHead constructor.
struct NaoHeadConfig {
  SessionOptions session;          ///< timeouts, credentials, cancel flag
  CameraSettings camera;           ///< default: top camera, 320x240, RGB, 5 fps
  std::string joint = "HeadYaw";   ///< the controlled joint, non-empty
  double yaw_increment = 0.17453292519943295;  ///< rad per move, in (0, 1]; 10 deg as HeadWorldConfig
  double fraction_max_speed = 0.1; ///< gentle: 10% of the joint's top speed, in (0, 1]
  double stiffness = 1.0;          ///< applied to `joint` on start, in (0, 1]
  double start_yaw = 0.0;          ///< rad, where reset() puts the head (clamped to the limits)
  /// Whether Move Up/Down drive `pitch_joint` (2-DOF). Off, the 1-DOF client touches HeadYaw only
  /// (its calls on the wire are as before the pitch existed) and refuses Move Up/Down.
  bool control_pitch = false;
  std::string pitch_joint = "HeadPitch";  ///< non-empty, != joint
  double pitch_increment = 0.17453292519943295;  ///< rad per Move Up/Down, in (0, 1]
  double start_pitch = 0.0;        ///< rad, reset()'s pitch with control_pitch (clamped to the limits)
  double settle_tolerance = 0.02;  ///< rad, |sensed - target| that counts as arrived, in (0, 0.5]
  std::chrono::milliseconds settle_timeout{4000};  ///< longest wait for a move, 1 ms .. 60 s
  std::chrono::milliseconds poll_interval{40};     ///< between encoder reads, 1 ms .. 1 s
  /// When the robot is `anv1 nao sim` (it offers the ANV1Simulation service): reset() lets the
  /// simulator set up the scene from the seed (no person needed) and ground_truth() asks it.
  bool use_simulation_service = true;
  /// Throws ConfigError naming the field (NaoHeadConfig.<field>, NaoHeadConfig.session.<field>, ...)
  /// and its allowed range.
  void validate() const;
};

/// Called by reset() once the head is at its start: a person places the object on `side`.
using PlaceObject = std::function<void(StartSide side)>;

/// The HeadRobot on a NAO.
class NaoHead : public HeadRobot {
 public:
  /// Connects to `url` (tcp://host:port), resolves ALMotion and ALVideoDevice, reads the joint's
  /// limits, sets its stiffness and subscribes to the camera.
  NaoHead(const std::string& url, NaoHeadConfig config = {}, PlaceObject place_object = {});
  /// Releases the camera subscription (stiffness is left on, so the head does not drop).
  ~NaoHead() override;
  /// Moves the head to config.start_yaw, waits for it, then calls place_object(start); the seed is
  /// unused, a real robot's start is whatever the person sets up. Against `anv1 nao sim` (see
  /// use_simulation_service) the simulator sets up head and object from (start, seed) instead.
  void reset(StartSide start, std::uint64_t seed) override;
  /// One RGB frame from the subscription.
  Image observe() override;
  /// HeadYaw from the encoders.
  double yaw() override;
  /// HeadPitch (pitch_joint) from the encoders.
  double pitch() override;
  /// getAngles, +/- increment (clamped to the limits), setAngles at fraction_max_speed, wait: HeadYaw
  /// for Move Left/Right, HeadPitch for Move Up (the angle decreases: NAO's pitch is positive down)
  /// and Move Down. Move Up/Down without control_pitch: std::invalid_argument.
  void apply(HeadCommand command) override;
  /// Empty on a real robot; against `anv1 nao sim`, the simulator's ground truth.
  std::optional<GroundTruth> ground_truth() override;
  /// Against `anv1 nao sim`: the object's azimuth about the yaw axis (ANV1Simulation.objectAzimuth),
  /// rad. A real robot cannot say: std::logic_error without the simulation service.
  double object_azimuth();
  /// Against `anv1 nao sim`: moves the object on its arc (ANV1Simulation.setObjectAzimuth). A real
  /// robot cannot: std::logic_error without the simulation service.
  void set_object_azimuth(double rad);
  /// True when the robot is the anv1 simulator and use_simulation_service is on.
  bool simulated() const { return simulation_.has_value(); }
  /// The joint's limits, as the robot reported them.
  const JointLimits& limits() const { return limits_; }
  /// pitch_joint's limits, as the robot reported them (with control_pitch; else empty).
  const std::optional<JointLimits>& pitch_limits() const { return pitch_limits_; }
  /// The settings in force.
  const NaoHeadConfig& config() const { return config_; }
  /// Moves to `target` (clamped to the limits) and polls the encoders until within
  /// settle_tolerance or settle_timeout has passed; returns the sensed yaw.
  double move_to(double target);
  /// As move_to, for pitch_joint (needs control_pitch); returns the sensed pitch.
  double move_pitch_to(double target);

 private:
  double move_joint(const std::string& joint, const JointLimits& limits, double target);

  NaoHeadConfig config_;
  PlaceObject place_object_;
  Session session_;
  Motion motion_;
  VideoDevice video_;
  JointLimits limits_;
  std::optional<JointLimits> pitch_limits_;
  std::optional<RemoteObject> simulation_;
  std::unique_ptr<CameraSubscription> camera_;
};

/// A NaoHead for `url` (tcp://host:port), as a HeadRobot. The factory the CLI uses for --robot.
std::unique_ptr<HeadRobot> make_nao_head(const std::string& url, NaoHeadConfig config = {}, PlaceObject place_object = {});

}  // namespace anv1::nao
