// The tracking task on a fake head (no MuJoCo): the object's path and the head are a few numbers, so
// each step's outcome is known by hand.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/tasks/track_task.hpp"

using namespace anv1;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A head without a camera: the head's yaw and the object's azimuth (degrees, + = left) are the whole
// state. Cells by the bearing (azimuth - yaw): > 8 left column, |b| <= 8 centre, < -8 right, |b| > 24
// none. A move turns the head by `inc` degrees; reset puts head and object at 0.
struct TrackFakeHead : HeadRobot {
  double yaw_deg = 0, azimuth_deg = 0, inc = 10;
  void reset(StartSide, std::uint64_t) override { yaw_deg = azimuth_deg = 0; }
  Image observe() override { return Image(4, 4, 3); }
  double yaw() override { return yaw_deg * kDeg; }
  double pitch() override { return 0; }
  void apply(HeadCommand c) override {
    if (c == HeadCommand::MoveLeft) yaw_deg += inc;
    if (c == HeadCommand::MoveRight) yaw_deg -= inc;
  }
  std::optional<GroundTruth> ground_truth() override {
    const double b = azimuth_deg - yaw_deg;
    GroundTruth g;
    g.bearing = b * kDeg;
    g.cell = std::abs(b) > 24 ? Cell::None : b > 8 ? Cell::Left : b < -8 ? Cell::Right : Cell::Center;
    return g;
  }
};

TrackTask fake_task(TrackConfig c, int max_workers = 1) {
  c.perception = Perception::Oracle;
  return TrackTask(
      c,
      [] {
        auto head = std::make_unique<TrackFakeHead>();
        TrackFakeHead* h = head.get();
        TrackWorker w;
        w.mover.azimuth = [h] { return h->azimuth_deg * kDeg; };
        w.mover.set_azimuth = [h](double rad) { h->azimuth_deg = rad / kDeg; };
        w.head.robot = std::move(head);
        return w;
      },
      max_workers);
}

TrackConfig sweep(double speed, int steps) {
  TrackConfig c;
  c.motion.motion = Motion::Sweep;
  c.motion.speed = speed;
  c.steps = steps;
  return c;
}

TrackPolicy always(HeadCommand a) {
  return {[a](const Eigen::VectorXf&, HeadCommand) { return a; }};
}

}  // namespace

TEST(TrackTask, CountsTheStepsThatEndWithTheObjectCentred) {
  // A still head and an object sweeping 2.5 deg a step: 2.5, 5, 7.5 are centred (<= 8), 10 on are not.
  TrackTask task = fake_task(sweep(0.25, 10));
  const TrackTrace t = task.run_episode(always(HeadCommand::NoMovement), 7);
  EXPECT_EQ(t.centred, 3);
  ASSERT_EQ(t.end_truth.size(), 10u);
  EXPECT_EQ(t.end_truth[2], Cell::Center);
  EXPECT_NE(t.end_truth[3], Cell::Center);
  EXPECT_EQ(t.seen_truth[0], Cell::Center);  // the episode starts pointed at the object
}

TEST(TrackTask, TheObjectMovesAfterTheActionSoTurningWithItScoresEveryStep) {
  // Sweep at the head's own speed: turning the way it goes keeps it at bearing 0 every step; turning
  // the other way loses it at once. Which way it goes follows the seed: both ways are checked.
  TrackTask task = fake_task(sweep(1.0, 5));
  int went_left = 0, went_right = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const TrackTrace t = task.run_episode(always(HeadCommand::MoveLeft), seed);
    if (t.offsets[0] > 0) {
      ++went_left;
      EXPECT_EQ(t.centred, 5) << seed;
    } else {
      ++went_right;
      EXPECT_EQ(t.centred, 0) << seed;
    }
  }
  EXPECT_GT(went_left, 0);
  EXPECT_GT(went_right, 0);
}

TEST(TrackTask, TheRuleAlwaysLagsAnObjectAsFastAsTheHead) {
  // Seeing it off centre, the rule turns 10 deg, and the object has moved 10 deg further meanwhile.
  TrackTask task = fake_task(sweep(1.0, 5));
  EXPECT_EQ(task.run_episode(rule_policy(), 3).centred, 0);
}

TEST(TrackTask, RuleCentredFractionAtHalfSpeedIsTheGoldenValue) {
  // Golden values, measured once with this build (2026-12-15) by this very loop, on the fake head
  // (cells at +-8 and +-24 deg, 10 deg moves) with ground-truth perception, 30 steps, the episode
  // seeds `anv1 track` checks with for --seed 1: centred steps out of 20 x 30 per motion at speed 0.5.
  // They pin the order perceive -> act -> object moves -> judge and the motions' paths: a change to
  // either moves them. The sweep's 300 (exactly half) is also what it must be: 5 deg a step against
  // 10 deg moves, the rule alternates "still centred" (bearing 5) and "left behind" (bearing 10).
  const std::pair<Motion, int> golden[] = {{Motion::Sweep, 300}, {Motion::Sine, 440}, {Motion::Walk, 370}};
  for (const auto& [motion, want] : golden) {
    TrackConfig c = sweep(0.5, 30);
    c.motion.motion = motion;
    TrackTask task = fake_task(c);
    int centred = 0;
    for (std::uint64_t e = 0; e < 20; ++e) centred += task.run_episode(rule_policy(), derive_seed(1, {0x7e57, e})).centred;
    EXPECT_EQ(centred, want) << motion_name(motion);
  }
}

TEST(TrackTask, TheControlNetSeesItsPreviousAction) {
  // 13 -> 3 -> 3 net: hidden j copies input 10 + j (the previous action, one-hot), output (j + 1) % 3
  // reads hidden j: the policy answers the action after its previous one, whatever it perceives.
  TrackConfig c = sweep(0.5, 5);
  c.hidden = 3;
  TrackTask task = fake_task(c);
  const MlpShape s = c.shape();
  Genome g = Genome::Zero(s.num_params());
  for (int j = 0; j < 3; ++j) {
    // Column-major (out x in) matrices: weight (out, in) at in * outs + out.
    g[s.weight_offset(0) + (kNumCells + j) * 3 + j] = 1.0f;  // W0 (3 x 13)
    g[s.weight_offset(1) + j * 3 + (j + 1) % 3] = 1.0f;     // W1 (3 x 3)
  }
  const TrackPolicy p = task.genome_policy(g);
  Eigen::VectorXf centre = Eigen::VectorXf::Zero(kNumCells);
  centre[static_cast<int>(Cell::Center)] = 1.0f;
  EXPECT_EQ(p.act(centre, HeadCommand::MoveLeft), HeadCommand::NoMovement);
  EXPECT_EQ(p.act(centre, HeadCommand::NoMovement), HeadCommand::MoveRight);
  EXPECT_EQ(p.act(centre, HeadCommand::MoveRight), HeadCommand::MoveLeft);
  EXPECT_THROW(task.genome_policy(Genome::Zero(5)), std::invalid_argument);
}

TEST(TrackTask, FitnessIsTheSameWhateverTheThreadCount) {
  TrackTask one = fake_task(sweep(0.5, 30), 1), two = fake_task(sweep(0.5, 30), 2);
  Rng rng(4);
  Population pop(one.config().shape().num_params(), 6);
  for (Eigen::Index i = 0; i < pop.size(); ++i) pop.data()[i] = static_cast<float>(rng.uniform() * 2 - 1);
  ThreadPool p1(1), p2(2);
  const Evaluation a = one.evaluate(pop, {9, 3, &p1}), b = two.evaluate(pop, {9, 3, &p2});
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.metrics, b.metrics);
}

TEST(TrackTask, ARecurrentControlNetRemembersWithinAnEpisodeAndForgetsBetween) {
  // 13 -> 1 -> 3, recurrent: the hidden unit counts the steps (its own last value + 1, linear), and
  // output 0 (Move Left) reads it against a bias: No Movement for the first 2 steps, then Move Left.
  TrackConfig c = sweep(0.5, 6);
  c.hidden = 1;
  c.hidden_activation = Activation::Linear;
  c.memory = {true, 0};
  TrackTask task = fake_task(c);
  const MlpShape s = c.shape();
  ASSERT_EQ(s.layer_inputs(0), kTrackInputs + 1);
  Genome g = Genome::Zero(s.num_params());
  g[s.weight_offset(0) + kTrackInputs] = 1.0f;  // h_t = h_{t-1} + 1
  g[s.bias_offset(0)] = 1.0f;
  g[s.weight_offset(1) + 0] = 1.0f;              // out 0 = h - 2.5, out 1 = 0, out 2 = -1
  g[s.bias_offset(1) + 0] = -2.5f;
  g[s.bias_offset(1) + 2] = -1.0f;
  const TrackPolicy p = task.genome_policy(g);
  const auto actions = [&] {
    const TrackTrace t = task.run_episode(p, 3);
    return t.actions;
  };
  const std::vector<HeadCommand> want = {HeadCommand::NoMovement, HeadCommand::NoMovement, HeadCommand::MoveLeft,
                                         HeadCommand::MoveLeft,   HeadCommand::MoveLeft,   HeadCommand::MoveLeft};
  EXPECT_EQ(actions(), want);
  EXPECT_EQ(actions(), want);  // the next episode starts from an empty memory again
}

TEST(TrackTask, ARecurrentPolicyGivesTheSameFitnessAtOneTwoAndThreeThreads) {
  TrackConfig c = sweep(0.5, 30);
  c.motion.motion = Motion::Walk;
  c.memory = {true, 1};
  c.trials = 2;
  TrackTask one = fake_task(c, 1), two = fake_task(c, 2), three = fake_task(c, 3);
  Rng rng(6);
  Population pop(c.shape().num_params(), 7);
  for (Eigen::Index i = 0; i < pop.size(); ++i) pop.data()[i] = static_cast<float>(rng.uniform() * 2 - 1);
  ThreadPool p1(1), p2(2), p3(3);
  const Evaluation a = one.evaluate(pop, {9, 3, &p1}), b = two.evaluate(pop, {9, 3, &p2}),
                   d = three.evaluate(pop, {9, 3, &p3});
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.fitness, d.fitness);
  EXPECT_EQ(a.metrics, d.metrics);
}

TEST(TrackTask, TrialsSumTheCentredStepsOfEpisodesOfTheirOwnSeeds) {
  // A random net, so that episodes differ; trials 1 keeps the one-trial seeds, trial t > 0 adds t.
  TrackConfig c = sweep(0.5, 30);
  c.motion.motion = Motion::Walk;
  TrackTask one = fake_task(c);
  c.trials = 3;
  TrackTask three = fake_task(c);
  Rng rng(8);
  Population pop(c.shape().num_params(), 2);
  for (Eigen::Index i = 0; i < pop.size(); ++i) pop.data()[i] = static_cast<float>(rng.uniform() * 2 - 1);
  ThreadPool p1(1);
  const Evaluation a = one.evaluate(pop, {5, 2, &p1}), b = three.evaluate(pop, {5, 2, &p1});
  for (int i = 0; i < 2; ++i) {
    const auto ind = static_cast<std::uint64_t>(i);
    const TrackPolicy policy = one.genome_policy(pop.col(i));
    const int first = one.run_episode(policy, derive_seed(5, {2, ind})).centred;
    EXPECT_EQ(a.fitness[ind], first);
    EXPECT_EQ(b.fitness[ind], first + one.run_episode(policy, derive_seed(5, {2, ind, 1})).centred +
                                  one.run_episode(policy, derive_seed(5, {2, ind, 2})).centred);
  }
  EXPECT_EQ(c.goal_steps(), 81);  // 90% of 3 x 30
}

TEST(TrackTask, AtGoalMeansNinetyPercentOfTheSteps) {
  EXPECT_EQ(sweep(0.5, 30).goal_steps(), 27);
  EXPECT_EQ(sweep(0.5, 5).goal_steps(), 5);
  TrackTask task = fake_task(sweep(0.5, 30));
  const Evaluation e = task.combine({27, 1, 30, 30, 26, 0, 30, 30}, 2);
  EXPECT_EQ(e.fitness, (std::vector<double>{27, 26}));
  EXPECT_TRUE(stop_when_at_goal(1)(e));
  EXPECT_FALSE(stop_when_at_goal(2)(e));
}

TEST(TrackTask, RandomPolicyIsSeededAndUsesAllThreeActions) {
  const Eigen::VectorXf p = Eigen::VectorXf::Zero(kNumCells);
  TrackPolicy a = random_policy(5), b = random_policy(5);
  int seen[3] = {0, 0, 0};
  for (int k = 0; k < 60; ++k) {
    const HeadCommand x = a.act(p, HeadCommand::NoMovement);
    EXPECT_EQ(x, b.act(p, HeadCommand::NoMovement));
    ++seen[static_cast<int>(x)];
  }
  for (int n : seen) EXPECT_GT(n, 0);
}

TEST(TrackConfig, ValidateNamesTheField) {
  TrackConfig c;
  c.steps = 0;
  try {
    c.validate();
    FAIL() << "steps 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "TrackConfig.steps must be in 1..1000, got 0");
  }
  c = TrackConfig{};
  c.motion.speed = -1;
  EXPECT_THROW(c.validate(), ConfigError);
}

// As in CenterTask: every pool thread's worker exists before the first episode starts, since building
// one (a GL context, a LocNet import) while another thread renders is what crashed a loaded run.
TEST(TrackTask, EveryWorkerIsMadeBeforeTheFirstEpisode) {
  struct CountingHead : TrackFakeHead {
    std::atomic<int>* made = nullptr;
    std::vector<int>* seen = nullptr;
    std::mutex* m = nullptr;
    void reset(StartSide s, std::uint64_t seed) override {
      std::lock_guard<std::mutex> lk(*m);
      seen->push_back(made->load());
      TrackFakeHead::reset(s, seed);
    }
  };
  std::atomic<int> made{0};
  std::vector<int> seen;
  std::mutex m;
  TrackConfig c = sweep(0.5, 3);
  c.perception = Perception::Oracle;
  TrackTask task(
      c,
      [&] {
        auto head = std::make_unique<CountingHead>();
        CountingHead* h = head.get();
        h->made = &made;
        h->seen = &seen;
        h->m = &m;
        TrackWorker w;
        w.mover.azimuth = [h] { return h->azimuth_deg * kDeg; };
        w.mover.set_azimuth = [h](double rad) { h->azimuth_deg = rad / kDeg; };
        w.head.robot = std::move(head);
        ++made;
        return w;
      },
      3);
  Population pop = Population::Zero(c.shape().num_params(), 12);
  ThreadPool pool(3);
  task.evaluate(pop, {1, 0, &pool});
  EXPECT_EQ(made.load(), 3);
  ASSERT_EQ(seen.size(), 12u);
  for (int n : seen) EXPECT_EQ(n, 3);
}
