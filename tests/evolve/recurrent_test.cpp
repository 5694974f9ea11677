// Nets with memory (mlp.hpp's MlpMemory, recurrent.hpp): layout, stepping, reset, files, strategies,
// and a task that only memory solves.
#include <gtest/gtest.h>

#include <cmath>

#include "anv1/core/container.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/anv2_strategy.hpp"
#include "anv1/evolve/behaviour.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/recurrent.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;

namespace {

// 2 inputs, 3 tanh hidden units fed back, the last input too, 1 linear output: 3 x (2 + 2 + 3) + 3 + 3 + 1.
MlpShape golden_shape() { return MlpShape({2, 3, 1}, Activation::Tanh, Activation::Linear, MlpMemory{true, 1}); }

Genome golden_genome() {
  Genome g(golden_shape().num_params());
  for (Eigen::Index i = 0; i < g.size(); ++i) g[i] = static_cast<float>(((i * 37) % 17) / 8.0 - 1.0);
  return g;
}

Eigen::VectorXf vec(std::initializer_list<float> v) {
  Eigen::VectorXf x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (float f : v) x[i++] = f;
  return x;
}

}  // namespace

TEST(RecurrentShape, TheFirstLayerTakesThePastInputsAndTheFedBackHiddenValues) {
  const MlpShape ff({13, 10, 3}, Activation::Tanh, Activation::Linear);
  const MlpShape elman({13, 10, 3}, Activation::Tanh, Activation::Linear, MlpMemory{true, 0});
  const MlpShape window({13, 10, 3}, Activation::Tanh, Activation::Linear, MlpMemory{false, 2});
  EXPECT_EQ(ff.num_params(), 10 * 14 + 3 * 11);
  EXPECT_EQ(elman.layer_inputs(0), 23);
  EXPECT_EQ(elman.num_params(), 10 * 24 + 3 * 11);
  EXPECT_EQ(elman.state_size(), 10);
  EXPECT_EQ(window.layer_inputs(0), 39);
  EXPECT_EQ(window.state_size(), 26);
  EXPECT_EQ(golden_shape().num_params(), 28);
  EXPECT_EQ(elman.describe(), "13-10-3 tanh/linear recurrent");
  EXPECT_EQ(window.describe(), "13-10-3 tanh/linear history 2");
  EXPECT_FALSE(elman == ff);
  EXPECT_FALSE(elman == window);
}

TEST(RecurrentShape, RecurrenceNeedsAHiddenLayerAndTheHistoryIsBounded) {
  try {
    MlpShape({3, 1}, Activation::Tanh, Activation::Tanh, MlpMemory{true, 0});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("MlpShape.memory.recurrent"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MlpShape({3, 4, 1}, Activation::Tanh, Activation::Tanh, MlpMemory{false, kMaxMlpHistory + 1}),
               ConfigError);
  EXPECT_THROW(MlpShape({3, 4, 1}, Activation::Tanh, Activation::Tanh, MlpMemory{false, -1}), ConfigError);
  EXPECT_NO_THROW(MlpShape({3, 1}, Activation::Tanh, Activation::Tanh, MlpMemory{false, kMaxMlpHistory}));
}

TEST(RecurrentMlp, MatchesAHandComputedGoldenSequence) {
  // Reference values from an independent float64 implementation of the layout in mlp.hpp.
  RecurrentMlp net(golden_shape());
  const Genome g = golden_genome();
  const float expected[4] = {0.623118f, 0.392239f, 0.102158f, 0.159361f};
  const Eigen::VectorXf inputs[4] = {vec({1, 0}), vec({0.5f, -1}), vec({0, 0}), vec({-1, 2})};
  for (int t = 0; t < 4; ++t) EXPECT_NEAR(net.step(g, inputs[t])[0], expected[t], 2e-5) << "step " << t;
}

TEST(RecurrentMlp, ItsStateCarriesAcrossStepsAndResetsBetweenEpisodes) {
  const Genome g = golden_genome();
  RecurrentMlp fresh(golden_shape()), used(golden_shape());
  const float first = fresh.step(g, vec({0, 0}))[0];
  used.step(g, vec({1, 0}));
  EXPECT_NE(used.state().norm(), 0.0f);
  // The same input after another past gives another answer: the net remembers.
  EXPECT_NE(used.step(g, vec({0, 0}))[0], first);
  // After reset it answers as a fresh net, step for step.
  used.reset();
  EXPECT_EQ(used.state().norm(), 0.0f);
  EXPECT_EQ(used.step(g, vec({0, 0}))[0], first);
  EXPECT_EQ(used.step(g, vec({1, 0}))[0], fresh.step(g, vec({1, 0}))[0]);
}

TEST(RecurrentMlp, LanesKeepTheirOwnPastAndResetAlone) {
  Rng rng(3);
  const Population genomes = random_population(golden_shape(), 3, InitConfig{}, rng);
  RecurrentMlp batch(golden_shape(), 3);
  RecurrentMlp alone[3] = {RecurrentMlp(golden_shape()), RecurrentMlp(golden_shape()), RecurrentMlp(golden_shape())};
  for (int t = 0; t < 5; ++t) {
    Eigen::MatrixXf x(2, 3);
    for (int k = 0; k < 3; ++k) x.col(k) = vec({static_cast<float>(t - k), static_cast<float>(k * t) / 4});
    if (t == 3) {
      batch.reset(1);
      alone[1].reset();
    }
    const Eigen::MatrixXf y = batch.step_batch(genomes, x);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(y(0, k), alone[k].step(genomes.col(k), x.col(k))[0]) << t << " " << k;
  }
  // One genome for every lane.
  RecurrentMlp shared(golden_shape(), 2);
  const Eigen::MatrixXf y = shared.step_batch(genomes.col(0), Eigen::MatrixXf::Ones(2, 2));
  EXPECT_EQ(y(0, 0), y(0, 1));
  EXPECT_THROW(batch.reset(3), std::out_of_range);
  EXPECT_THROW(batch.step_batch(genomes.leftCols(2), Eigen::MatrixXf::Zero(2, 3)), std::invalid_argument);
  EXPECT_THROW(batch.step_batch(genomes, Eigen::MatrixXf::Zero(3, 3)), std::invalid_argument);
  EXPECT_THROW(batch.step(genomes.col(0), vec({0, 0})), std::invalid_argument);
}

TEST(RecurrentMlp, AFeedforwardShapeStepsAsMlpForwards) {
  const MlpShape s({3, 5, 2}, Activation::Tanh, Activation::Linear);
  Rng rng(9);
  const Genome g = random_genome(s, InitConfig{}, rng);
  RecurrentMlp net(s);
  Mlp mlp(s);
  EXPECT_EQ(net.shape().state_size(), 0);
  for (int t = 0; t < 3; ++t) {
    const Eigen::VectorXf x = vec({static_cast<float>(t), 1, -0.5f});
    EXPECT_EQ(net.step(g, x), mlp.forward(g, x));
  }
}

TEST(RecurrentMlp, MlpRefusesAShapeWithMemory) {
  try {
    Mlp net(golden_shape());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RecurrentMlp"), std::string::npos) << e.what();
  }
}

TEST(RecurrentMlp, TheHistoryWindowHoldsTheLastInputsNewestFirst) {
  const MlpShape s({2, 3, 1}, Activation::Tanh, Activation::Linear, MlpMemory{false, 2});
  RecurrentMlp net(s);
  const Genome g = Genome::Zero(s.num_params());
  net.step(g, vec({1, 2}));
  net.step(g, vec({3, 4}));
  net.step(g, vec({5, 6}));
  EXPECT_EQ(net.state().col(0), vec({5, 6, 3, 4}));
}

TEST(RecurrentOperators, MutationAndInitialisationCoverTheFedBackWeights) {
  const MlpShape s = golden_shape();
  // mutate_rows' sites: a row per first-layer input (7) and hidden unit (3), then per bias (3 + 1).
  Rng rng(1);
  Genome g = Genome::Zero(s.num_params());
  EXPECT_EQ(mutate_rows(s, g, 1.0, 0.5, rng), 7 + 3 + 3 + 1);
  EXPECT_EQ((g.array() != 0).count(), g.size());
  Rng init(2);
  const Genome r = random_genome(s, InitConfig{InitKind::GlorotUniform, 1.0}, init);
  const double limit = std::sqrt(6.0 / (7 + 3));  // fan-in of the wide first layer
  EXPECT_LE(r.head(s.weight_count(0)).cwiseAbs().maxCoeff(), limit);
  // Checkered crossover alternates over every parameter, the recurrent ones included.
  const auto [c1, c2] = checkered_crossover(Genome::Zero(s.num_params()), Genome::Ones(s.num_params()));
  EXPECT_EQ(c1.sum(), s.num_params() / 2);
}

TEST(RecurrentOperators, TheWeightsReadingMemoryStartAtZeroUnlessAScaleIsGiven) {
  const MlpShape s = golden_shape();
  const Eigen::Index current = 2 * 3, memory = s.weight_count(0) - current;  // W_0's columns, 3 rows each
  Rng a(5), b(5);
  const Genome quiet = random_genome(s, InitConfig{}, a);
  const Genome loud = random_genome(s, InitConfig{InitKind::Uniform, 1.0, 1.0}, b);
  EXPECT_EQ(quiet.segment(current, memory).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT(loud.segment(current, memory).cwiseAbs().maxCoeff(), 0.0f);
  // Everything else is drawn alike (one draw per weight whatever its range).
  EXPECT_EQ(quiet.head(current), loud.head(current));
  EXPECT_EQ(quiet.tail(s.num_params() - s.weight_count(0)), loud.tail(s.num_params() - s.weight_count(0)));
  // A net without memory draws the same genome whatever the memory scale.
  const MlpShape ff({2, 3, 1});
  Rng c(5), d(5);
  EXPECT_EQ(random_genome(ff, InitConfig{}, c), random_genome(ff, InitConfig{InitKind::Uniform, 1.0, 2.0}, d));
  EXPECT_THROW(InitConfig({InitKind::Uniform, 1.0, -1.0}).validate(), ConfigError);
}

TEST(RecurrentFiles, AGenomeOfANetWithMemoryRoundTrips) {
  anv1::test::TempDir scratch;
  const GenomeFile out{golden_shape(), golden_genome(), 4.5};
  save_genome(scratch.path / "r.genome", out);
  const GenomeFile in = load_genome(scratch.path / "r.genome");
  EXPECT_TRUE(in.shape == out.shape);
  EXPECT_EQ(in.shape.memory.history, 1);
  EXPECT_TRUE(in.shape.memory.recurrent);
  EXPECT_EQ(in.genome, out.genome);
  EXPECT_EQ(in.fitness, 4.5);
}

TEST(RecurrentFiles, AVersion2GenomeFileOfAFeedforwardNetStillLoads) {
  // Version 2 (before memory): the shape record ends with the two activation codes.
  anv1::test::TempDir scratch;
  BinaryWriter w;
  w.u64(3);
  for (std::uint32_t n : {3u, 2u, 1u}) w.u32(n);
  w.u8(static_cast<std::uint8_t>(Activation::Tanh));
  w.u8(static_cast<std::uint8_t>(Activation::Sigmoid));
  std::vector<float> p(11);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<float>(i) / 10;
  w.f32s(p.data(), p.size());
  w.f64(7.0);
  ContainerKind v2 = kGenomeFileKind;
  v2.version = 2;
  write_container_file(scratch.path / "v2.genome", v2, w.bytes());
  const GenomeFile g = load_genome(scratch.path / "v2.genome");
  EXPECT_TRUE(g.shape == MlpShape({3, 2, 1}, Activation::Tanh, Activation::Sigmoid));
  EXPECT_FALSE(g.shape.memory.any());
  EXPECT_EQ(g.genome[10], 1.0f);
  EXPECT_EQ(g.fitness, 7.0);
}

TEST(RecurrentFiles, AStrategyOfARecurrentNetRestoresAndRefusesAnotherMemory) {
  Anv1Config c;
  c.population = 10;
  Anv1Strategy a(c, golden_shape(), 4);
  a.tell(std::vector<double>(10, 1.0));
  Anv1Strategy b(c, golden_shape(), 99);
  b.restore(a.state());
  EXPECT_EQ(b.state(), a.state());
  Anv1Strategy other(c, MlpShape({2, 3, 1}, Activation::Tanh, Activation::Linear, MlpMemory{true, 0}), 4);
  try {
    other.restore(a.state());
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("recurrent history 1"), std::string::npos) << e.what();
  }
}

TEST(RecurrentBehaviour, ANetWithMemoryIsProbedFromAResetState) {
  const Genome g = golden_genome();
  const Eigen::MatrixXf probes = Eigen::MatrixXf::Identity(2, 2);
  const Behaviour b = behaviour_of(golden_shape(), g, probes);
  ASSERT_EQ(b.size(), 2u);
  // One output: above 0.5 or not, each probe answered as the first step of an episode.
  for (int k = 0; k < 2; ++k) {
    RecurrentMlp fresh(golden_shape());
    EXPECT_EQ(b[static_cast<std::size_t>(k)], fresh.step(g, probes.col(k))[0] > 0.5f ? 1 : 0);
  }
}

namespace {

// Remember a cue: step 0 shows it (+1 or -1), then blank steps, and the last step asks for it back. The
// asked-for step looks the same whatever the cue was, so a net without memory answers both cues alike.
class CueTask : public Task {
 public:
  static constexpr int kSteps = 4;
  explicit CueTask(MlpShape s) : shape_(std::move(s)) {}
  // Answers (tanh) at the asking step, for cue +1 then -1.
  std::array<float, 2> answers(const Eigen::Ref<const Genome>& g) const {
    std::array<float, 2> a{};
    for (int c = 0; c < 2; ++c) {
      RecurrentMlp net(shape_);
      const float cue = c == 0 ? 1.0f : -1.0f;
      for (int t = 0; t < kSteps; ++t) {
        const Eigen::VectorXf x = vec({t == 0 ? cue : 0.0f, t == kSteps - 1 ? 1.0f : 0.0f});
        a[static_cast<std::size_t>(c)] = net.step(g, x)[0];
      }
    }
    return a;
  }
  bool solves(const Eigen::Ref<const Genome>& g) const {
    const auto a = answers(g);
    return a[0] > 0 && a[1] < 0;
  }
  Evaluation evaluate(const Population& pop, const EvalContext&) override {
    Evaluation e;
    for (Eigen::Index i = 0; i < pop.cols(); ++i) {
      const auto a = answers(pop.col(i));
      e.fitness.push_back(-(a[0] - 1.0) * (a[0] - 1.0) - (a[1] + 1.0) * (a[1] + 1.0));
    }
    return e;
  }

 private:
  MlpShape shape_;
};

// The best of an ANv2 run of 60 generations on CueTask with `shape`.
Genome evolve_cue(const MlpShape& shape, std::uint64_t seed) {
  Anv2Config c;
  c.base.population = 40;
  c.probes = random_probes(shape, 16, -1, 1, 5);
  Anv2Strategy s(c, shape, seed);
  CueTask task(shape);
  EvolutionConfig ec;
  ec.seed = seed;
  ec.max_generations = 60;
  Evolution ev(s, task, ec);
  ev.run();
  return ev.champion();
}

}  // namespace

TEST(RecurrentTask, RememberingACueIsSolvedWithMemoryAndNotWithout) {
  const MlpShape elman({2, 4, 1}, Activation::Tanh, Activation::Tanh, MlpMemory{true, 0});
  const MlpShape ff({2, 4, 1}, Activation::Tanh, Activation::Tanh);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    EXPECT_TRUE(CueTask(elman).solves(evolve_cue(elman, seed))) << "seed " << seed;
    const Genome best = evolve_cue(ff, seed);
    const auto a = CueTask(ff).answers(best);
    EXPECT_EQ(a[0], a[1]) << "seed " << seed;  // the asking step looks the same: one answer for both cues
    EXPECT_FALSE(CueTask(ff).solves(best));
  }
}
