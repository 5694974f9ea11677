// The tracking task's object motions, without a robot: each stays within +-range, sweep reflects at the
// ends, sine turns smoothly, walk is seeded.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "anv1/core/validate.hpp"
#include "anv1/tasks/object_motion.hpp"

using namespace anv1;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

MotionConfig motion(Motion m, double speed) {
  MotionConfig c;
  c.motion = m;
  c.speed = speed;
  return c;
}
}  // namespace

TEST(Reflect, FoldsIntoTheRangeAsBetweenTwoWalls) {
  EXPECT_DOUBLE_EQ(reflect(0.3, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(reflect(1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(reflect(1.25, 1.0), 0.75);
  EXPECT_DOUBLE_EQ(reflect(3.5, 1.0), -0.5);   // up to 1, back down to -1, up again by 0.5
  EXPECT_DOUBLE_EQ(reflect(-1.25, 1.0), -0.75);
  EXPECT_THROW(reflect(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(reflect(NAN, 1.0), std::invalid_argument);
}

TEST(ObjectPath, SweepMovesAtConstantSpeedAndReflectsAtSixtyDegrees) {
  // One increment (10 deg) a step: 10, 20, ... 60, then back 50, 40, ... -60, then up again.
  const auto p = object_path(motion(Motion::Sweep, 1.0), 20, 3);
  ASSERT_EQ(p.size(), 20u);
  const double dir = p[0] > 0 ? 1.0 : -1.0;
  const double want[20] = {10, 20, 30, 40, 50, 60, 50, 40, 30, 20, 10, 0, -10, -20, -30, -40, -50, -60, -50, -40};
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(p[static_cast<std::size_t>(k)], dir * want[k] * kDeg, 1e-9) << k;
}

TEST(ObjectPath, SweepSetsOffEitherWayDependingOnTheSeed) {
  int left = 0, right = 0;
  for (std::uint64_t s = 0; s < 32; ++s) (object_path(motion(Motion::Sweep, 0.5), 1, s)[0] > 0 ? left : right)++;
  EXPECT_GT(left, 0);
  EXPECT_GT(right, 0);
}

TEST(ObjectPath, SineGoesBackAndForthWithinTheRangeAtTheSweepsPeakSpeed) {
  const MotionConfig c = motion(Motion::Sine, 1.0);
  const auto p = object_path(c, 200, 5);
  double prev = 0, lo = 0, hi = 0;
  int turns = 0;
  double prev_step = 0;
  for (double x : p) {
    EXPECT_LE(std::abs(x), c.range + 1e-12);
    const double step = x - prev;
    EXPECT_LE(std::abs(step), c.step() + 1e-12);  // never faster than the sweep
    if (prev_step * step < 0) ++turns;
    prev_step = step, prev = x, lo = std::min(lo, x), hi = std::max(hi, x);
  }
  EXPECT_NEAR(std::abs(p[0]), c.range * std::sin(c.step() / c.range), 1e-12);
  EXPECT_GE(turns, 2);  // 200 steps of 10 deg on a 60 deg sine: more than a period (about 38 steps)
  EXPECT_GT(hi, c.range * 0.99);
  EXPECT_LT(lo, -c.range * 0.99);
}

TEST(ObjectPath, WalkIsSeededAndStaysWithinTheRange) {
  const MotionConfig c = motion(Motion::Walk, 2.0);
  const auto a = object_path(c, 5000, 11), b = object_path(c, 5000, 11), other = object_path(c, 5000, 12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  double prev = 0;
  int back = 0;
  for (double x : a) {
    EXPECT_LE(std::abs(x), c.range + 1e-12);
    EXPECT_LE(std::abs(x - prev), c.step() + 1e-12);
    prev = x;
  }
  for (std::size_t k = 2; k < a.size(); ++k) back += (a[k] - a[k - 1]) * (a[k - 1] - a[k - 2]) < 0;
  EXPECT_GT(back, 0);          // it turns back
  EXPECT_LT(back, 5000 / 2);   // but keeps its direction more often than not (persistence 0.75)
}

TEST(ObjectPath, AtSpeedZeroTheObjectStaysPut) {
  for (Motion m : {Motion::Sine, Motion::Walk, Motion::Sweep})
    for (double x : object_path(motion(m, 0.0), 10, 1)) EXPECT_EQ(x, 0.0);
}

TEST(MotionConfig, ValidateNamesTheFieldAndItsRange) {
  try {
    object_path(motion(Motion::Sweep, 5.0), 3, 1);
    FAIL() << "speed 5 accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "MotionConfig.speed must be in [0, 4], got 5");
  }
  EXPECT_THROW(object_path(motion(Motion::Sweep, 0.5), -1, 1), std::invalid_argument);
}

TEST(MotionName, RoundTripsAndRefusesOthers) {
  for (Motion m : {Motion::Sine, Motion::Walk, Motion::Sweep}) EXPECT_EQ(parse_motion(motion_name(m)), m);
  EXPECT_THROW(parse_motion("zigzag"), std::invalid_argument);
}
