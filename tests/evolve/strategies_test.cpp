#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <map>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"

using namespace anv1;

namespace {
std::vector<double> ramp(int n) {
  std::vector<double> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = i;
  return f;
}
}  // namespace

TEST(Anv1Strategy, WinnerSurvivesUnmutatedInSlotZero) {
  Anv1Strategy s({}, MlpShape({3, 5, 1}), 11);
  std::vector<double> f = ramp(50);
  f[17] = 1000;
  Genome winner = s.ask().col(17);
  s.tell(f);
  EXPECT_EQ(s.ask().col(0), winner);
  EXPECT_EQ(s.generation(), 1);
}

TEST(Anv1Strategy, RoyalFamilyIsExactlyKMutatedWinnerClones) {
  // A royal child is a copy of the Winner, then mutated; without mutation it equals the Winner. The others are
  // checkered children of the Winner and a partner: even slots match the Winner at even indices.
  Anv1Config cfg;
  cfg.population = 10;
  cfg.royal_family = 3;
  cfg.resistance.start = 1.0;  // no mutation at all: royal children must equal the Winner exactly
  cfg.resistance.floor = 1.0;
  Anv1Strategy s(cfg, MlpShape({2, 3, 1}), 5);
  const Population before = s.ask();
  std::vector<double> f = ramp(10);  // Winner = 9
  s.tell(f);
  const Population& next = s.ask();
  int clones = 0;
  for (int i = 0; i < 10; ++i) clones += next.col(i) == before.col(9);
  EXPECT_EQ(clones, 1 + 3);  // Winner + royal family
  // Slot 4 (first non-royal) = checkered(Winner, best other = 8).first.
  EXPECT_EQ(next.col(4), checkered_crossover(before.col(9), before.col(8)).first);
  // Slot 5 = checkered(Winner, 7).second; the three worst (0,1,2) are dropped.
  EXPECT_EQ(next.col(5), checkered_crossover(before.col(9), before.col(7)).second);
  EXPECT_EQ(next.col(9), checkered_crossover(before.col(9), before.col(3)).second);
}

TEST(Anv1Strategy, MutationProbabilityFollowsTheResistance) {
  Anv1Config cfg;
  cfg.population = 20;
  cfg.royal_family = 19;  // every child is a mutated clone: counts measure the mutation rate
  Anv1Strategy s(cfg, MlpShape({10, 100, 10}), 9);
  const Population before = s.ask();
  s.tell(ramp(20));
  long changed = 0;
  for (int i = 1; i < 20; ++i) changed += (s.ask().col(i).array() != before.col(19).array()).count();
  double rate = static_cast<double>(changed) / (19.0 * s.shape().num_params());
  EXPECT_NEAR(rate, 0.05, 0.006);  // resistance 0.95
}

TEST(Anv1Strategy, StagnantGenerationsLowerResistance) {
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 2);
  std::vector<double> f(50, 10.0);
  s.tell(f);
  EXPECT_DOUBLE_EQ(s.mutation_resistance(), 0.95);
  s.tell(f);
  EXPECT_DOUBLE_EQ(s.mutation_resistance(), 0.90);
  std::vector<double> g(50, 30.0);
  s.tell(g);
  EXPECT_DOUBLE_EQ(s.mutation_resistance(), 0.95);
}

TEST(Anv1Strategy, RejectsNaNFitnessAndWrongCountWithoutChangingState) {
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 2);
  const Population before = s.ask();
  std::vector<double> f(50, 1.0);
  f[3] = std::nan("");
  EXPECT_THROW(s.tell(f), std::invalid_argument);
  EXPECT_THROW(s.tell(std::vector<double>(49, 1.0)), std::invalid_argument);
  EXPECT_EQ(s.ask(), before);
  EXPECT_EQ(s.generation(), 0);
}

TEST(Anv1Config, ValidationNamesTheField) {
  Anv1Config c;
  c.royal_family = 50;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Anv1Config.royal_family"), std::string::npos);
  }
  c = {};
  c.population = 1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(Roulette, DrawFrequenciesAreProportionalToFitness) {
  Rng rng(123);
  std::vector<double> f = {1, 2, 3, 4, 0};
  std::vector<int> counts(5, 0);
  const int n = 200000;
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(roulette_select(f, rng))];
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(counts[static_cast<std::size_t>(i)] / double(n), f[static_cast<std::size_t>(i)] / 10.0, 0.004);
  EXPECT_EQ(counts[4], 0);
}

TEST(Roulette, AllZeroFitnessDrawsUniformly) {
  Rng rng(1);
  std::vector<double> f(4, 0.0);
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 40000; ++i) ++counts[static_cast<std::size_t>(roulette_select(f, rng))];
  for (int c : counts) EXPECT_NEAR(c / 40000.0, 0.25, 0.01);
}

TEST(BatchuStrategy, ReplacesTheWholePopulationWithCrossedChildren) {
  BatchuConfig cfg;
  cfg.mutation_probability = 0.0;  // children are pure layer swaps of drawn parents
  BatchuStrategy s(cfg, MlpShape({3, 7, 1}), 4);
  const Population before = s.ask();
  std::vector<double> f(50, 0.0);
  f[10] = 1.0;  // roulette always draws parent 10
  s.tell(f);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(s.ask().col(i), before.col(10)) << i;
}

TEST(BatchuStrategy, PairsComeFromTwoIndependentDraws) {
  // Two parents of equal fitness: two independent roulette draws give each of the four (a, b) pairs
  // a quarter of the time. One draw reused (b = a), or b tied to a, leaves some pairs empty, which
  // merely finding every child among the four crossovers could not see.
  BatchuConfig cfg;
  cfg.population = 400;
  cfg.mutation_probability = 0.0;
  MlpShape shape({3, 7, 1});
  BatchuStrategy s(cfg, shape, 8);
  const Population before = s.ask();
  std::vector<double> fitness(400, 0.0);
  fitness[0] = fitness[1] = 1.0;  // parents among {0, 1}
  s.tell(fitness);
  const Population& next = s.ask();
  int pairs[2][2] = {{0, 0}, {0, 0}};
  for (int slot = 0; slot < 400; slot += 2) {
    int matches = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        auto kids = layer_swap_crossover(shape, before.col(a), before.col(b));
        if (next.col(slot) == kids.first && next.col(slot + 1) == kids.second) {
          ++pairs[a][b];
          ++matches;
        }
      }
    EXPECT_EQ(matches, 1) << "slot " << slot << " is not one crossover of the two parents";
  }
  // 200 pairs, 50 expected in each cell (sd 6.1): 25 is four sd below, never reached by chance.
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) EXPECT_GE(pairs[a][b], 25) << "parents (" << a << ", " << b << ")";
}

TEST(BatchuStrategy, AliasedChildrenShareTheSwappedMatrixThroughMutation) {
  BatchuConfig cfg;
  cfg.population = 2;
  cfg.mutation_probability = 1.0;  // every site of both children mutates
  cfg.swap_mode = LayerSwapMode::Aliased;
  MlpShape shape({3, 7, 1});
  BatchuStrategy s(cfg, shape, 3);
  const Population before = s.ask();
  s.tell({1.0, 0.0});  // both parents = individual 0
  const Population& next = s.ask();
  const int n0 = 3 * 7;
  // One W0 for both children: parent's W0 plus both children's row mutations.
  EXPECT_EQ(next.col(0).head(n0), next.col(1).head(n0));
  EXPECT_NE(next.col(0).head(n0), before.col(0).head(n0));
  // The other arrays mutate independently.
  EXPECT_NE(next.col(0).tail(36 - n0), next.col(1).tail(36 - n0));
  // Each W0 row moved by the sum of two single U(-0.5, 0.5) values: at most 1 in size, the same for the row.
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXf d = next.col(0).segment(j * 7, 7) - before.col(0).segment(j * 7, 7);
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 1.0f);
    EXPECT_NEAR(d.maxCoeff(), d.minCoeff(), 1e-6f);
  }
}

TEST(BatchuStrategy, DefaultsAreTheOriginals) {
  BatchuConfig c;
  EXPECT_EQ(c.population, 50);
  EXPECT_DOUBLE_EQ(c.mutation_probability, 0.15);
  EXPECT_DOUBLE_EQ(c.mutation_magnitude, 0.5);
  EXPECT_EQ(c.init.kind, InitKind::GlorotUniform);
  BatchuStrategy s(c, MlpShape({3, 7, 1}), 1);
  EXPECT_DOUBLE_EQ(s.mutation_resistance(), 0.85);
}

TEST(Strategy, SaveLoadRoundTripContinuesIdentically) {
  for (int kind = 0; kind < 2; ++kind) {
    MlpShape shape({3, 6, 1});
    auto make = [&]() -> std::unique_ptr<Strategy> {
      if (kind == 0) return std::make_unique<Anv1Strategy>(Anv1Config{}, shape, 77);
      return std::make_unique<BatchuStrategy>(BatchuConfig{}, shape, 77);
    };
    auto a = make();
    Rng fr(5);
    auto fit = [&] {
      std::vector<double> f(50);
      for (auto& x : f) x = fr.uniform(0, 100);
      return f;
    };
    a->tell(fit());
    a->tell(fit());
    auto b = make();
    b->restore(a->state());
    EXPECT_EQ(b->ask(), a->ask());
    EXPECT_EQ(b->generation(), 2);
    auto f = fit();
    a->tell(f);
    b->tell(f);
    EXPECT_EQ(b->ask(), a->ask()) << a->name();
    EXPECT_EQ(b->mutation_resistance(), a->mutation_resistance());
  }
}

TEST(Strategy, RestoreRejectsStateOfAnotherKindOrShapeAndChangesNothing) {
  Anv1Strategy a({}, MlpShape({3, 6, 1}), 1);
  const std::string state = a.state();
  BatchuStrategy b({}, MlpShape({3, 6, 1}), 1);
  try {
    b.restore(state);
    FAIL() << "a Batchu strategy took an ANv1 state";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("state is for strategy 'anv1', not 'batchu'"), std::string::npos) << e.what();
  }
  Anv1Strategy c({}, MlpShape({3, 5, 1}), 1);
  const Population before = c.ask();
  EXPECT_THROW(c.restore(state), FormatError);
  EXPECT_EQ(c.ask(), before);
  EXPECT_EQ(c.generation(), 0);
}

TEST(Strategy, SaveAndLoadAFileContinueTheRunExactly) {
  anv1::test::TempDir scratch;
  Anv1Strategy a({}, MlpShape({3, 6, 1}), 9);
  a.tell(std::vector<double>(50, 1.0));
  a.save(scratch.path / "s.state");
  Anv1Strategy b({}, MlpShape({3, 6, 1}), 123);  // another seed: everything comes from the file
  b.load(scratch.path / "s.state");
  std::vector<double> f(50);
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = static_cast<double>(i % 7);
  a.tell(f);
  b.tell(f);
  EXPECT_EQ(b.ask(), a.ask());
  EXPECT_EQ(b.generation(), 2);
  EXPECT_EQ(b.mutation_resistance(), a.mutation_resistance());
}

TEST(Strategy, LoadNamesTheFileOfABrokenState) {
  anv1::test::TempDir scratch;
  Anv1Strategy a({}, MlpShape({3, 6, 1}), 9);
  std::string state = a.state();
  state[40] ^= 1;
  atomic_write_file(scratch.path / "bad.state", state);
  try {
    a.load(scratch.path / "bad.state");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("strategy state '" + (scratch.path / "bad.state").string() + "'"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
}
