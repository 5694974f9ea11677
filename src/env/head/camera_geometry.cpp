// Pinhole camera geometry; see include/anv1/env/camera_geometry.hpp. The dataset's bytes depend on
// these expressions' exact rounding: reorder none of them.
#include "anv1/env/camera_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "anv1/core/angles.hpp"

namespace anv1 {


CameraLens CameraLens::from_fovy(double fovy_deg, int width, int height) {
  CameraLens lens;
  lens.tan_half_fovy = std::tan(fovy_deg * kPi / 360.0);
  lens.tan_half_fovx = lens.tan_half_fovy * width / height;
  return lens;
}

std::array<double, 3> to_camera_frame(const CameraPose& pose, const std::array<double, 3>& world) {
  const auto& R = pose.rotation;  // columns: camera axes in world, so the frame change is R^T
  const double r[3] = {world[0] - pose.position[0], world[1] - pose.position[1], world[2] - pose.position[2]};
  std::array<double, 3> c{};
  for (std::size_t i = 0; i < 3; ++i) c[i] = R[i] * r[0] + R[3 + i] * r[1] + R[6 + i] * r[2];
  return c;
}

bool in_front_of_camera(const std::array<double, 3>& camera_point) { return -camera_point[2] > kMinCameraDepth; }

ImagePoint image_position(const CameraLens& lens, const std::array<double, 3>& camera_point) {
  const double depth = -camera_point[2];
  return {0.5 + camera_point[0] / depth / (2.0 * lens.tan_half_fovx),
          0.5 - camera_point[1] / depth / (2.0 * lens.tan_half_fovy)};
}

Cell cell_of(const ImagePoint& p) {
  if (!(p.u >= 0.0 && p.u < 1.0 && p.v >= 0.0 && p.v < 1.0)) return Cell::None;
  return cell_at(std::min(2, static_cast<int>(p.u * 3.0)), std::min(2, static_cast<int>(p.v * 3.0)));
}

GroundTruth project_point(const CameraPose& pose, const CameraLens& lens, const std::array<double, 3>& world) {
  const auto c = to_camera_frame(pose, world);
  GroundTruth g;
  g.bearing = std::atan2(-c[0], -c[2]);
  if (!in_front_of_camera(c)) {
    g.cell = Cell::None;
    g.u = c[0] < 0 ? -1.0 : 2.0;
    g.v = 0.5;
    return g;
  }
  const ImagePoint p = image_position(lens, c);
  g.u = p.u;
  g.v = p.v;
  g.cell = cell_of(p);
  return g;
}

std::array<double, 3> unproject_point(const CameraPose& pose, const CameraLens& lens, double u, double v,
                                      double depth) {
  const auto& R = pose.rotation;
  const double cx = (u - 0.5) * 2.0 * lens.tan_half_fovx * depth;
  const double cy = (0.5 - v) * 2.0 * lens.tan_half_fovy * depth;
  const double cz = -depth;
  std::array<double, 3> w{};
  for (std::size_t i = 0; i < 3; ++i) w[i] = pose.position[i] + R[3 * i] * cx + R[3 * i + 1] * cy + R[3 * i + 2] * cz;
  return w;
}

BoxProjection project_box(const CameraPose& pose, const CameraLens& lens, const std::array<double, 3>& centre,
                          const std::array<std::array<double, 3>, 8>& corners) {
  BoxProjection p;
  p.centre = project_point(pose, lens, centre);
  int in_front = 0, left = 0, right = 0, above = 0, below = 0, inside = 0;
  p.u_min = p.v_min = 1e300;
  p.u_max = p.v_max = -1e300;
  for (const auto& corner : corners) {
    const auto c = to_camera_frame(pose, corner);
    if (!in_front_of_camera(c)) continue;
    ++in_front;
    const ImagePoint q = image_position(lens, c);
    p.u_min = std::min(p.u_min, q.u);
    p.u_max = std::max(p.u_max, q.u);
    p.v_min = std::min(p.v_min, q.v);
    p.v_max = std::max(p.v_max, q.v);
    left += q.u < 0.0;
    right += q.u >= 1.0;
    above += q.v < 0.0;
    below += q.v >= 1.0;
    inside += (q.u >= 0.0 && q.u < 1.0 && q.v >= 0.0 && q.v < 1.0);
  }
  p.all_in_front = in_front == 8;
  p.fully_in_view = inside == 8;
  p.fully_out_of_view = in_front == 0 || (p.all_in_front && (left == 8 || right == 8 || above == 8 || below == 8));
  return p;
}

}  // namespace anv1
