// learning_stats: how often runs reached a number of pipes, on histories written by hand.
#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>
#include <vector>

#include "statistics.hpp"

namespace anv1::cli {
namespace {

// Four runs' best pipes per generation: one that learns and keeps it, one that learns and loses it,
// one that reaches the threshold exactly at its last generation, one trapped at the first pipes.
const std::vector<std::vector<double>> kRuns = {
    {0, 3, 60, 250, 400},
    {1, 50, 2, 0, 1},
    {0, 0, 1, 4, 50},
    {0, 1, 1, 6, 2},
};

TEST(LearningStats, CountsRunsThatEverReachedTheThresholdAndWhen) {
  const LearningStats s = learning_stats(kRuns, 50);
  EXPECT_EQ(s.threshold, 50);
  EXPECT_DOUBLE_EQ(s.capable_fraction, 3.0 / 4);
  ASSERT_EQ(s.generations_to_capable.size(), 4u);
  EXPECT_EQ(s.generations_to_capable[0], std::optional<int>(2));
  EXPECT_EQ(s.generations_to_capable[1], std::optional<int>(1));  // >=: exactly 50 counts
  EXPECT_EQ(s.generations_to_capable[2], std::optional<int>(4));
  EXPECT_EQ(s.generations_to_capable[3], std::nullopt);
  // Only runs 0 and 2 are at >= 50 in their last generation: run 1 lost what it found.
  EXPECT_DOUBLE_EQ(s.capable_at_last_generation, 2.0 / 4);
}

TEST(LearningStats, AHigherThresholdCountsFewerRuns) {
  const LearningStats s = learning_stats(kRuns, 200);
  EXPECT_DOUBLE_EQ(s.capable_fraction, 1.0 / 4);
  EXPECT_EQ(s.generations_to_capable,
            (std::vector<std::optional<int>>{3, std::nullopt, std::nullopt, std::nullopt}));
  EXPECT_DOUBLE_EQ(s.capable_at_last_generation, 1.0 / 4);
}

TEST(LearningStats, NoRunReachingItGivesZeroAndNulls) {
  const LearningStats s = learning_stats({{0, 1}, {2}}, 1000);
  EXPECT_DOUBLE_EQ(s.capable_fraction, 0);
  EXPECT_DOUBLE_EQ(s.capable_at_last_generation, 0);
  EXPECT_EQ(s.generations_to_capable, (std::vector<std::optional<int>>{std::nullopt, std::nullopt}));
}

TEST(LearningStats, RefusesNoRunsAndARunWithoutGenerations) {
  EXPECT_THROW(learning_stats({}, 50), std::invalid_argument);
  EXPECT_THROW(learning_stats({{1, 2}, {}}, 50), std::invalid_argument);
}

}  // namespace
}  // namespace anv1::cli
