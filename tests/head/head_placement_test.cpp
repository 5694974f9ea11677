// The head world's labels and object placement: projection of hand-placed objects, the camera
// queries against the pure camera geometry, the object's box, reset's start placement, collisions.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>

#include "head_test_scene.hpp"

namespace head_test {
namespace {

// ------------------------------------------------------------------------------------- projection

TEST(HeadWorld, LabelsAgreeWithTheProjectionOfHandPlacedObjects) {
  // Camera at (0, 0, 0.5) looking along +x, the default fovy (the NAO top camera's) on a square
  // image: an object at (x, y, z) projects to u = 0.5 - y / x / (2 tan(fovy/2)),
  // v = 0.5 - (z - 0.5) / x / (2 tan(fovy/2)).
  HeadWorld w(small_config(96, 96));
  ASSERT_EQ(w.config().fovy_deg, anv1::nao_spec::kTopCameraVerticalFovDeg);
  const double t = std::tan(anv1::nao_spec::kTopCameraVerticalFovDeg * kPi / 360.0);
  const double x = 1.0;
  int checked = 0;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      const double u = (col + 0.5) / 3.0, v = (row + 0.5) / 3.0;
      const double y = -(u - 0.5) * 2.0 * t * x, z = 0.5 - (v - 0.5) * 2.0 * t * x;
      w.place_object(red_box(x, y, z, 0.025));
      const auto g = w.ground_truth();
      ASSERT_TRUE(g.has_value());
      EXPECT_EQ(g->cell, anv1::cell_at(col, row)) << "col " << col << " row " << row;
      EXPECT_NEAR(g->u, u, 1e-9);
      EXPECT_NEAR(g->v, v, 1e-9);
      EXPECT_NEAR(g->bearing, std::atan2(y, x), 1e-9);
      // The rendered object is where the label says (within a pixel).
      const Blob b = object_blob(w);
      ASSERT_GT(b.pixels, 10);
      EXPECT_NEAR(b.u, u, 1.0 / 96) << "col " << col << " row " << row;
      EXPECT_NEAR(b.v, v, 1.0 / 96) << "col " << col << " row " << row;
      ++checked;
    }
  EXPECT_EQ(checked, 9);
  // Beside the view and behind the head: no cell, nothing drawn.
  for (const auto& pos : {std::array<double, 3>{1.0, 1.0, 0.5}, std::array<double, 3>{-1.0, 0.0, 0.5}}) {
    w.place_object(red_box(pos[0], pos[1], pos[2], 0.025));
    EXPECT_EQ(w.ground_truth()->cell, Cell::None);
    EXPECT_TRUE(w.project_object().fully_out_of_view);
    EXPECT_EQ(object_blob(w).pixels, 0);
  }
}

TEST(HeadWorld, LabelsFollowTheAspectRatio) {
  // 4:3 image: the horizontal field of view widens to the NAO top camera's.
  HeadWorld w(small_config(80, 60));
  const double tx = std::tan(anv1::nao_spec::kTopCameraVerticalFovDeg * kPi / 360.0) * 80.0 / 60.0;
  EXPECT_NEAR(2.0 * std::atan(tx) * 180.0 / kPi, anv1::nao_spec::kTopCameraHorizontalFovDeg, 0.01);
  const double u = 0.9;
  w.place_object(red_box(1.0, -(u - 0.5) * 2.0 * tx, 0.5, 0.02));
  EXPECT_NEAR(w.ground_truth()->u, u, 1e-9);
  EXPECT_EQ(w.ground_truth()->cell, Cell::Right);
  EXPECT_NEAR(object_blob(w).u, u, 1.5 / 80);
}

TEST(HeadWorld, UnprojectInvertsProject) {
  HeadWorld w(small_config());
  w.set_pose(0.4, -0.2);
  const auto p = w.unproject(0.2, 0.7, 0.8);
  const auto g = w.project(p);
  EXPECT_NEAR(g.u, 0.2, 1e-9);
  EXPECT_NEAR(g.v, 0.7, 1e-9);
}

TEST(HeadWorld, CameraQueriesAreTheCameraGeometryOfItsPose) {
  // Labels, placement and the pure camera functions agree: the world adds only its pose and lens.
  HeadWorld w(small_config(80, 60));
  w.set_pose(0.3, 0.1);
  const anv1::CameraPose pose = w.camera_pose();
  const anv1::CameraLens lens = w.camera_lens();
  EXPECT_EQ(pose.position, w.camera_position());
  const auto expect_lens = anv1::CameraLens::from_fovy(w.config().fovy_deg, 80, 60);
  EXPECT_EQ(lens.tan_half_fovx, expect_lens.tan_half_fovx);
  EXPECT_EQ(lens.tan_half_fovy, expect_lens.tan_half_fovy);
  const std::array<double, 3> p{1.0, 0.2, 0.4};
  const auto a = w.project(p), b = anv1::project_point(pose, lens, p);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.bearing, b.bearing);
  EXPECT_EQ(w.unproject(0.3, 0.6, 0.9), anv1::unproject_point(pose, lens, 0.3, 0.6, 0.9));
  ObjectSpec o = red_box(1.0, 0.3, 0.45, 0.04);
  o.yaw = 0.5;
  w.place_object(o);
  const auto po = w.project_object();
  const auto pb = anv1::project_box(pose, lens, o.position, anv1::object_box_corners(o));
  EXPECT_EQ(po.u_min, pb.u_min);
  EXPECT_EQ(po.u_max, pb.u_max);
  EXPECT_EQ(po.v_min, pb.v_min);
  EXPECT_EQ(po.v_max, pb.v_max);
  EXPECT_EQ(po.centre.cell, pb.centre.cell);
  EXPECT_EQ(po.fully_in_view, pb.fully_in_view);
  ASSERT_TRUE(po.fully_in_view);
  // A hidden object is out of view wherever it stands.
  o.visible = false;
  w.place_object(o);
  EXPECT_TRUE(w.project_object().fully_out_of_view);
  EXPECT_EQ(w.project_object().centre.cell, Cell::None);
  EXPECT_EQ(w.ground_truth()->cell, Cell::None);
}

TEST(HeadScene, TheObjectBoxHoldsEachShapeAndTurnsWithItsYaw) {
  ObjectSpec o = red_box(1.0, 2.0, 3.0);
  o.half_size = {0.05, 0.01, 0.02};
  o.shape = ObjectShape::Sphere;
  EXPECT_EQ(anv1::object_box_half_size(o), (std::array<double, 3>{0.05, 0.05, 0.05}));
  o.shape = ObjectShape::Cylinder;
  EXPECT_EQ(anv1::object_box_half_size(o), (std::array<double, 3>{0.05, 0.05, 0.02}));
  o.shape = ObjectShape::Sign;
  EXPECT_EQ(anv1::object_box_half_size(o), o.half_size);
  o.shape = ObjectShape::Box;
  o.half_size = {0.1, 0.02, 0.03};
  auto c = anv1::object_box_corners(o);
  EXPECT_NEAR(c[1][0], 1.1, 1e-15);  // corner 1: + local x, - local y, - local z
  EXPECT_NEAR(c[1][1], 1.98, 1e-15);
  EXPECT_NEAR(c[1][2], 2.97, 1e-15);
  EXPECT_NEAR(c[6][0], 0.9, 1e-15);  // corner 6: - x, + y, + z
  EXPECT_NEAR(c[6][1], 2.02, 1e-15);
  EXPECT_NEAR(c[6][2], 3.03, 1e-15);
  // A quarter turn swaps the box's extents along world x and y.
  o.yaw = kPi / 2;
  c = anv1::object_box_corners(o);
  for (const auto& p : c) {
    EXPECT_NEAR(std::fabs(p[0] - 1.0), 0.02, 1e-12);
    EXPECT_NEAR(std::fabs(p[1] - 2.0), 0.1, 1e-12);
  }
}

TEST(HeadWorld, ObjectMovesRightInTheImageWhenTheHeadTurnsLeft) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  const double u0 = w.ground_truth()->u;
  const Blob b0 = object_blob(w);
  w.apply(HeadCommand::MoveLeft);  // yaw increases: the head turns to its left
  const double u1 = w.ground_truth()->u;
  const Blob b1 = object_blob(w);
  EXPECT_GT(u1, u0 + 0.1);
  EXPECT_GT(b1.u, b0.u + 0.1);
  EXPECT_NEAR(b1.u, u1, 1.5 / 64);
  EXPECT_LT(w.ground_truth()->bearing, 0.0);  // the object is now to the right
  w.apply(HeadCommand::MoveRight);
  w.apply(HeadCommand::MoveRight);
  EXPECT_LT(w.ground_truth()->u, u0 - 0.1);
  EXPECT_LT(object_blob(w).u, b0.u - 0.1);
}

TEST(HeadWorld, ResetPutsTheObjectInTheStartColumnOfTheMiddleRow) {
  for (const auto& scene : {std::string(kSmallMjcf), std::string()}) {
    HeadWorldConfig c = small_config();
    c.mjcf_xml = scene;
    HeadWorld w(c);
    for (std::uint64_t seed = 0; seed < 30; ++seed) {
      const Cell expect[3] = {Cell::Left, Cell::Center, Cell::Right};
      for (int s = 0; s < 3; ++s) {
        w.reset(static_cast<anv1::StartSide>(s), seed);
        EXPECT_EQ(w.ground_truth()->cell, expect[s]) << "seed " << seed << " side " << s;
        EXPECT_NEAR(w.yaw(), 0.0, 1e-12);
        EXPECT_TRUE(w.project_object().fully_in_view);
      }
    }
  }
}

TEST(HeadWorld, ResetFailsWhenNoDrawPlacesTheObjectInsteadOfKeepingABadOne) {
  // A 1 m box at 0.55..0.85 m never fits in the image: reset used to keep the 50th bad draw.
  HeadWorldConfig c = small_config();
  anv1::ObjectSpec big;
  big.half_size = {0.5, 0.5, 0.5};
  c.object = big;
  HeadWorld w(c);
  const anv1::ObjectSpec before = w.object();
  try {
    w.reset(anv1::StartSide::Left, 1);
    FAIL() << "reset kept a placement out of view";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "HeadWorld::reset: no placement for the left start after 50 draws (50 out of view, 0 colliding): "
              "the object, start_depth_min/max or the scene leave no room");
  }
  EXPECT_EQ(w.object().position, before.position);  // the world keeps its last good object
  EXPECT_EQ(w.object().half_size, before.half_size);
}

TEST(HeadWorld, CenteringFromLeftTakesOneMoveLeft) {
  // The paper's protocol on the default scene: object left -> Move Left brings it to the centre.
  HeadWorld w;
  const double inc = w.config().yaw_increment;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    w.reset(anv1::StartSide::Left, seed);
    const double b0 = w.ground_truth()->bearing;
    w.apply(HeadCommand::MoveLeft);
    EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << "seed " << seed;
    // The head turned by the increment, so the bearing dropped by it (the camera sits ahead of the
    // yaw axis, hence the small parallax allowance).
    EXPECT_NEAR(w.ground_truth()->bearing, b0 - inc, 0.02) << "seed " << seed;
    w.reset(anv1::StartSide::Right, seed);
    w.apply(HeadCommand::MoveRight);
    EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << "seed " << seed;
    w.reset(anv1::StartSide::Center, seed);
    w.apply(HeadCommand::NoMovement);
    EXPECT_EQ(w.ground_truth()->cell, Cell::Center) << "seed " << seed;
  }
}

TEST(HeadWorld, ResetTurnsASignToFaceTheCamera) {
  HeadWorldConfig c = small_config();
  ObjectSpec sign = red_box(1, 0, 0.5);
  sign.shape = ObjectShape::Sign;
  sign.half_size = {0.004, 0.05, 0.04};
  c.object = sign;
  HeadWorld w(c);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    w.reset(anv1::StartSide::Right, seed);
    const auto& o = w.object();
    const auto cam = w.camera_position();
    const double facing = std::atan2(o.position[1] - cam[1], o.position[0] - cam[0]);
    EXPECT_LE(std::fabs(std::remainder(o.yaw - facing, 2 * kPi)), 0.3 + 1e-9);
    EXPECT_EQ(o.shape, ObjectShape::Sign);
    EXPECT_EQ(o.half_size, sign.half_size);  // the configured object, only moved
  }
}

TEST(HeadWorld, ObjectCollisionCoversTableWallAndFloor) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  EXPECT_FALSE(w.object_collides());
  w.place_object(red_box(0.8, 0.0, 0.11));  // in the table top
  EXPECT_TRUE(w.object_collides());
  w.place_object(red_box(0.8, 0.0, 0.05));  // under the table
  EXPECT_TRUE(w.object_collides());
  w.place_object(red_box(1.99, 0.0, 0.5));  // in the wall
  EXPECT_TRUE(w.object_collides());
  w.place_object(red_box(0.2, 1.0, 0.01));  // through the floor
  EXPECT_TRUE(w.object_collides());
}

}  // namespace
}  // namespace head_test
