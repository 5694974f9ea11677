// The object on its arc about the yaw axis (what `anv1 track` moves): HeadWorld::set_object_azimuth.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "head_test_scene.hpp"

namespace head_test {
namespace {

TEST(HeadWorldArc, MovingTheObjectKeepsItsDistanceAndHeightAndTurnsItsBearing) {
  HeadWorld w(small_config());
  w.place_object(red_box(0.7, 0.0, 0.5));
  ASSERT_NEAR(w.object_azimuth(), 0.0, 1e-12);
  ASSERT_EQ(w.ground_truth()->cell, Cell::Center);
  const double az = 20.0 * kPi / 180.0;
  w.set_object_azimuth(az);
  const ObjectSpec& o = w.object();
  EXPECT_NEAR(std::hypot(o.position[0], o.position[1]), 0.7, 1e-12);
  EXPECT_NEAR(o.position[2], 0.5, 1e-12);
  EXPECT_NEAR(o.yaw, az, 1e-12);  // it turns with the arc: the head sees the same face
  EXPECT_NEAR(w.object_azimuth(), az, 1e-12);
  // The small scene's camera sits on the yaw axis: the bearing is the azimuth.
  const auto g = w.ground_truth();
  EXPECT_EQ(g->cell, Cell::Left);
  EXPECT_NEAR(g->bearing, az, 1e-9);
  // The head turned to the same azimuth sees it in the centre again.
  w.set_pose(az, 0.0);
  EXPECT_EQ(w.ground_truth()->cell, Cell::Center);
  EXPECT_NEAR(w.ground_truth()->bearing, 0.0, 1e-9);
  EXPECT_THROW(w.set_object_azimuth(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace head_test
