#pragma once
/// \file The HeadRobot interface: what the object-centering experiment needs of a robot head.
/// Implemented by the MuJoCo head world (env) and by the NAO client (nao), so one experiment runs
/// on either.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "anv1/core/cell.hpp"
#include "anv1/core/image.hpp"

namespace anv1 {

/// The head's actions, in output-neuron order. A 1-DOF control net has the first three outputs
/// (the paper's, unchanged); a 2-DOF net has all five. New commands go at the end so that 1-DOF
/// genomes, checkpoints and records keep their meaning.
enum class HeadCommand : int { MoveLeft = 0, NoMovement = 1, MoveRight = 2, MoveUp = 3, MoveDown = 4 };

/// Number of head commands (both axes).
inline constexpr int kNumHeadCommands = 5;

/// Number of commands, and of control-net outputs, with `dof` controlled joints: 3 (yaw) or 5
/// (yaw and pitch); throws std::invalid_argument for another dof.
inline int head_command_count(int dof) {
  if (dof == 1) return 3;
  if (dof == 2) return kNumHeadCommands;
  throw std::invalid_argument("dof must be 1 or 2, got " + std::to_string(dof));
}

/// Name of a command ("move-left", "no-movement", "move-right", "move-up", "move-down").
inline const char* head_command_name(HeadCommand c) {
  switch (c) {
    case HeadCommand::MoveLeft: return "move-left";
    case HeadCommand::NoMovement: return "no-movement";
    case HeadCommand::MoveRight: return "move-right";
    case HeadCommand::MoveUp: return "move-up";
    case HeadCommand::MoveDown: return "move-down";
  }
  return "?";
}

/// Where the object starts in the head's view: one of the 9 cells. The paper's three experiments are
/// the middle row (Left, Center, Right: values 0..2, unchanged, as the reset seeds derive from them);
/// the other six are the 2-DOF starts.
enum class StartSide : int {
  Left = 0, Center = 1, Right = 2,
  TopLeft = 3, Top = 4, TopRight = 5,
  BottomLeft = 6, Bottom = 7, BottomRight = 8
};

/// Number of start positions (all nine cells).
inline constexpr int kNumStartSides = 9;

/// "left", "center", "right", "top-left", "top", "top-right", "bottom-left", "bottom", "bottom-right".
inline const char* start_side_name(StartSide s) {
  switch (s) {
    case StartSide::Left: return "left";
    case StartSide::Center: return "center";
    case StartSide::Right: return "right";
    case StartSide::TopLeft: return "top-left";
    case StartSide::Top: return "top";
    case StartSide::TopRight: return "top-right";
    case StartSide::BottomLeft: return "bottom-left";
    case StartSide::Bottom: return "bottom";
    case StartSide::BottomRight: return "bottom-right";
  }
  return "?";
}

/// Parses a start_side_name; throws std::invalid_argument otherwise.
inline StartSide parse_start_side(const std::string& s) {
  for (int i = 0; i < kNumStartSides; ++i)
    if (s == start_side_name(static_cast<StartSide>(i))) return static_cast<StartSide>(i);
  throw std::invalid_argument(
      "start must be left, center, right, top-left, top, top-right, bottom-left, bottom or bottom-right, got '" + s +
      "'");
}

/// True for a valid StartSide value (0..8).
inline bool is_start_side(StartSide s) {
  return static_cast<int>(s) >= 0 && static_cast<int>(s) < kNumStartSides;
}

/// The cell a start puts the object in; throws std::invalid_argument for a value outside the enum.
inline Cell start_cell(StartSide s) {
  switch (s) {
    case StartSide::Left: return Cell::Left;
    case StartSide::Center: return Cell::Center;
    case StartSide::Right: return Cell::Right;
    case StartSide::TopLeft: return Cell::TopLeft;
    case StartSide::Top: return Cell::TopCenter;
    case StartSide::TopRight: return Cell::TopRight;
    case StartSide::BottomLeft: return Cell::BottomLeft;
    case StartSide::Bottom: return Cell::BottomCenter;
    case StartSide::BottomRight: return Cell::BottomRight;
  }
  throw std::invalid_argument("no start " + std::to_string(static_cast<int>(s)));
}

/// Whether a start is one of the paper's (the middle row), the only ones a 1-DOF head can centre.
inline bool is_middle_row(StartSide s) {
  return s == StartSide::Left || s == StartSide::Center || s == StartSide::Right;
}

/// What a simulator knows and a real robot does not: where the object really is.
struct GroundTruth {
  Cell cell = Cell::None;   ///< 3x3 cell of the object's projected centre, or None when out of view
  double u = 0.0;           ///< projected centre, normalised image x in [0,1] (left to right)
  double v = 0.0;           ///< projected centre, normalised image y in [0,1] (top to bottom)
  double bearing = 0.0;     ///< object's azimuth relative to the camera axis, radians (positive = left)
};

/// A robot head with two joints (HeadYaw, HeadPitch) and a camera; the 1-DOF experiment moves the
/// yaw only. NAO conventions: positive yaw turns the head to the robot's left (MoveLeft increases the
/// yaw); positive pitch looks down, so MoveUp decreases the pitch (the object then moves down in the
/// image) and MoveDown increases it.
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
  /// Current HeadPitch in radians (positive looks down).
  virtual double pitch() = 0;
  /// Reads the joint the command moves (yaw for Move Left/Right, pitch for Move Up/Down), adds or
  /// subtracts its fixed increment (clamped to the joint range), moves the head there and returns
  /// once the motion has settled. No Movement does nothing.
  virtual void apply(HeadCommand command) = 0;
  /// The object's true position where the robot knows it (simulators); empty on a real robot.
  virtual std::optional<GroundTruth> ground_truth() { return std::nullopt; }
};

}  // namespace anv1
