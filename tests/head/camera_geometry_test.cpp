// Camera geometry without a renderer: known poses and points, the field of view, round trips
// through unproject and project, points behind the camera, and box visibility.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "anv1/core/nao_spec.hpp"
#include "anv1/env/camera_geometry.hpp"

namespace {

using anv1::CameraLens;
using anv1::CameraPose;
using anv1::Cell;
using Vec = std::array<double, 3>;
using Mat = std::array<double, 9>;

constexpr double kPi = 3.14159265358979323846;

Mat multiply(const Mat& a, const Mat& b) {
  Mat c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

// The head world's camera at zero yaw and pitch: looking along world +x, image right = world -y,
// image up = world +z (MJCF xyaxes "0 -1 0 0 0 1"). Columns: camera x, y, z axes in world.
constexpr Mat kLookAlongX = {0, 0, -1, -1, 0, 0, 0, 1, 0};

// The camera turned by `yaw` about world z and pitched down by `pitch` (the head's joints).
CameraPose head_pose(Vec position, double yaw, double pitch) {
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const Mat rz = {cy, -sy, 0, sy, cy, 0, 0, 0, 1};
  const Mat ry = {cp, 0, sp, 0, 1, 0, -sp, 0, cp};
  return {position, multiply(multiply(rz, ry), kLookAlongX)};
}

CameraPose along_x_at_half_metre() { return {{0.0, 0.0, 0.5}, kLookAlongX}; }

TEST(CameraLens, FromFovyFollowsTheAspectRatio) {
  const CameraLens square = CameraLens::from_fovy(47.6, 64, 64);
  EXPECT_NEAR(square.tan_half_fovy, std::tan(23.8 * kPi / 180.0), 1e-15);
  EXPECT_DOUBLE_EQ(square.tan_half_fovx, square.tan_half_fovy);
  // The NAO top camera's 4:3 image: its vertical field of view gives its horizontal one.
  const CameraLens vga = CameraLens::from_fovy(anv1::nao_spec::kTopCameraVerticalFovDeg,
                                               anv1::nao_spec::kTopCameraWidth, anv1::nao_spec::kTopCameraHeight);
  EXPECT_NEAR(2.0 * std::atan(vga.tan_half_fovx) * 180.0 / kPi, anv1::nao_spec::kTopCameraHorizontalFovDeg, 0.01);
  EXPECT_DOUBLE_EQ(vga.tan_half_fovx, vga.tan_half_fovy * 4.0 / 3.0);
}

TEST(CameraGeometry, IdentityPoseLooksDownMinusZ) {
  const CameraPose pose;  // at the origin, x right, y up, looking along -z
  const CameraLens lens{0.5, 0.25};
  const auto g = anv1::project_point(pose, lens, {0.0, 0.0, -2.0});
  EXPECT_DOUBLE_EQ(g.u, 0.5);
  EXPECT_DOUBLE_EQ(g.v, 0.5);
  EXPECT_EQ(g.cell, Cell::Center);
  EXPECT_DOUBLE_EQ(g.bearing, 0.0);
  // At depth 2 the image spans x in [-1, 1] and y in [-0.5, 0.5]; +y is up, so v falls.
  const auto corner = anv1::project_point(pose, lens, {0.5, 0.25, -2.0});
  EXPECT_DOUBLE_EQ(corner.u, 0.75);
  EXPECT_DOUBLE_EQ(corner.v, 0.25);
  EXPECT_EQ(corner.cell, Cell::TopRight);
  EXPECT_NEAR(corner.bearing, -std::atan2(0.5, 2.0), 1e-15);  // to the right: negative
}

TEST(CameraGeometry, KnownPointsOfTheHeadCamera) {
  // Camera at (0, 0, 0.5) looking along +x: a point (x, y, z) lands at
  // u = 0.5 - y / x / (2 tan(fovx/2)), v = 0.5 - (z - 0.5) / x / (2 tan(fovy/2)).
  const CameraPose pose = along_x_at_half_metre();
  const CameraLens lens = CameraLens::from_fovy(47.6, 80, 60);
  const double tx = lens.tan_half_fovx, ty = lens.tan_half_fovy;
  for (const Vec& p : {Vec{1.0, 0.1, 0.6}, Vec{0.7, -0.2, 0.3}, Vec{2.0, 0.9, 0.5}}) {
    const auto g = anv1::project_point(pose, lens, p);
    EXPECT_NEAR(g.u, 0.5 - p[1] / p[0] / (2 * tx), 1e-12);
    EXPECT_NEAR(g.v, 0.5 - (p[2] - 0.5) / p[0] / (2 * ty), 1e-12);
    EXPECT_NEAR(g.bearing, std::atan2(p[1], p[0]), 1e-12);
  }
  const auto c = anv1::to_camera_frame(pose, {1.0, 0.1, 0.6});
  EXPECT_NEAR(c[0], -0.1, 1e-15);  // world +y is image left
  EXPECT_NEAR(c[1], 0.1, 1e-15);   // world +z is image up
  EXPECT_NEAR(c[2], -1.0, 1e-15);  // in front: negative z
}

TEST(CameraGeometry, CellsSplitTheImageIntoThirds) {
  EXPECT_EQ(anv1::cell_of({0.0, 0.0}), Cell::TopLeft);
  EXPECT_EQ(anv1::cell_of({0.34, 0.5}), Cell::Center);
  EXPECT_EQ(anv1::cell_of({0.999, 0.999}), Cell::BottomRight);
  EXPECT_EQ(anv1::cell_of({1.0 / 3.0, 2.0 / 3.0}), Cell::BottomCenter);
  EXPECT_EQ(anv1::cell_of({1.0, 0.5}), Cell::None);  // the right edge is outside
  EXPECT_EQ(anv1::cell_of({0.5, -1e-12}), Cell::None);
  EXPECT_EQ(anv1::cell_of({0.5, 1.0}), Cell::None);
}

TEST(CameraGeometry, ProjectUndoesUnprojectForAnyPose) {
  const CameraLens lens = CameraLens::from_fovy(47.64, 64, 48);
  int checked = 0;
  for (double yaw : {-2.0, -0.4, 0.0, 0.9})
    for (double pitch : {-0.6, 0.0, 0.5}) {
      const CameraPose pose = head_pose({0.05, -0.02, 0.5}, yaw, pitch);
      for (double u : {-0.5, 0.0, 0.2, 0.5, 0.99, 1.7})
        for (double v : {-0.3, 0.1, 0.5, 0.8, 1.4})
          for (double depth : {0.2, 0.8, 3.0}) {
            const Vec w = anv1::unproject_point(pose, lens, u, v, depth);
            const auto g = anv1::project_point(pose, lens, w);
            EXPECT_NEAR(g.u, u, 1e-12) << yaw << " " << pitch << " " << u << " " << v << " " << depth;
            EXPECT_NEAR(g.v, v, 1e-12) << yaw << " " << pitch << " " << u << " " << v << " " << depth;
            EXPECT_EQ(g.cell, anv1::cell_of({g.u, g.v}));
            // The depth is the distance along the optical axis.
            EXPECT_NEAR(-anv1::to_camera_frame(pose, w)[2], depth, 1e-12);
            ++checked;
          }
    }
  EXPECT_EQ(checked, 4 * 3 * 6 * 5 * 3);
}

TEST(CameraGeometry, TheImageCentreLiesOnTheTurnedAxis) {
  // Yawing the head by a turns the optical axis by a: the centre of the image at depth 1 lies at
  // (cos a, sin a) from the camera, and a world point there has bearing 0.
  const CameraLens lens = CameraLens::from_fovy(47.6, 64, 64);
  for (double a : {-1.0, 0.3, 2.0}) {
    const CameraPose pose = head_pose({0.0, 0.0, 0.5}, a, 0.0);
    const Vec w = anv1::unproject_point(pose, lens, 0.5, 0.5, 1.0);
    EXPECT_NEAR(w[0], std::cos(a), 1e-12);
    EXPECT_NEAR(w[1], std::sin(a), 1e-12);
    EXPECT_NEAR(w[2], 0.5, 1e-12);
    EXPECT_NEAR(anv1::project_point(pose, lens, w).bearing, 0.0, 1e-12);
  }
  // Pitching down (positive) moves a point straight ahead up in the image.
  const CameraPose down = head_pose({0.0, 0.0, 0.5}, 0.0, 0.3);
  EXPECT_LT(anv1::project_point(down, lens, {1.0, 0.0, 0.5}).v, 0.5);
}

TEST(CameraGeometry, PointsBehindTheCameraHaveNoCell) {
  const CameraPose pose = along_x_at_half_metre();
  const CameraLens lens = CameraLens::from_fovy(47.6, 64, 64);
  const auto left = anv1::project_point(pose, lens, {-1.0, 0.3, 0.5});  // behind, to the left
  EXPECT_EQ(left.cell, Cell::None);
  EXPECT_DOUBLE_EQ(left.u, -1.0);
  EXPECT_DOUBLE_EQ(left.v, 0.5);
  EXPECT_GT(left.bearing, kPi / 2);
  const auto right = anv1::project_point(pose, lens, {-1.0, -0.3, 0.5});
  EXPECT_EQ(right.cell, Cell::None);
  EXPECT_DOUBLE_EQ(right.u, 2.0);
  EXPECT_LT(right.bearing, -kPi / 2);
  // On the camera's plane, and the camera's own centre, count as behind.
  EXPECT_EQ(anv1::project_point(pose, lens, {0.0, 0.2, 0.6}).cell, Cell::None);
  EXPECT_EQ(anv1::project_point(pose, lens, pose.position).cell, Cell::None);
  EXPECT_FALSE(anv1::in_front_of_camera({0.0, 0.0, -anv1::kMinCameraDepth}));
  EXPECT_TRUE(anv1::in_front_of_camera({0.0, 0.0, -2 * anv1::kMinCameraDepth}));
  EXPECT_FALSE(anv1::in_front_of_camera({0.0, 0.0, 1.0}));
}

// The corners of an axis-aligned box of half size h about c.
std::array<Vec, 8> box(const Vec& c, double h) {
  std::array<Vec, 8> corners{};
  for (int k = 0; k < 8; ++k)
    corners[static_cast<std::size_t>(k)] = {c[0] + (k & 1 ? h : -h), c[1] + (k & 2 ? h : -h), c[2] + (k & 4 ? h : -h)};
  return corners;
}

TEST(CameraGeometry, BoxProjectionBoundsAndVisibility) {
  const CameraPose pose = along_x_at_half_metre();
  const CameraLens lens = CameraLens::from_fovy(47.6, 64, 64);
  const double t = lens.tan_half_fovy;

  // Straight ahead: in view, centred, its image side spanning the near face's 2 h / (x - h) / (2 t).
  const Vec ahead{1.0, 0.0, 0.5};
  const auto in = anv1::project_box(pose, lens, ahead, box(ahead, 0.05));
  EXPECT_TRUE(in.all_in_front);
  EXPECT_TRUE(in.fully_in_view);
  EXPECT_FALSE(in.fully_out_of_view);
  EXPECT_EQ(in.centre.cell, Cell::Center);
  EXPECT_NEAR(in.u_max - in.u_min, 0.1 / 0.95 / (2 * t), 1e-12);
  EXPECT_NEAR(in.v_max - in.v_min, 0.1 / 0.95 / (2 * t), 1e-12);
  EXPECT_NEAR(0.5 * (in.u_min + in.u_max), 0.5, 1e-12);

  // Beyond the left edge (world +y), beyond the bottom (below the view): out of view, in front.
  for (const Vec& c : {Vec{1.0, 1.0, 0.5}, Vec{1.0, 0.0, -0.5}}) {
    const auto out = anv1::project_box(pose, lens, c, box(c, 0.05));
    EXPECT_TRUE(out.all_in_front);
    EXPECT_TRUE(out.fully_out_of_view);
    EXPECT_FALSE(out.fully_in_view);
    EXPECT_EQ(out.centre.cell, Cell::None);
  }

  // Straddling the image edge: neither in view nor surely out of it.
  const Vec edge{1.0, t, 0.5};
  const auto part = anv1::project_box(pose, lens, edge, box(edge, 0.05));
  EXPECT_FALSE(part.fully_in_view);
  EXPECT_FALSE(part.fully_out_of_view);

  // Wholly behind the camera: out of view, no corner in front.
  const Vec behind{-1.0, 0.0, 0.5};
  const auto back = anv1::project_box(pose, lens, behind, box(behind, 0.05));
  EXPECT_FALSE(back.all_in_front);
  EXPECT_TRUE(back.fully_out_of_view);
  EXPECT_FALSE(back.fully_in_view);

  // Around the camera (corners on both sides of it): it may be seen, so it is not out of view.
  const Vec around{0.0, 0.0, 0.5};
  const auto both = anv1::project_box(pose, lens, around, box(around, 0.05));
  EXPECT_FALSE(both.all_in_front);
  EXPECT_FALSE(both.fully_out_of_view);
  EXPECT_FALSE(both.fully_in_view);
}

}  // namespace
