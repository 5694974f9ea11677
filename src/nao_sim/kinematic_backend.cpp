// A kinematic stand-in for the MuJoCo head world: constant-speed yaw, a pinhole view of a red disc.
#include "anv1/nao_sim/kinematic_backend.hpp"

#include <algorithm>
#include <cmath>

#include "anv1/core/validate.hpp"

namespace anv1::nao {

namespace {

// The pinhole camera's horizontal field of view: the NAO top camera's.
const double kHorizontalFov = nao_spec::kTopCameraHorizontalFovDeg * M_PI / 180.0;

}  // namespace

KinematicBackend::KinematicBackend(double bearing, std::pair<double, double> limits) : bearing_(bearing), limits_(limits) {
  require(limits.first < limits.second, "KinematicBackend.limits", "min < max",
          format_number(limits.first) + ", " + format_number(limits.second));
}

void KinematicBackend::set_yaw_target(double target, double fraction) {
  target_ = std::clamp(target, limits_.first, limits_.second);
  speed_ = std::clamp(fraction, 0.0, 1.0) * max_yaw_velocity();
}

void KinematicBackend::advance(double seconds) {
  const double step = speed_ * seconds;
  const double d = target_ - yaw_;
  yaw_ = std::abs(d) <= step ? target_ : yaw_ + std::copysign(step, d);
}

bool KinematicBackend::reset_scene(StartSide side, std::uint64_t seed) {
  if (!is_middle_row(side)) return false;  // a yaw-only view: the disc has no row to start in
  const double base = side == StartSide::Left ? 0.35 : side == StartSide::Right ? -0.35 : 0.0;
  bearing_ = base + (static_cast<double>(seed % 61) - 30.0) * 0.001;
  yaw_ = target_ = 0.0;
  return true;
}

std::optional<GroundTruth> KinematicBackend::ground_truth() {
  GroundTruth g;
  g.bearing = bearing_ - yaw_;
  const double hfov = kHorizontalFov;
  g.v = 0.5;
  if (std::abs(g.bearing) >= M_PI / 2.0) return g;  // behind: Cell::None
  g.u = 0.5 - std::tan(g.bearing) / (2.0 * std::tan(hfov / 2.0));
  if (g.u >= 0.0 && g.u < 1.0) g.cell = cell_at(static_cast<int>(g.u * 3.0), 1);
  return g;
}

Image KinematicBackend::render(int width, int height) {
  Image img(width, height, 3);
  const double hfov = kHorizontalFov;
  const double focal = (width / 2.0) / std::tan(hfov / 2.0);
  const double rel = bearing_ - yaw_;  // positive: object to the camera's left
  const bool visible = std::abs(rel) < M_PI / 2.0;
  const double cx = width / 2.0 - focal * std::tan(rel), cy = height / 2.0;
  const double radius = std::max(2.0, width / 12.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      const bool in_disc = visible && std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= radius;
      p[0] = in_disc ? 220 : 90;
      p[1] = in_disc ? 30 : 90;
      p[2] = in_disc ? 30 : 100;
    }
  return img;
}

}  // namespace anv1::nao
