// plan_chunks: every individual in exactly one chunk, in order, whatever the balance and rank count;
// guided chunks shrink towards the end.
#include <gtest/gtest.h>

#include "anv1/mpi/mpi_task.hpp"

namespace anv1::mpi {
namespace {

void expect_partition(const std::vector<std::pair<int, int>>& c, int n) {
  int at = 0;
  for (const auto& [b, e] : c) {
    EXPECT_EQ(b, at);
    EXPECT_GE(e, b);
    at = e;
  }
  EXPECT_EQ(at, n);
}

TEST(PlanChunks, CoverThePopulationInOrder) {
  for (Balance bal : {Balance::Dynamic, Balance::Static})
    for (int chunk : {0, 1, 7})
      for (int ranks : {1, 2, 3, 64})
        for (int n : {0, 1, 2, 15, 50, 2000}) {
          MpiConfig c;
          c.balance = bal;
          c.chunk = chunk;
          SCOPED_TRACE(std::to_string(n) + " over " + std::to_string(ranks));
          expect_partition(plan_chunks(n, ranks, c), n);
        }
}

TEST(PlanChunks, StaticIsOneBlockPerRank) {
  MpiConfig c;
  c.balance = Balance::Static;
  const auto p = plan_chunks(10, 3, c);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], std::make_pair(0, 3));
  EXPECT_EQ(p[1], std::make_pair(3, 6));
  EXPECT_EQ(p[2], std::make_pair(6, 10));
}

TEST(PlanChunks, GuidedChunksShrinkToAFloor) {
  const auto p = plan_chunks(2000, 2, MpiConfig{});
  ASSERT_GT(p.size(), 4u);
  EXPECT_EQ(p.front().second - p.front().first, 500);  // a quarter of what is left, at 2 ranks
  for (std::size_t i = 1; i < p.size(); ++i)
    EXPECT_LE(p[i].second - p[i].first, p[i - 1].second - p[i - 1].first);
  EXPECT_GE(p[p.size() - 2].second - p[p.size() - 2].first, 2000 / 64);  // the floor (the last may be a remainder)
}

TEST(PlanChunks, RefusesNonsense) {
  EXPECT_THROW(plan_chunks(-1, 2, MpiConfig{}), std::invalid_argument);
  EXPECT_THROW(plan_chunks(10, 0, MpiConfig{}), std::invalid_argument);
  MpiConfig c;
  c.depth = 0;
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace anv1::mpi
