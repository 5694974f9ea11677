#pragma once
/// \file The HeadRobot interface: what the object-centering experiment needs of a robot head.
/// Implemented by the MuJoCo head world (env) and by the NAO client (nao), so one experiment runs
/// on either.

#include <cstdint>
#include <optional>
#include <string>

#include "anv1/core/cell.hpp"
#include "anv1/core/image.hpp"

namespace anv1 {

/// The control net's three actions, in output-neuron order.
enum class HeadCommand : int { MoveLeft = 0, NoMovement = 1, MoveRight = 2 };

/// Number of head commands.
inline constexpr int kNumHeadCommands = 3;

/// Name of a command ("move-left", "no-movement", "move-right").
inline const char* head_command_name(HeadCommand c) {
  switch (c) {
    case HeadCommand::MoveLeft: return "move-left";
    case HeadCommand::NoMovement: return "no-movement";
    case HeadCommand::MoveRight: return "move-right";
  }
  return "?";
}

/// Where the object starts relative to the head's view, per the paper's three experiments.
enum class StartSide : int { Left = 0, Center = 1, Right = 2 };

/// "left", "center", "right".
inline const char* start_side_name(StartSide s) {
  switch (s) {
    case StartSide::Left: return "left";
    case StartSide::Center: return "center";
    case StartSide::Right: return "right";
  }
  return "?";
}

/// Parses "left" | "center" | "right"; throws std::invalid_argument otherwise.
inline StartSide parse_start_side(const std::string& s) {
  if (s == "left") return StartSide::Left;
  if (s == "center") return StartSide::Center;
  if (s == "right") return StartSide::Right;
  throw std::invalid_argument("start must be left, center or right, got '" + s + "'");
}

/// What a simulator knows and a real robot does not: where the object really is.
struct GroundTruth {
  Cell cell = Cell::None;   ///< 3x3 cell of the object's projected centre, or None when out of view
  double u = 0.0;           ///< projected centre, normalised image x in [0,1] (left to right)
  double v = 0.0;           ///< projected centre, normalised image y in [0,1] (top to bottom)
  double bearing = 0.0;     ///< object's azimuth relative to the camera axis, radians (positive = left)
};

/// A robot head with one controlled joint (HeadYaw) and a camera.
/// Positive yaw turns the head to the robot's left (NAO convention); MoveLeft increases the yaw.
class HeadRobot {
 public:
  virtual ~HeadRobot() = default;
  /// Puts the head (and, in simulation, the object) at an experiment's start; `seed` fixes any
  /// random variation, so the same seed gives the same start.
  virtual void reset(StartSide start, std::uint64_t seed) = 0;
  /// One camera frame, RGB.
  virtual Image observe() = 0;
  /// Current HeadYaw in radians.
  virtual double yaw() = 0;
  /// Reads the yaw, adds or subtracts the fixed increment (clamped to the joint range), moves the
  /// head there and returns once the motion has settled.
  virtual void apply(HeadCommand command) = 0;
  /// The object's true position where the robot knows it (simulators); empty on a real robot.
  virtual std::optional<GroundTruth> ground_truth() { return std::nullopt; }
};

}  // namespace anv1
