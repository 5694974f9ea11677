#pragma once
/// \file A world that changed under the robot, as a HeadRobot around another one: the camera mirrored
/// left-right (as if remounted upside down about its vertical axis), or the HeadYaw motor reversed
/// (wired the other way round). The learner sees only the changed robot; a simulator's ground truth
/// is changed the same way, so rewards judged by effect (Judge::Effect) stay right.

#include <memory>
#include <optional>

#include "anv1/core/cell.hpp"
#include "anv1/core/head_robot.hpp"
#include "anv1/core/image.hpp"

namespace anv1 {

/// What changed. All false: the robot as it is.
struct WorldChange {
  bool mirror = false;       ///< observe() returns the frame mirrored left-right
  bool reverse_yaw = false;  ///< Move Left turns the head right and Move Right turns it left
};

/// `image` mirrored left-right (any channel count); throws ImageError for an invalid image.
Image mirror_image(const Image& image);
/// The cell an object in `cell` appears in after mirroring: columns swap, rows stay; None stays None.
Cell mirror_cell(Cell cell);
/// Ground truth seen through a mirrored camera: u -> 1 - u, the bearing negated, the cell mirrored.
GroundTruth mirror_truth(const GroundTruth& truth);

/// `robot` with `change` applied. Owns the robot.
class ChangedHead final : public HeadRobot {
 public:
  /// Throws std::invalid_argument for a null robot.
  ChangedHead(std::unique_ptr<HeadRobot> robot, WorldChange change);

  void reset(StartSide start, std::uint64_t seed) override;
  Image observe() override;
  double yaw() override;
  double pitch() override;
  void apply(HeadCommand command) override;
  std::optional<GroundTruth> ground_truth() override;

  const WorldChange& change() const { return change_; }
  /// The robot inside.
  HeadRobot& inner() { return *robot_; }

 private:
  std::unique_ptr<HeadRobot> robot_;
  WorldChange change_;
};

}  // namespace anv1
