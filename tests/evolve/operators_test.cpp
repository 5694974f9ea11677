#include <gtest/gtest.h>

#include "anv1/evolve/operators.hpp"

using namespace anv1;

static Genome seq(int n, float start) {
  Genome g(n);
  for (int i = 0; i < n; ++i) g[i] = start + static_cast<float>(i);
  return g;
}

TEST(CheckeredCrossover, AlternatesParentsStartingWithTheFirst) {
  Genome a = seq(5, 0);    // 0 1 2 3 4
  Genome b = seq(5, 100);  // 100 101 102 103 104
  auto [c1, c2] = checkered_crossover(a, b);
  EXPECT_EQ(c1, (Genome(5) << 0, 101, 2, 103, 4).finished());
  EXPECT_EQ(c2, (Genome(5) << 100, 1, 102, 3, 104).finished());
}

TEST(CheckeredCrossover, OfAGenomeWithItselfIsTheGenome) {
  Genome a = seq(8, 3);
  EXPECT_EQ(checkered_crossover(a, a).first, a);
}

TEST(CheckeredCrossover, RejectsParentsOfDifferentLength) {
  EXPECT_THROW(checkered_crossover(seq(4, 0), seq(5, 0)), std::invalid_argument);
}

TEST(LayerSwapCrossover, IntendedSwapsOnlyTheFirstWeightMatrix) {
  MlpShape s({2, 2, 1});  // W0: 4, b0: 2, W1: 2, b1: 1 -> 9
  Genome a = seq(9, 0), b = seq(9, 100);
  auto [c1, c2] = layer_swap_crossover(s, a, b);
  EXPECT_EQ(c1, (Genome(9) << 100, 101, 102, 103, 4, 5, 6, 7, 8).finished());
  EXPECT_EQ(c2, (Genome(9) << 0, 1, 2, 3, 104, 105, 106, 107, 108).finished());
}

TEST(LayerSwapCrossover, AliasedReproducesTheBaselineAsWritten) {
  MlpShape s({2, 2, 1});
  Genome a = seq(9, 0), b = seq(9, 100);
  auto [c1, c2] = layer_swap_crossover(s, a, b, 0, LayerSwapMode::Aliased);
  EXPECT_EQ(c1, (Genome(9) << 100, 101, 102, 103, 4, 5, 6, 7, 8).finished());
  EXPECT_EQ(c2, b);  // an unchanged copy of parent 2
}

TEST(LayerSwapCrossover, SecondLayerSwapTouchesOnlyW1) {
  MlpShape s({2, 2, 1});
  Genome a = seq(9, 0), b = seq(9, 100);
  auto c1 = layer_swap_crossover(s, a, b, 1).first;
  EXPECT_EQ(c1, (Genome(9) << 0, 1, 2, 3, 4, 5, 106, 107, 8).finished());
  EXPECT_THROW(layer_swap_crossover(s, a, b, 2), std::invalid_argument);
}

TEST(Mutate, ProbabilityZeroChangesNothingAndOneChangesEverythingWithinMagnitude) {
  Rng rng(1);
  Genome g = seq(100, 0), orig = g;
  EXPECT_EQ(mutate(g, 0.0, 0.5, rng), 0);
  EXPECT_EQ(g, orig);
  EXPECT_EQ(mutate(g, 1.0, 0.5, rng), 100);
  Eigen::VectorXf d = (g - orig).cwiseAbs();
  EXPECT_LE(d.maxCoeff(), 0.5f);
  EXPECT_GT(d.minCoeff(), 0.0f);
}

TEST(Mutate, RateMatchesProbabilityStatistically) {
  Rng rng(7);
  Genome g = Genome::Zero(100000);
  int n = mutate(g, 0.05, 1.0, rng, MutationKind::Gaussian);
  EXPECT_NEAR(n / 100000.0, 0.05, 0.004);  // ~6 sigma
  // Gaussian of sigma 1 over the changed weights.
  double ss = g.squaredNorm() / n;
  EXPECT_NEAR(ss, 1.0, 0.08);
}

TEST(Mutate, RejectsInvalidProbabilityAndMagnitude) {
  Rng rng(1);
  Genome g = Genome::Zero(3);
  EXPECT_THROW(mutate(g, 1.5, 0.1, rng), std::invalid_argument);
  EXPECT_THROW(mutate(g, 0.5, -1, rng), std::invalid_argument);
}

TEST(MutateRows, AddsOneValueToAWholeRowAndHas18SitesFor3x7x1) {
  MlpShape s({3, 7, 1});
  Rng rng(3);
  Genome g = Genome::Zero(36);
  EXPECT_EQ(mutate_rows(s, g, 1.0, 0.5, rng), 18);
  // Each W0 "row" (the 7 weights leaving one input) moved by one shared value.
  for (int j = 0; j < 3; ++j) {
    auto row = g.segment(j * 7, 7);
    EXPECT_TRUE((row.array() == row[0]).all()) << "row " << j;
  }
  // Biases move independently.
  auto b0 = g.segment(21, 7);
  EXPECT_FALSE((b0.array() == b0[0]).all());
}

TEST(MutateRows, ProbabilityZeroIsIdentity) {
  MlpShape s({3, 7, 1});
  Rng rng(3);
  Genome g = Genome::Ones(36);
  EXPECT_EQ(mutate_rows(s, g, 0.0, 0.5, rng), 0);
  EXPECT_EQ(g, Genome::Ones(36));
}

TEST(RandomGenome, GlorotUniformBoundsWeightsAndZerosBiases) {
  MlpShape s({3, 7, 1});
  Rng rng(5);
  Genome g = random_genome(s, {InitKind::GlorotUniform, 1.0}, rng);
  const float l0 = std::sqrt(6.0f / 10.0f), l1 = std::sqrt(6.0f / 8.0f);
  EXPECT_LE(g.segment(0, 21).cwiseAbs().maxCoeff(), l0);
  EXPECT_EQ(g.segment(21, 7), Genome::Zero(7));
  EXPECT_LE(g.segment(28, 7).cwiseAbs().maxCoeff(), l1);
  EXPECT_EQ(g[35], 0.0f);
}
