// The head world's servos: moves by the increment, clamping, speed, pitch, instant poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

#include "head_test_scene.hpp"

namespace head_test {
namespace {

// ------------------------------------------------------------------------------------- motion

TEST(HeadWorld, MovesChangeTheYawByTheIncrementAndStopAtTheLimits) {
  HeadWorldConfig c = small_config();
  c.yaw_increment = 0.3;
  HeadWorld w(c);
  const double tol = c.settle_tolerance;
  double expect = 0.0;
  for (int i = 0; i < 10; ++i) {
    w.apply(HeadCommand::MoveLeft);
    expect = std::min(expect + 0.3, kYawMax);
    EXPECT_NEAR(w.yaw(), expect, 2 * tol) << "move " << i;
  }
  EXPECT_NEAR(w.yaw(), kYawMax, 2 * tol);
  EXPECT_LE(w.yaw_target(), kYawMax);
  const double at_limit = w.yaw();
  w.apply(HeadCommand::NoMovement);
  EXPECT_NEAR(w.yaw(), at_limit, 2 * tol);
  for (int i = 0; i < 20; ++i) w.apply(HeadCommand::MoveRight);
  EXPECT_NEAR(w.yaw(), -kYawMax, 2 * tol);
  w.apply(HeadCommand::MoveLeft);
  EXPECT_NEAR(w.yaw(), -kYawMax + 0.3, 2 * tol);
}

TEST(HeadWorld, ConfiguredLimitsClampCommands) {
  HeadWorldConfig c = small_config();
  c.yaw_min = -0.25;
  c.yaw_max = 0.25;
  HeadWorld w(c);
  w.apply(HeadCommand::MoveLeft);
  w.apply(HeadCommand::MoveLeft);
  EXPECT_NEAR(w.yaw(), 0.25, 2 * c.settle_tolerance);
  EXPECT_EQ(w.yaw_limits(), std::make_pair(-0.25, 0.25));
  w.set_yaw_target(-5.0);
  EXPECT_DOUBLE_EQ(w.yaw_target(), -0.25);
}

TEST(HeadWorld, SetYawTargetMovesAtTheRequestedSpeed) {
  HeadWorldConfig c = small_config();
  HeadWorld w(c);
  EXPECT_THROW(w.set_yaw_target(1.0, 0.0), anv1::ConfigError);
  EXPECT_THROW(w.set_yaw_target(1.0, 1.5), anv1::ConfigError);
  EXPECT_THROW(w.set_yaw_target(std::nan(""), 1.0), anv1::ConfigError);
  EXPECT_THROW(w.set_pitch_target(0.1, 2.0), anv1::ConfigError);
  EXPECT_THROW(w.step(-1.0), anv1::ConfigError);
  EXPECT_THROW(w.set_pose(0.0, std::nan("")), anv1::ConfigError);
  w.set_yaw_target(1.0, 0.1);  // 0.827 rad/s
  w.step(0.5);
  EXPECT_LT(w.yaw(), 0.1 * c.max_speed * 0.5 + 0.01);
  EXPECT_GT(w.yaw(), 0.1 * c.max_speed * 0.5 - 0.08);  // the servo lags its set point a little
  EXPECT_TRUE(w.settle());
  EXPECT_NEAR(w.yaw(), 1.0, c.settle_tolerance);
  const double t_slow = w.sim_time();
  w.set_yaw_target(0.0, 1.0);
  EXPECT_TRUE(w.settle());
  EXPECT_LT(w.sim_time() - t_slow, 0.5);  // 1 rad at 8.27 rad/s
  EXPECT_NEAR(w.yaw(), 0.0, c.settle_tolerance);
}

TEST(HeadWorld, PitchMovesTheViewUpAndDown) {
  HeadWorld w(small_config());
  w.place_object(red_box(1.0, 0.0, 0.5));
  w.set_pitch_target(0.3);  // positive pitch looks down: the object rises in the image
  ASSERT_TRUE(w.settle());
  EXPECT_NEAR(w.pitch(), 0.3, 0.003);
  EXPECT_LT(w.ground_truth()->v, 0.3);
  EXPECT_LT(object_blob(w).v, 0.3);
}

TEST(HeadWorld, SetPoseIsInstantAndClamped) {
  HeadWorld w(small_config());
  w.set_pose(5.0, -5.0);
  EXPECT_DOUBLE_EQ(w.yaw(), kYawMax);
  EXPECT_DOUBLE_EQ(w.pitch(), anv1::nao_spec::kHeadPitchMin);
  EXPECT_TRUE(w.settle());
}

}  // namespace
}  // namespace head_test
