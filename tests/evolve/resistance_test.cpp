#include <gtest/gtest.h>

#include "anv1/evolve/resistance.hpp"

using namespace anv1;

TEST(MutationResistance, FollowsAScriptedHistoryOfStagnationAndJumps) {
  MutationResistance r;
  // metric:    100    104     95     96     200    201    100
  // change:     -    +4%    -8.7%  +1.1%  +108%  +0.5%  -50%
  // stagnant:   -     yes    no     yes     no     yes    no
  const double metrics[] = {100, 104, 95, 96, 200, 201, 100};
  const double expected[] = {0.95, 0.90, 0.95, 0.90, 0.95, 0.90, 0.95};
  for (int i = 0; i < 7; ++i) {
    r.update(metrics[i]);
    EXPECT_DOUBLE_EQ(r.value(), expected[i]) << "after generation " << i;
  }
}

TEST(MutationResistance, DropsCumulativelyDownToTheFloor) {
  MutationResistance r({0.95, 0.05, 0.8, -0.05, 0.10, ResistanceMetric::Winner});
  const double want[] = {0.95, 0.90, 0.85, 0.80, 0.80, 0.80};
  for (double w : want) {
    r.update(50);
    EXPECT_DOUBLE_EQ(r.value(), w);
  }
  EXPECT_NEAR(r.mutation_probability(), 0.2, 1e-12);
}

TEST(MutationResistance, IntervalBoundsAreInclusive) {
  MutationResistance r;
  r.update(100);
  r.update(110);  // exactly +10%
  EXPECT_DOUBLE_EQ(r.value(), 0.90);
  r.update(104.5);  // exactly -5%
  EXPECT_DOUBLE_EQ(r.value(), 0.85);
  r.update(115.0);  // +10.05%: a jump
  EXPECT_DOUBLE_EQ(r.value(), 0.95);
}

TEST(MutationResistance, ZeroToZeroIsStagnantAndZeroToPositiveIsAJump) {
  EXPECT_EQ(relative_change(0, 0), 0.0);
  EXPECT_TRUE(std::isinf(relative_change(0, 3)));
  MutationResistance r;
  r.update(0);
  r.update(0);
  EXPECT_DOUBLE_EQ(r.value(), 0.90);
  r.update(1);
  EXPECT_DOUBLE_EQ(r.value(), 0.95);
}

TEST(ResistanceConfig, ValidationNamesTheField) {
  ResistanceConfig c;
  c.floor = 0.99;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ResistanceConfig.floor must be in [0, 0.95], got 0.99"), std::string::npos);
  }
  c = {};
  c.stagnation_low = 0.2;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.start = 1.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}
