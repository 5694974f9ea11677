#include "anv1/tasks/changed_head.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace anv1 {

Image mirror_image(const Image& image) {
  image.validate("mirror_image");
  Image out = image;
  const int c = image.channels;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      std::copy_n(image.pixel(image.width - 1 - x, y), c, out.pixel(x, y));
  return out;
}

Cell mirror_cell(Cell cell) {
  const auto col = cell_column(cell), row = cell_row(cell);
  if (!col || !row) return Cell::None;
  return cell_at(2 - *col, *row);
}

GroundTruth mirror_truth(const GroundTruth& truth) {
  GroundTruth g = truth;
  g.u = 1.0 - truth.u;
  g.bearing = -truth.bearing;
  g.cell = mirror_cell(truth.cell);
  return g;
}

ChangedHead::ChangedHead(std::unique_ptr<HeadRobot> robot, WorldChange change)
    : robot_(std::move(robot)), change_(change) {
  if (!robot_) throw std::invalid_argument("ChangedHead: no robot");
}

void ChangedHead::reset(StartSide start, std::uint64_t seed) { robot_->reset(start, seed); }

Image ChangedHead::observe() {
  Image frame = robot_->observe();
  return change_.mirror ? mirror_image(frame) : frame;
}

double ChangedHead::yaw() { return robot_->yaw(); }
double ChangedHead::pitch() { return robot_->pitch(); }

void ChangedHead::apply(HeadCommand command) {
  if (change_.reverse_yaw && command == HeadCommand::MoveLeft) command = HeadCommand::MoveRight;
  else if (change_.reverse_yaw && command == HeadCommand::MoveRight) command = HeadCommand::MoveLeft;
  robot_->apply(command);
}

std::optional<GroundTruth> ChangedHead::ground_truth() {
  std::optional<GroundTruth> truth = robot_->ground_truth();
  if (truth && change_.mirror) return mirror_truth(*truth);
  return truth;
}

}  // namespace anv1
