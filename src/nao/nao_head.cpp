// NaoHead: HeadRobot over NAOqi.
#include "anv1/nao/nao_head.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/nao/simulation_service.hpp"

namespace anv1::nao {

void NaoHeadConfig::validate() const {
  session.validate("NaoHeadConfig.session");
  camera.validate("NaoHeadConfig.camera");
  require(!joint.empty(), "NaoHeadConfig.joint", "a joint name", "an empty name");
  require_in_left_open("NaoHeadConfig.yaw_increment", yaw_increment, 0.0, 1.0);
  require_in_left_open("NaoHeadConfig.fraction_max_speed", fraction_max_speed, 0.0, 1.0);
  require_in_left_open("NaoHeadConfig.stiffness", stiffness, 0.0, 1.0);
  require_in("NaoHeadConfig.start_yaw", start_yaw, -3.2, 3.2);
  require(!pitch_joint.empty() && pitch_joint != joint, "NaoHeadConfig.pitch_joint", "a joint name other than joint",
          "'" + pitch_joint + "'");
  require_in_left_open("NaoHeadConfig.pitch_increment", pitch_increment, 0.0, 1.0);
  require_in("NaoHeadConfig.start_pitch", start_pitch, -1.6, 1.6);
  require_in_left_open("NaoHeadConfig.settle_tolerance", settle_tolerance, 0.0, 0.5);
  require_ms_in("NaoHeadConfig.settle_timeout", settle_timeout, 1, 60000);
  require_ms_in("NaoHeadConfig.poll_interval", poll_interval, 1, 1000);
}

namespace {
const NaoHeadConfig& validated(const NaoHeadConfig& c) {
  c.validate();
  return c;
}
}  // namespace

NaoHead::NaoHead(const std::string& url, NaoHeadConfig config, PlaceObject place_object)
    : config_(validated(config)), place_object_(std::move(place_object)), session_(url, config_.session),
      motion_(session_), video_(session_) {
  auto limits = motion_.get_limits(config_.joint);
  if (limits.size() != 1)
    throw ProtocolError("ALMotion.getLimits('" + config_.joint + "') gave " + std::to_string(limits.size()) +
                        " joints, expected 1");
  limits_ = limits.front();
  motion_.set_stiffnesses({config_.joint}, {config_.stiffness});
  if (config_.control_pitch) {
    auto pitch = motion_.get_limits(config_.pitch_joint);
    if (pitch.size() != 1)
      throw ProtocolError("ALMotion.getLimits('" + config_.pitch_joint + "') gave " + std::to_string(pitch.size()) +
                          " joints, expected 1");
    pitch_limits_ = pitch.front();
    motion_.set_stiffnesses({config_.pitch_joint}, {config_.stiffness});
  }
  if (config_.use_simulation_service) {
    try {
      simulation_.emplace(session_.object(kSimulationService));
    } catch (const NotFoundError&) {
      // A real robot: a person sets the scene up.
    }
  }
  camera_ = std::make_unique<CameraSubscription>(video_, config_.camera);
}

NaoHead::~NaoHead() = default;  // camera_ unsubscribes

double NaoHead::yaw() { return motion_.get_angle(config_.joint, /*use_sensors=*/true); }

Image NaoHead::observe() { return camera_->frame(); }

double NaoHead::pitch() { return motion_.get_angle(config_.pitch_joint, /*use_sensors=*/true); }

double NaoHead::move_joint(const std::string& joint, const JointLimits& limits, double target) {
  target = std::clamp(target, limits.min, limits.max);
  motion_.set_angles({joint}, {target}, config_.fraction_max_speed);
  const auto deadline = Clock::now() + config_.settle_timeout;
  double sensed = motion_.get_angle(joint, /*use_sensors=*/true);
  // Bounded in time (settle_timeout) and hence in count (timeout / poll_interval reads). A real
  // joint may stop a little short of its target; after the timeout the head is where it is.
  while (std::abs(sensed - target) > config_.settle_tolerance && Clock::now() < deadline) {
    if (config_.session.cancel && config_.session.cancel->load()) throw InterruptedError("waiting for the head interrupted");
    std::this_thread::sleep_for(config_.poll_interval);
    sensed = motion_.get_angle(joint, /*use_sensors=*/true);
  }
  return sensed;
}

double NaoHead::move_to(double target) { return move_joint(config_.joint, limits_, target); }

double NaoHead::move_pitch_to(double target) {
  if (!pitch_limits_) throw std::invalid_argument("NaoHead: moving " + config_.pitch_joint + " needs control_pitch");
  return move_joint(config_.pitch_joint, *pitch_limits_, target);
}

void NaoHead::reset(StartSide start, std::uint64_t seed) {
  if (simulation_) {
    simulation_->call(kResetSceneMethod, {Value(start_side_name(start)), Value(seed)});
    return;
  }
  move_to(config_.start_yaw);
  if (pitch_limits_) move_pitch_to(config_.start_pitch);
  if (place_object_) place_object_(start);
}

std::optional<GroundTruth> NaoHead::ground_truth() {
  if (!simulation_) return std::nullopt;
  return ground_truth_from_value(simulation_->call(kGroundTruthMethod, {}));
}

double NaoHead::object_azimuth() {
  if (!simulation_) throw std::logic_error("NaoHead: only a simulator (its ANV1Simulation service) can say where the object is");
  return simulation_->call(kObjectAzimuthMethod, {}).to_double();
}

void NaoHead::set_object_azimuth(double rad) {
  if (!simulation_) throw std::logic_error("NaoHead: only a simulator (its ANV1Simulation service) can move the object");
  simulation_->call(kSetObjectAzimuthMethod, {Value(rad)});
}

void NaoHead::apply(HeadCommand command) {
  // As the paper: read the current angle, add the increment, send the new angle.
  switch (command) {
    case HeadCommand::NoMovement: return;
    case HeadCommand::MoveLeft: move_to(yaw() + config_.yaw_increment); return;
    case HeadCommand::MoveRight: move_to(yaw() - config_.yaw_increment); return;
    case HeadCommand::MoveUp:
    case HeadCommand::MoveDown:
      if (!pitch_limits_)
        throw std::invalid_argument(std::string("NaoHead: ") + head_command_name(command) + " needs control_pitch (2-DOF)");
      // HeadPitch is positive down: up is the smaller angle.
      move_pitch_to(pitch() + (command == HeadCommand::MoveUp ? -config_.pitch_increment : config_.pitch_increment));
      return;
  }
  throw std::invalid_argument("NaoHead: no command " + std::to_string(static_cast<int>(command)));
}

std::unique_ptr<HeadRobot> make_nao_head(const std::string& url, NaoHeadConfig config, PlaceObject place_object) {
  return std::make_unique<NaoHead>(url, std::move(config), std::move(place_object));
}

}  // namespace anv1::nao
