// anv1::core's seeded random numbers: deterministic everywhere, derived seeds independent of order.
#include <gtest/gtest.h>

#include <vector>

#include "anv1/core/rng.hpp"

using namespace anv1;

TEST(Rng, IsDeterministicAndDerivedSeedsDiffer) {
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(derive_seed(1, {0, 1}), derive_seed(1, {1, 0}));
  EXPECT_NE(derive_seed(1, {0}), derive_seed(2, {0}));
  EXPECT_EQ(derive_seed(1, {3, 4}), derive_seed(1, {3, 4}));
  // Golden value from an independent Python transcription of SplitMix64 seeding + xoshiro256**.
  Rng g(42);
  EXPECT_EQ(g.next(), 0x15780b2e0c2ec716ULL);
}

TEST(Rng, BoundedDrawsAreUniform) {
  Rng r(3);
  std::vector<int> c(6, 0);
  for (int i = 0; i < 60000; ++i) ++c[static_cast<std::size_t>(r.below(6))];
  for (int x : c) EXPECT_NEAR(x / 60000.0, 1.0 / 6, 0.01);
  double s = 0, ss = 0;
  for (int i = 0; i < 50000; ++i) {
    double z = r.normal();
    s += z;
    ss += z * z;
  }
  EXPECT_NEAR(s / 50000, 0.0, 0.02);
  EXPECT_NEAR(ss / 50000, 1.0, 0.03);
}

