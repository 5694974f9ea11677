// ANv1's adaptive mutation magnitude (magnitude.hpp): the 1/5th-rule schedule by hand, the strategy's
// notion of success, its state (format version 2, version 1 still read) and checkpoint exactness.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "anv1/evolve.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;
namespace fs = std::filesystem;

namespace {

// increase 16 with target 1/5: the factor for success rate p is 16^((p - 1/5) / (4/5)) = 2^(5p - 1):
// p = 0 halves, p = 1/5 keeps, p = 2/5 doubles, p = 1 multiplies by 16.
MagnitudeConfig sixteen_and_a_half(double min, double max) {
  MagnitudeConfig c;
  c.adaptation = MagnitudeAdaptation::OneFifth;
  c.increase = 16.0;
  c.target = 0.2;
  c.min = min;
  c.max = max;
  return c;
}

Anv1Config small_adaptive(double start, double min, double max) {
  Anv1Config c;
  c.population = 4;
  c.royal_family = 1;
  c.mutation_magnitude = start;
  c.magnitude = sixteen_and_a_half(min, max);
  return c;
}

// Fitness of 6 (the kept Winner and 5 offspring): slot 0 scores 1, the first k offspring 2, the others 0,
// so the success rate is k / 5.
std::vector<double> beating(int k) {
  std::vector<double> f(6, 0.0);
  f[0] = 1.0;
  for (int i = 1; i <= k; ++i) f[static_cast<std::size_t>(i)] = 2.0;
  return f;
}

// Fitness that makes individual `w` the only Winner (others 0, w 1).
std::vector<double> winner_at(int w, int n = 4) {
  std::vector<double> f(static_cast<std::size_t>(n), 0.0);
  f[static_cast<std::size_t>(w)] = 1.0;
  return f;
}

// Fitness rises as weights approach 0.3, plus noise from (seed, generation, individual) only.
class NoisyBowl : public Task {
 public:
  Evaluation evaluate(const Population& pop, const EvalContext& ctx) override {
    Evaluation e;
    e.fitness.resize(static_cast<std::size_t>(pop.cols()));
    for (int i = 0; i < pop.cols(); ++i) {
      Rng noise(derive_seed(ctx.seed, {static_cast<std::uint64_t>(ctx.generation), static_cast<std::uint64_t>(i)}));
      const double d = (pop.col(i).array() - 0.3f).square().sum();
      e.fitness[static_cast<std::size_t>(i)] = 100.0 / (1.0 + d) + noise.uniform(0, 0.1);
    }
    return e;
  }
};

// A strategy state of an anv1 strategy of a 3-layer feedforward net re-encoded at format version 1:
// the same bytes without version 3's memory fields in the shape record (u8, u32 after the str kind
// "anv1", the u64 layer count, 3 x u32 sizes and 2 x u8 activations) and without version 2's trailing f64.
std::string as_version_1(const std::string& state) {
  std::string payload = decode_container(kStrategyStateKind, state, "state");
  payload.erase(8 + 4 + 8 + 3 * 4 + 2, 5);
  payload.resize(payload.size() - 8);
  ContainerKind v1 = kStrategyStateKind;
  v1.version = 1;
  return encode_container(v1, payload);
}

}  // namespace

TEST(AdaptiveMagnitude, FollowsAHandComputedSchedule) {
  AdaptiveMagnitude m(sixteen_and_a_half(0.25, 100), 1.0);
  // rate p:   1    0   0   0   0    0     0 (at min)   1   1    1 (1024 clamped)   0.2   0.4
  // factor:   16  1/2 1/2 1/2 1/2  1/2   1/2          16  16   16                  1     2
  // value:    16   8   4   2   1   0.5  0.25  0.25    4   64   100                 100   100 (clamped)
  const double rate[] = {1, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0.2, 0.4};
  const double want[] = {16, 8, 4, 2, 1, 0.5, 0.25, 0.25, 4, 64, 100, 100, 100};
  for (int i = 0; i < 13; ++i) {
    m.update(rate[i]);
    EXPECT_DOUBLE_EQ(m.value(), want[i]) << "after update " << i;
  }
  m.update(0);    // 50
  m.update(0.4);  // 2^(5 * 0.4 - 1) = 2: 100
  EXPECT_DOUBLE_EQ(m.value(), 100);
  m.update(0);
  m.update(0.6);  // 2^(5 * 0.6 - 1) = 4: 200, clamped to 100
  EXPECT_DOUBLE_EQ(m.value(), 100);
  EXPECT_THROW(m.update(1.5), std::invalid_argument);
}

TEST(AdaptiveMagnitude, TheDefaultFactorsBalanceAtOneSuccessInFive) {
  MagnitudeConfig c;
  c.adaptation = MagnitudeAdaptation::OneFifth;
  EXPECT_NEAR(c.increase, std::exp(1.0 / 3.0), 1e-15);
  EXPECT_NEAR(c.factor(0.0), std::exp(-1.0 / 12.0), 1e-15);
  EXPECT_NEAR(c.factor(0.2), 1.0, 1e-15);
  AdaptiveMagnitude m(c, 3.0);
  m.update(1.0);
  EXPECT_NEAR(m.value(), 3.0 * std::exp(1.0 / 3.0), 1e-12);
  for (int i = 0; i < 4; ++i) m.update(0.0);  // rates averaging 1/5: back where it started
  EXPECT_NEAR(m.value(), 3.0, 1e-12);
}

TEST(AdaptiveMagnitude, OffNeverChanges) {
  AdaptiveMagnitude m(MagnitudeConfig{}, 0.5);
  m.update(1.0);
  m.update(0.0);
  EXPECT_EQ(m.value(), 0.5);
}

TEST(AdaptiveMagnitude, ValidationNamesTheField) {
  auto message = [](Anv1Config c) {
    try {
      c.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Anv1Config c = small_adaptive(1.0, 0.5, 2.0);
  EXPECT_EQ(message(c), "no error");
  c.magnitude.min = 0;
  EXPECT_NE(message(c).find("Anv1Config.magnitude.min must be finite and > 0, got 0"), std::string::npos) << message(c);
  c = small_adaptive(1.0, 0.5, 2.0);
  c.magnitude.max = 0.4;
  EXPECT_NE(message(c).find("Anv1Config.magnitude.max must be in [0.5, 1000000], got 0.4"), std::string::npos) << message(c);
  c = small_adaptive(1.0, 0.5, 2.0);
  c.magnitude.increase = 1.0;
  EXPECT_NE(message(c).find("Anv1Config.magnitude.increase must be finite and > 1, got 1"), std::string::npos);
  c = small_adaptive(1.0, 0.5, 2.0);
  c.magnitude.target = 1.0;
  EXPECT_NE(message(c).find("Anv1Config.magnitude.target must be in (0, 1), got 1"), std::string::npos);
  // The starting magnitude must lie inside the bounds only when it adapts.
  c = small_adaptive(3.0, 0.5, 2.0);
  EXPECT_NE(message(c).find("Anv1Config.mutation_magnitude must be in [0.5, 2], got 3"), std::string::npos) << message(c);
  c.magnitude.adaptation = MagnitudeAdaptation::Off;
  EXPECT_EQ(message(c), "no error");
}

// The success rate = the fraction of offspring (slots 1..N-1) above the kept Winner (slot 0); a tie is
// no success; generation 0 has no kept Winner and changes nothing.
TEST(Anv1AdaptiveMagnitude, TheSuccessRateIsTheShareOfOffspringBeatingTheKeptWinner) {
  Anv1Config c = small_adaptive(1.0, 1.0 / 64, 64);
  c.population = 6;
  Anv1Strategy s(c, MlpShape({2, 3, 1}), 5);
  //   told:       gen 0   5 of 5 beat  0 of 5   all tie with slot 0   2 of 5   3 of 5   1 of 5
  //   factor:     -       16           1/2      1/2                   2        4        1
  //   magnitude:  1       16           8        4                     8        32       32
  s.tell(beating(5));
  EXPECT_EQ(s.mutation_magnitude(), 1.0);
  s.tell(beating(5));
  EXPECT_DOUBLE_EQ(s.mutation_magnitude(), 16.0);
  s.tell(beating(0));
  EXPECT_DOUBLE_EQ(s.mutation_magnitude(), 8.0);
  s.tell(std::vector<double>(6, 1.0));
  EXPECT_DOUBLE_EQ(s.mutation_magnitude(), 4.0);
  s.tell(beating(2));
  EXPECT_DOUBLE_EQ(s.mutation_magnitude(), 8.0);
  s.tell(beating(3));
  EXPECT_DOUBLE_EQ(s.mutation_magnitude(), 32.0);
  s.tell(beating(1));
  EXPECT_DOUBLE_EQ(s.mutation_magnitude(), 32.0);
}

TEST(Anv1AdaptiveMagnitude, OffspringAreMutatedWithTheAdaptedMagnitude) {
  Anv1Config c = small_adaptive(1.0, 1.0 / 64, 64);
  c.resistance.start = 0.0;  // every weight mutates: each offspring of the Royal Family moves by U(-m, m)
  c.resistance.floor = 0.0;
  Anv1Strategy s(c, MlpShape({2, 3, 1}), 5);
  s.tell(winner_at(1));
  for (int i = 0; i < 7; ++i) s.tell(winner_at(0));  // rate 0 seven times: 1 / 128, clamped to 1 / 64
  ASSERT_EQ(s.mutation_magnitude(), 1.0 / 64);
  const Population& p = s.ask();
  const float moved = (p.col(1) - p.col(0)).cwiseAbs().maxCoeff();  // slot 1: the Winner's Royal copy
  EXPECT_GT(moved, 0.0f);
  EXPECT_LE(moved, 1.0f / 64 + 1e-6f);
}

TEST(Anv1AdaptiveMagnitude, OffIsTheConstantMagnitudeWhateverTheBounds) {
  Anv1Config plain;
  Anv1Config off = plain;
  off.magnitude.min = 0.1;
  off.magnitude.max = 0.2;  // 0.5 outside the bounds: fine while it does not adapt
  Anv1Strategy a(plain, MlpShape({2, 3, 1}), 5), b(off, MlpShape({2, 3, 1}), 5);
  for (int g = 0; g < 5; ++g) {
    std::vector<double> f(50);
    for (int i = 0; i < 50; ++i) f[static_cast<std::size_t>(i)] = (i * 37 + g * 11) % 50;
    a.tell(f);
    b.tell(f);
  }
  EXPECT_EQ(a.mutation_magnitude(), 0.5);
  EXPECT_EQ(a.ask(), b.ask());
}

TEST(Anv1AdaptiveMagnitude, StateCarriesTheMagnitudeSinceVersion2) {
  Anv1Strategy s(small_adaptive(1.0, 1.0 / 64, 64), MlpShape({2, 3, 1}), 5);
  s.tell(winner_at(0));
  s.tell({0.0, 1.0, 1.0, 1.0});  // every offspring beat the kept Winner: 16
  const std::string state = s.state();
  std::uint32_t version = 0;
  (void)decode_container(kStrategyStateKind, state, "state", &version);
  EXPECT_EQ(version, 3u);
  Anv1Strategy t(small_adaptive(1.0, 1.0 / 64, 64), MlpShape({2, 3, 1}), 99);
  t.restore(state);
  EXPECT_EQ(t.mutation_magnitude(), 16.0);
  EXPECT_EQ(t.ask(), s.ask());
  // A strategy whose bounds exclude the saved magnitude refuses the state and keeps its own.
  Anv1Strategy narrow(small_adaptive(1.0, 0.5, 8), MlpShape({2, 3, 1}), 99);
  try {
    narrow.restore(state);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("mutation magnitude 16 outside this strategy's [0.5, 8]"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(narrow.mutation_magnitude(), 1.0);
  EXPECT_EQ(narrow.generation(), 0);
}

TEST(Anv1AdaptiveMagnitude, AVersion1StateLoadsWithTheConfiguredMagnitude) {
  Anv1Strategy plain(Anv1Config{}, MlpShape({2, 3, 1}), 5);
  std::vector<double> f(50, 1.0);
  plain.tell(f);
  const std::string v1 = as_version_1(plain.state());
  Anv1Strategy again(Anv1Config{}, MlpShape({2, 3, 1}), 7);
  again.restore(v1);
  EXPECT_EQ(again.state(), plain.state());  // the same strategy, now written at version 3
  Anv1Config adaptive = small_adaptive(2.0, 1.0 / 64, 64);
  adaptive.population = 50;
  adaptive.royal_family = 4;
  Anv1Strategy on(adaptive, MlpShape({2, 3, 1}), 7);
  on.restore(v1);
  EXPECT_EQ(on.mutation_magnitude(), 2.0);
  EXPECT_EQ(on.generation(), 1);
  // A version from the future is refused by its number.
  ContainerKind v4 = kStrategyStateKind;
  v4.version = 4;
  try {
    on.restore(encode_container(v4, decode_container(kStrategyStateKind, plain.state(), "state")));
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 4, this build of anv1 reads version 1 to 3"), std::string::npos)
        << e.what();
  }
}

TEST(Anv1AdaptiveMagnitude, ResumedRunEqualsUninterruptedRun) {
  anv1::test::TempDir scratch;
  Anv1Config c;
  c.population = 20;
  c.mutation_magnitude = 0.5;
  c.magnitude.adaptation = MagnitudeAdaptation::OneFifth;
  c.magnitude.min = 0.01;
  c.magnitude.max = 5;
  EvolutionConfig cfg;
  cfg.seed = 9;
  cfg.max_generations = 10;
  Anv1Strategy s1(c, MlpShape({3, 8, 1}), 9);
  NoisyBowl t1;
  Evolution full(s1, t1, cfg);
  std::vector<double> magnitudes;
  full.add_observer([&](const Evolution& e, const GenerationRecord&) {
    magnitudes.push_back(static_cast<const Anv1Strategy&>(e.strategy()).mutation_magnitude());
  });
  full.run();
  // The run exercised the rule: the magnitude moved.
  EXPECT_LT(*std::min_element(magnitudes.begin(), magnitudes.end()),
            *std::max_element(magnitudes.begin(), magnitudes.end()));

  Anv1Strategy s2(c, MlpShape({3, 8, 1}), 9);
  NoisyBowl t2;
  Evolution first(s2, t2, cfg);
  for (int g = 0; g < 4; ++g) first.step();
  first.save_checkpoint(scratch.path / "ckpt");

  Anv1Strategy s3(c, MlpShape({3, 8, 1}), 9);
  NoisyBowl t3;
  Evolution resumed(s3, t3, cfg);
  resumed.load_checkpoint(scratch.path / "ckpt");
  EXPECT_EQ(s3.mutation_magnitude(), s2.mutation_magnitude());
  resumed.run();
  ASSERT_EQ(resumed.history().size(), full.history().size());
  for (std::size_t g = 0; g < full.history().size(); ++g) {
    EXPECT_EQ(resumed.history()[g].best, full.history()[g].best) << g;
    EXPECT_EQ(resumed.history()[g].mean, full.history()[g].mean) << g;
    EXPECT_EQ(resumed.history()[g].resistance, full.history()[g].resistance) << g;
  }
  EXPECT_EQ(s3.ask(), s1.ask());
  EXPECT_EQ(s3.mutation_magnitude(), s1.mutation_magnitude());
  EXPECT_EQ(s3.state(), s1.state());
}
