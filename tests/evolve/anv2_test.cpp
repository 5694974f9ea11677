#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "anv1/evolve/anv2_strategy.hpp"

using namespace anv1;

namespace {

std::vector<double> ramp(int n) {
  std::vector<double> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = i;
  return f;
}

// ANv2 with only re-evaluation: no immigrants, no hypermutation, no memory, no diversity.
Anv2Config plain(int population, int elite) {
  Anv2Config c;
  c.base.population = population;
  c.base.royal_family = 2;
  c.elite = elite;
  c.hypermutation = c.immigrants = c.diversity = c.memory = false;
  return c;
}

// Whether every gene of `g` is the same gene of some column of `pop`: what a crossover child of `pop`
// without mutation is, and a random immigrant is not.
bool genes_from(const Genome& g, const Population& pop) {
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    bool found = false;
    for (Eigen::Index c = 0; c < pop.cols() && !found; ++c) found = pop(i, c) == g[i];
    if (!found) return false;
  }
  return true;
}

// A strategy whose population a test sets: the members are protected, not part of the interface.
struct Crafted : Anv2Strategy {
  using Anv2Strategy::Anv2Strategy;
  Population& population() { return population_; }
};

}  // namespace

TEST(Anv2Strategy, WithOneEliteAndEveryMechanismOffItIsAnv1) {
  Anv2Config c = plain(12, 1);
  c.reevaluation = false;
  c.base.royal_family = 3;
  Anv1Strategy anv1(c.base, MlpShape({3, 5, 2}), 17);
  Anv2Strategy anv2(c, MlpShape({3, 5, 2}), 17);
  Rng rng(2);
  for (int g = 0; g < 10; ++g) {
    ASSERT_EQ(anv2.ask(), anv1.ask()) << "generation " << g;
    std::vector<double> f(12);
    for (auto& x : f) x = std::floor(rng.uniform() * 4);  // ties too
    anv1.tell(f);
    anv2.tell(f);
    EXPECT_EQ(anv2.mutation_resistance(), anv1.mutation_resistance());
  }
}

TEST(Anv2Strategy, ElitesPassUnchangedBestFirstAndCarryTheirMeasurement) {
  Anv2Strategy s(plain(10, 3), MlpShape({3, 4, 1}), 7);
  const Population before = s.ask();
  s.tell(ramp(10));  // best: 9, 8, 7
  EXPECT_EQ(s.ask().col(0), before.col(9));
  EXPECT_EQ(s.ask().col(1), before.col(8));
  EXPECT_EQ(s.ask().col(2), before.col(7));
  ASSERT_EQ(s.elites().size(), 3u);
  EXPECT_EQ(s.elites()[0].count, 1u);
  EXPECT_DOUBLE_EQ(s.elites()[0].mean, 9.0);
  EXPECT_EQ(s.name(), "anv2");
}

TEST(Anv2Strategy, AnEliteMeasuredAgainAveragesItsScores) {
  Anv2Strategy s(plain(10, 2), MlpShape({3, 4, 1}), 7);
  s.tell(ramp(10));
  const Genome first = s.ask().col(0);
  std::vector<double> f(10, 0.0);
  f[0] = 19;  // the Winner again: mean 14
  f[1] = 8;
  s.tell(f);
  EXPECT_EQ(s.ask().col(0), first);
  EXPECT_EQ(s.elites()[0].count, 2u);
  EXPECT_DOUBLE_EQ(s.elites()[0].mean, 14.0);
  EXPECT_DOUBLE_EQ(s.noise(), 5.0);  // pooled: sqrt((50 + 0) / (1 + 1))
}

TEST(Anv2Strategy, OnANoisyTaskOneLuckyScoreDoesNotDisplaceAMeasuredWinner) {
  for (double confidence : {1.0, 0.0}) {
    Anv2Config c = plain(10, 2);
    c.confidence = confidence;
    Anv2Strategy s(c, MlpShape({3, 4, 1}), 7);
    s.tell(ramp(10));
    std::vector<double> f(10, 0.0);
    f[0] = 19;  // Winner: mean 14 over 2, elite 1: 8 and 8; pooled noise 5
    f[1] = 8;
    s.tell(f);
    const Genome measured = s.ask().col(0);
    const Population pop = s.ask();
    f.assign(10, 0.0);
    f[0] = 14;  // the Winner's mean holds: 14 over 3 (lower bound 14 - 5 / sqrt 3 = 11.1)
    f[1] = 8;
    f[5] = 15;  // a newcomer, once: lower bound 15 - 5 = 10
    s.tell(f);
    // By the lower bound the measured Winner stays; by the mean alone the newcomer wins.
    EXPECT_EQ(s.ask().col(0), confidence > 0 ? measured : Genome(pop.col(5))) << "confidence " << confidence;
  }
}

TEST(Anv2Strategy, OnADeterministicTaskABetterNewcomerWinsAtOnce) {
  Anv2Strategy s(plain(10, 2), MlpShape({3, 4, 1}), 7);
  s.tell(ramp(10));
  std::vector<double> f(10, 0.0);
  f[0] = 9;  // re-measured exactly: noise 0
  f[1] = 8;
  f[6] = 10;
  const Genome newcomer = s.ask().col(6);
  s.tell(f);
  EXPECT_EQ(s.ask().col(0), newcomer);
}

TEST(Anv2Strategy, WithoutReevaluationTheWinnerIsThisGenerationsBestScore) {
  Anv2Config c = plain(10, 2);
  c.reevaluation = false;
  Anv2Strategy s(c, MlpShape({3, 4, 1}), 7);
  s.tell(ramp(10));
  std::vector<double> f(10, 0.0);
  f[0] = 1;  // the kept Winner scores low once: forgotten
  f[3] = 2;
  const Genome three = s.ask().col(3);
  s.tell(f);
  EXPECT_EQ(s.ask().col(0), three);
  EXPECT_EQ(s.elites()[0].count, 1u);  // its one score
  // Its state restores (an elite always holds a measurement).
  Anv2Strategy t(c, MlpShape({3, 4, 1}), 8);
  t.restore(s.state());
  EXPECT_EQ(t.state(), s.state());
}

TEST(ChangeRule, ADropBeyondTheLevelAndTheNoiseIsAChange) {
  std::vector<EliteRecord> before(2);
  before[0].add(100);
  before[1].add(80);
  EXPECT_TRUE(is_change(before, {10, 5}, 0.3, 3.0, 0.0));     // mean drop 82.5 of level 90
  EXPECT_FALSE(is_change(before, {90, 60}, 0.3, 3.0, 0.0));   // 15: under 0.3 of 90
  EXPECT_FALSE(is_change(before, {120, 90}, 0.3, 3.0, 0.0));  // a rise
  EXPECT_FALSE(is_change(before, {10, 5}, 0.3, 3.0, 60.0));   // 82.5 < 3 x 60 / sqrt 2: the noise
  EXPECT_FALSE(is_change({}, {}, 0.3, 3.0, 0.0));
}

TEST(Anv2Strategy, AChangeTriggersHypermutationAndForgetsTheOldMeasurements) {
  Anv2Config c = plain(10, 2);
  c.hypermutation = true;
  c.hyper_on_change = true;
  c.hyper_generations = 2;
  c.hyper_resistance = 0.3;
  c.stagnation_generations = 0;
  Anv2Strategy s(c, MlpShape({3, 4, 1}), 7);
  std::vector<double> f(10, 1.0);
  f[0] = 100;  // the same two elites, measured the same every time: no noise
  f[1] = 90;
  for (int g = 0; g < 3; ++g) s.tell(f);
  ASSERT_EQ(s.last_event(), Anv2Event::None);
  EXPECT_GT(s.mutation_resistance(), 0.3);
  f.assign(10, 1.0);  // the elites fall to 1: the world changed
  s.tell(f);
  EXPECT_EQ(s.last_event(), Anv2Event::Change);
  EXPECT_EQ(s.changes(), 1);
  EXPECT_DOUBLE_EQ(s.mutation_resistance(), 0.3);
  EXPECT_EQ(s.hyper_left(), 2);
  for (const auto& e : s.elites()) EXPECT_EQ(e.count, 1u);  // only the new world's measurement
  s.tell(f);
  EXPECT_DOUBLE_EQ(s.mutation_resistance(), 0.3);
  s.tell(f);
  EXPECT_EQ(s.hyper_left(), 0);
  EXPECT_GT(s.mutation_resistance(), 0.3);
}

TEST(Anv2Strategy, ByDefaultAChangeGetsImmigrantsNotHypermutation) {
  Anv2Config c = plain(10, 2);
  c.hypermutation = true;  // hyper_on_change stays false: stagnation alone hypermutates
  c.stagnation_generations = 0;
  Anv2Strategy s(c, MlpShape({3, 4, 1}), 7);
  std::vector<double> f(10, 1.0);
  f[0] = 100;
  f[1] = 90;
  for (int g = 0; g < 3; ++g) s.tell(f);
  s.tell(std::vector<double>(10, 1.0));
  ASSERT_EQ(s.last_event(), Anv2Event::Change);
  EXPECT_EQ(s.hyper_left(), 0);
}

TEST(Anv2Strategy, GenerationsWithoutABetterWinnerAreStagnation) {
  Anv2Config c = plain(10, 2);
  c.hypermutation = true;
  c.stagnation_generations = 3;
  Anv2Strategy s(c, MlpShape({3, 4, 1}), 7);
  std::vector<double> f(10, 5.0);
  s.tell(f);  // the first Winner sets the bar
  s.tell(f);
  s.tell(f);
  EXPECT_EQ(s.last_event(), Anv2Event::None);
  s.tell(f);  // the third generation without a better one
  EXPECT_EQ(s.last_event(), Anv2Event::Stagnation);
  EXPECT_EQ(s.stagnations(), 1);
  EXPECT_EQ(s.hyper_left(), c.hyper_generations);
}

TEST(Anv2Strategy, ImmigrantsAreNotBredFromThePopulationAndMoreComeAfterAChange) {
  Anv2Config c = plain(20, 1);
  c.base.royal_family = 0;
  c.base.resistance.start = c.base.resistance.floor = 1.0;  // no mutation: crossovers are their parents' genes
  c.immigrants = true;
  c.random_immigrants = 2;
  c.elite_immigrants = 0;
  c.immigrant_share = 0.5;
  c.stagnation_generations = 0;
  Anv2Strategy s(c, MlpShape({3, 4, 1}), 9);
  auto foreign = [](const Population& parents, const Population& children) {
    int k = 0;
    for (Eigen::Index i = 0; i < children.cols(); ++i) k += !genes_from(children.col(i), parents);
    return k;
  };
  std::vector<double> f(20, 0.0);
  f[0] = 100;  // one Winner, measured the same twice: no noise
  Population parents = s.ask();
  s.tell(f);
  EXPECT_EQ(foreign(parents, s.ask()), 2);
  parents = s.ask();
  s.tell(f);
  EXPECT_EQ(foreign(parents, s.ask()), 2);
  f.assign(20, 0.0);  // the Winner falls: a change; half the 17 crossover slots become immigrants too
  parents = s.ask();
  s.tell(f);
  ASSERT_EQ(s.last_event(), Anv2Event::Change);
  // lround(0.5 * 17) = 9 more: 4 random and 5 large-step mutants of the Winner, none of them bred genes.
  EXPECT_EQ(foreign(parents, s.ask()), 2 + 9);
}

TEST(Behaviour, AProbeSetSeparatesTwoPoliciesThatActDifferently) {
  const MlpShape shape({2, 1}, Activation::Linear, Activation::Linear);  // y = w0 x0 + w1 x1 + b
  Genome flap_on_first(3), flap_on_second(3);
  flap_on_first << 1, 0, 0;
  flap_on_second << 0, 1, 0;
  const Eigen::MatrixXf probes = one_hot_probes(2);
  const Behaviour a = behaviour_of(shape, flap_on_first, probes), b = behaviour_of(shape, flap_on_second, probes);
  EXPECT_EQ(a, (Behaviour{1, 0}));
  EXPECT_EQ(b, (Behaviour{0, 1}));
  EXPECT_EQ(behaviour_distance(a, b), 2);
  EXPECT_EQ(behaviour_distance(a, a), 0);
  // Argmax policies: the index of the largest output.
  const MlpShape two({2, 2}, Activation::Linear, Activation::Linear);
  Genome swap(6);
  swap << 0, 1, 1, 0, 0, 0;  // W = [[0, 1], [1, 0]] (column-major): output 0 follows x1, output 1 x0
  EXPECT_EQ(behaviour_of(two, swap, probes), (Behaviour{1, 0}));
  EXPECT_THROW(behaviour_distance(a, Behaviour{1}), std::invalid_argument);
}

TEST(Anv2Strategy, DiversityKeepsAnEliteThatActsUnlikeTheWinner) {
  const MlpShape shape({2, 1}, Activation::Linear, Activation::Linear);
  for (bool diversity : {true, false}) {
    Anv2Config c = plain(6, 2);
    c.base.royal_family = 1;
    c.diversity = diversity;
    c.probes = one_hot_probes(2);
    Crafted s(c, shape, 3);
    // Individuals 0 and 1 act alike (flap on x0), 2 otherwise (on x1); 0 and 1 score highest.
    s.population().col(0) << 1, 0, 0;
    s.population().col(1) << 2, 0, 0;
    s.population().col(2) << 0, 1, 0;
    const Population pop = s.ask();
    s.tell({10, 9, 8, 0, 0, 0});
    EXPECT_EQ(s.ask().col(0), pop.col(0));
    EXPECT_EQ(s.ask().col(1), diversity ? pop.col(2) : pop.col(1)) << "diversity " << diversity;
  }
}

TEST(Anv2Strategy, MemoryStoresTheOldWorldsWinnerAndTriesItAfterTheNextChange) {
  const MlpShape shape({2, 1}, Activation::Linear, Activation::Linear);
  Anv2Config c = plain(8, 1);
  c.base.royal_family = 1;
  c.memory = true;
  c.stagnation_generations = 0;
  c.probes = one_hot_probes(2);
  Crafted s(c, shape, 5);
  s.population().col(4) << 1, 0, 0;  // flaps on x0
  std::vector<double> f(8, 0.0);
  f[4] = 50;
  s.tell(f);  // world A: individual 4 is the Winner
  const Genome old_winner = s.ask().col(0);
  ASSERT_EQ(old_winner, (Genome(3) << 1, 0, 0).finished());
  s.population().col(3) << 0, 1, 0;  // flaps on x1
  f.assign(8, 0.0);
  f[0] = 50;
  s.tell(f);
  ASSERT_EQ(s.last_event(), Anv2Event::None);
  s.population().col(3) << 0, 1, 0;
  f.assign(8, 0.0);  // world B: the Winner scores 0, individual 3 scores 40
  f[3] = 40;
  s.tell(f);
  ASSERT_EQ(s.last_event(), Anv2Event::Change);
  ASSERT_EQ(s.memory().size(), 1u);
  EXPECT_EQ(s.memory()[0], old_winner);
  // The new Winner acts otherwise, so the stored one is tried in the next generation, after the elite.
  EXPECT_EQ(s.ask().col(0), (Genome(3) << 0, 1, 0).finished());
  EXPECT_EQ(s.ask().col(1), old_winner);
}

TEST(Anv2Strategy, SaveAndRestoreContinueExactly) {
  Anv2Config c;
  c.base.population = 12;
  c.stagnation_generations = 2;
  Anv2Strategy a(c, MlpShape({3, 5, 2}), 21);
  Rng rng(4);
  auto fitness = [&](int g) {
    std::vector<double> f(12);
    for (auto& x : f) x = g < 4 ? 10 + rng.uniform() : rng.uniform();  // a change at generation 4
    return f;
  };
  for (int g = 0; g < 6; ++g) a.tell(fitness(g));
  ASSERT_GE(a.changes() + a.stagnations(), 1);
  Anv2Strategy b(c, MlpShape({3, 5, 2}), 99);
  b.restore(a.state());
  EXPECT_EQ(b.state(), a.state());
  for (int g = 6; g < 10; ++g) {
    const auto f = fitness(g);
    a.tell(f);
    b.tell(f);
    ASSERT_EQ(a.ask(), b.ask()) << "generation " << g;
  }
  EXPECT_EQ(a.memory(), b.memory());
  Anv1Strategy other(c.base, MlpShape({3, 5, 2}), 21);
  EXPECT_THROW(b.restore(other.state()), FormatError);
}

TEST(Anv2Config, ValidationNamesTheField) {
  Anv2Config c;
  c.elite = 0;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "Anv2Config.elite");
  }
  c = {};
  c.hyper_resistance = 1.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.base.population = 3;  // the defaults fit any population: 2 elites (N - 1) are kept, no offspring
  c.base.royal_family = 1;
  EXPECT_NO_THROW(c.validate());
  Anv2Strategy small(c, MlpShape({3, 2, 1}), 1);
  small.tell({1, 2, 3});
  small.tell({1, 2, 3});
  EXPECT_EQ(small.elites().size(), 2u);
  c = {};
  c.probes = Eigen::MatrixXf::Zero(4, 3);
  EXPECT_THROW(Anv2Strategy(c, MlpShape({3, 5, 1}), 1), ConfigError);
}
