// The object in the MuJoCo scene: its mocap pose, overlap and occlusion (see object_placement.hpp).
#include "object_placement.hpp"

#include <cmath>

namespace anv1::head_detail {

void write_object_pose(const HeadModel::Impl& model, mjData* d, const ObjectSpec& o) {
  mjtNum* p = d->mocap_pos + 3 * model.object_mocap;
  mjtNum* q = d->mocap_quat + 4 * model.object_mocap;
  for (int i = 0; i < 3; ++i) p[i] = o.position[static_cast<std::size_t>(i)];
  q[0] = std::cos(o.yaw / 2);
  q[1] = 0;
  q[2] = 0;
  q[3] = std::sin(o.yaw / 2);
}

bool object_collides(const HeadModel::Impl& model, const mjData* d, const ObjectSpec& o) {
  if (!o.visible) return false;
  // The world-axis-aligned box that holds the object's box turned by its yaw.
  const std::array<double, 3> h = object_box_half_size(o);
  const double cs = std::fabs(std::cos(o.yaw)), sn = std::fabs(std::sin(o.yaw));
  const double ex[3] = {cs * h[0] + sn * h[1], sn * h[0] + cs * h[1], h[2]};
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = o.position[static_cast<std::size_t>(k)] - ex[k];
    hi[k] = o.position[static_cast<std::size_t>(k)] + ex[k];
  }
  if (lo[2] < 0.0) return true;
  const mjModel* m = model.m;
  auto overlaps = [&](int g, bool down_to_floor) {
    const mjtNum* p = d->geom_xpos + 3 * g;
    const mjtNum* R = d->geom_xmat + 9 * g;
    const mjtNum* s = m->geom_size + 3 * g;
    for (int k = 0; k < 3; ++k) {
      const double e = std::fabs(R[3 * k]) * s[0] + std::fabs(R[3 * k + 1]) * s[1] + std::fabs(R[3 * k + 2]) * s[2];
      double glo = p[k] - e;
      const double ghi = p[k] + e;
      if (down_to_floor && k == 2) glo = 0.0;
      if (hi[k] <= glo || lo[k] >= ghi) return false;
    }
    return true;
  };
  if (overlaps(model.table_geom, true)) return true;
  for (int g : model.backdrop_geoms)
    if (overlaps(g, false)) return true;
  return false;
}

bool object_occluded(const HeadModel::Impl& model, const mjData* d, const std::array<double, 3>& camera,
                     const ObjectSpec& o) {
  if (!o.visible) return false;
  mjtNum pnt[3] = {camera[0], camera[1], camera[2]};
  mjtNum vec[3];
  double dist = 0;
  for (int k = 0; k < 3; ++k) {
    vec[k] = o.position[static_cast<std::size_t>(k)] - camera[static_cast<std::size_t>(k)];
    dist += vec[k] * vec[k];
  }
  dist = std::sqrt(dist);
  if (dist <= 0) return false;
  for (auto& x : vec) x /= dist;
  // Groups 0-2 only: the robot's own geoms (group 3) and the object's model geom are skipped.
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
  int hit = -1;
  const mjtNum at = mj_ray(model.m, d, pnt, vec, groups, 1, model.object_body, &hit);
  return at >= 0 && at < dist;
}

}  // namespace anv1::head_detail
