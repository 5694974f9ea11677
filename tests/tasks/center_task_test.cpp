#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/locnet/locnet.hpp"
#include "anv1/tasks/center_task.hpp"

using namespace anv1;

namespace {

// A head without a camera: the object's bearing (deg, + = left) is the whole state; a move turns the
// head by `inc` degrees. Cells by bearing: > 8 left column, |b| <= 8 centre, < -8 right, |b| > 24 none.
class FakeHead : public HeadRobot {
 public:
  double bearing = 0, start_offset = 16, inc = 10;
  void reset(StartSide s, std::uint64_t) override {
    bearing = s == StartSide::Left ? start_offset : s == StartSide::Right ? -start_offset : 0;
  }
  Image observe() override { return Image(4, 4, 3); }
  double yaw() override { return -bearing * M_PI / 180; }
  double pitch() override { return 0; }
  void apply(HeadCommand c) override {
    if (c == HeadCommand::MoveLeft) bearing -= inc;
    if (c == HeadCommand::MoveRight) bearing += inc;
  }
  std::optional<GroundTruth> ground_truth() override {
    GroundTruth g;
    g.bearing = bearing * M_PI / 180;
    if (std::abs(bearing) > 24) g.cell = Cell::None;
    else g.cell = bearing > 8 ? Cell::Left : bearing < -8 ? Cell::Right : Cell::Center;
    return g;
  }
};

// A FakeHead whose start bearing follows the reset seed (-24..24 deg): an individual's score depends on
// the seed it is given, so a seed taken from the wrong individual shows.
class SeededHead : public FakeHead {
 public:
  void reset(StartSide, std::uint64_t seed) override { bearing = static_cast<double>(seed % 7) * 8.0 - 24.0; }
};

// 10 -> 10 -> 3 net that maps a one-hot cell to the paper's correct action: hidden k copies input k
// (through tanh), each output sums the hidden units of its column.
Genome perfect_controller(const MlpShape& s) {
  Genome g = Genome::Zero(s.num_params());
  for (int k = 0; k < 10; ++k) g[s.weight_offset(0) + k * 10 + k] = 1.0f;  // W0 (10 x 10) identity
  for (int k = 0; k < 9; ++k) {
    int col = k % 3;  // 0 left -> MoveLeft (0), 1 centre -> NoMovement (1), 2 right -> MoveRight (2)
    g[s.weight_offset(1) + k * 3 + col] = 1.0f;  // W1 (3 x 10), column k = weights leaving hidden k
  }
  return g;
}

CenterTask fake_task(CenterConfig c) {
  c.perception = Perception::Oracle;
  return CenterTask(
      c,
      [] {
        CenterWorker w;
        w.robot = std::make_unique<FakeHead>();
        return w;
      },
      1);
}

}  // namespace

TEST(CenterReward, PaysOnlyTheCentringActionForEveryCell) {
  const HeadCommand L = HeadCommand::MoveLeft, N = HeadCommand::NoMovement, R = HeadCommand::MoveRight;
  for (int id = 0; id < kNumCells; ++id) {
    Cell c = static_cast<Cell>(id);
    HeadCommand want = id == 9 ? N : (id % 3 == 0 ? L : id % 3 == 1 ? N : R);
    for (HeadCommand a : {L, N, R}) {
      double expected = (id != 9 && a == want) ? 100.0 : 0.0;
      EXPECT_EQ(reward_center(c, a), expected) << cell_name(id) << " " << head_command_name(a);
    }
  }
  EXPECT_EQ(best_action(reward_center, Cell::TopLeft), L);
  EXPECT_EQ(best_action(reward_center, Cell::BottomRight), R);
  EXPECT_EQ(best_action(reward_center, Cell::None), N);
}

TEST(CenterReward, LeftThirdRewardAsksForAnotherBehaviour) {
  EXPECT_EQ(reward_left_third(Cell::Left, HeadCommand::NoMovement), 100);
  EXPECT_EQ(reward_left_third(Cell::Center, HeadCommand::MoveRight), 100);
  EXPECT_EQ(reward_left_third(Cell::Right, HeadCommand::MoveRight), 100);
  EXPECT_EQ(reward_left_third(Cell::Left, HeadCommand::MoveLeft), 0);
  EXPECT_EQ(reward_left_third(Cell::None, HeadCommand::NoMovement), 0);
  EXPECT_THROW(parse_reward("right-third"), std::invalid_argument);
  EXPECT_EQ(reward_function(Reward::LeftThird)(Cell::Left, HeadCommand::NoMovement), 100);
  EXPECT_EQ(reward_function(Reward::Center)(Cell::Left, HeadCommand::MoveLeft), 100);
}

TEST(CenterReward, NamesRoundTrip) {
  for (Reward r : {Reward::Center, Reward::LeftThird}) EXPECT_EQ(parse_reward(reward_name(r)), r);
  for (Perception p : {Perception::LocNet, Perception::Oracle}) EXPECT_EQ(parse_perception(perception_name(p)), p);
  for (Judge j : {Judge::Auto, Judge::Perceived, Judge::Truth}) EXPECT_EQ(parse_judge(judge_name(j)), j);
}

TEST(CenterTask, PerfectControllerScoresTheMaximumFromEveryStart) {
  for (StartSide s : {StartSide::Left, StartSide::Center, StartSide::Right}) {
    CenterConfig c;
    c.start = s;
    CenterTask t = fake_task(c);
    EpisodeTrace tr = t.run_episode(perfect_controller(c.shape()), s, 5, 1);
    EXPECT_EQ(tr.fitness, 500) << start_side_name(s);
    EXPECT_EQ(tr.final_truth, Cell::Center);
    EXPECT_EQ(tr.actions.size(), 5u);
  }
}

TEST(CenterTask, AControllerThatNeverMovesEarnsOnlyWhereTheObjectIsCentred) {
  CenterConfig c;
  CenterTask t = fake_task(c);
  Genome still = Genome::Zero(c.shape().num_params());
  still[c.shape().bias_offset(1) + 1] = 1.0f;  // NoMovement always wins
  EXPECT_EQ(t.run_episode(still, StartSide::Left, 5, 1).fitness, 0);
  EXPECT_EQ(t.run_episode(still, StartSide::Center, 5, 1).fitness, 500);
}

TEST(CenterTask, ResetsTheRobotBeforeEveryIndividualAndReportsAtMax) {
  CenterConfig c;
  CenterTask t = fake_task(c);
  Population pop(c.shape().num_params(), 3);
  pop.col(0) = perfect_controller(c.shape());
  pop.col(1) = Genome::Zero(c.shape().num_params());
  pop.col(2) = perfect_controller(c.shape());
  ThreadPool pool(1);
  Evaluation e = t.evaluate(pop, {1, 0, &pool});
  ASSERT_EQ(e.fitness.size(), 3u);
  EXPECT_EQ(e.fitness[0], 500);
  EXPECT_EQ(e.fitness[2], 500);  // unaffected by individual 1's moves: the robot was reset
  EXPECT_EQ(e.metrics.at(0).first, "at_max");
  EXPECT_EQ(e.metrics.at(0).second, 2);
}

TEST(CenterTask, StopRuleNeedsKIndividualsAtTheMaximum) {
  auto rule = stop_when_count_at_least(500, 7);
  Evaluation e;
  e.fitness = std::vector<double>(15, 400);
  for (int i = 0; i < 6; ++i) e.fitness[static_cast<std::size_t>(i)] = 500;
  EXPECT_FALSE(rule(e));
  e.fitness[6] = 500;
  EXPECT_TRUE(rule(e));
}

TEST(CenterTask, EveryStepRewardReachesTheMaximumByCountingCorrectActions) {
  // 5 x 13.7 sums to 68.49999999999999 < 68.5: compared as a sum, 53 of the values 0.1..199.9 could
  // never converge. The perfect controller must be at the maximum, and stop the run, for all of them.
  int below = 0;
  for (int tenths = 1; tenths <= 1999; ++tenths) {
    CenterConfig c;
    c.step_reward = tenths / 10.0;
    CenterTask t = fake_task(c);
    Population pop(c.shape().num_params(), 2);
    pop.col(0) = perfect_controller(c.shape());
    pop.col(1) = Genome::Zero(c.shape().num_params());
    ThreadPool pool(1);
    const Evaluation e = t.evaluate(pop, {1, 0, &pool});
    below += e.fitness[0] < c.max_fitness();
    ASSERT_EQ(metric(GenerationRecord{0, 0, 0, 0, 0, 0, 0, e.metrics}, "at_max"), 1) << c.step_reward;
    ASSERT_TRUE(stop_when_at_max(1)(e)) << c.step_reward;
    ASSERT_FALSE(stop_when_at_max(2)(e)) << c.step_reward;
  }
  EXPECT_GT(below, 0) << "no step reward rounds below its maximum: the case this guards is gone";
  CenterConfig c;
  c.step_reward = 13.7;
  EpisodeTrace tr = fake_task(c).run_episode(perfect_controller(c.shape()), StartSide::Left, 5, 1);
  EXPECT_LT(tr.fitness, c.max_fitness());
  EXPECT_EQ(tr.correct, 5);
  EXPECT_TRUE(tr.at_max());
}

TEST(CenterTask, TheAtMaxStopRuleRefusesAnEvaluationWithoutTheMetric) {
  Evaluation e;
  e.fitness = {500, 500};
  EXPECT_THROW(stop_when_at_max(1)(e), std::logic_error);
}

TEST(CenterTask, ValidatesItsConfigAndGenomeLength) {
  CenterConfig c;
  c.episodes = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.reward = static_cast<Reward>(7);
  EXPECT_THROW(c.validate(), ConfigError);
  CenterConfig ok;
  CenterTask t = fake_task(ok);
  EXPECT_THROW(t.run_episode(Genome::Zero(5), StartSide::Left, 5, 1), std::invalid_argument);
}

namespace {
struct SimRun {
  int generations = 0;
  bool converged = false;
  std::vector<double> best;
  std::vector<double> perception_accuracy;  // per generation
};
SimRun run_sim(Perception p, StartSide start, std::uint64_t seed, int threads) {
  CenterConfig c;
  c.start = start;
  c.perception = p;
  auto model = HeadModel::load("");
  std::shared_ptr<locnet::LocNet> base;
  if (p == Perception::LocNet) {
    locnet::LocNetConfig lc;
    lc.card = ANV1_MODEL_CARD;
    base = std::make_shared<locnet::LocNet>(lc);
  }
  CenterTask task(
      c,
      [model, base] {
        CenterWorker w;
        w.robot = std::make_unique<HeadWorld>(HeadWorldConfig{}, model);
        if (base) {
          auto net = std::make_shared<locnet::LocNet>(base->clone());
          w.classify = [net](const Image& im) { return net->classify(im).probs; };
        }
        return w;
      },
      threads);
  Anv1Config ac;
  ac.population = 15;
  Anv1Strategy s(ac, c.shape(), seed);
  EvolutionConfig ec;
  ec.seed = seed;
  ec.threads = threads;
  ec.max_generations = 30;
  ec.stop_when = stop_when_at_max(7);
  Evolution ev(s, task, ec);
  ev.run();
  SimRun r;
  for (auto& h : ev.history())
    for (auto& m : h.metrics)
      if (m.first == "perception_accuracy") r.perception_accuracy.push_back(m.second);
  r.generations = static_cast<int>(ev.history().size());
  r.converged = ev.converged();
  for (auto& h : ev.history()) r.best.push_back(h.best);
  return r;
}
}  // namespace

// What anv1::mpi relies on: reset seeds follow the individual's index in the generation, not its place
// in a subset, so subsets evaluated apart (here in reverse) combine into the whole Evaluation.
TEST(CenterTask, AnySplitOfAGenerationCombinesToItsEvaluation) {
  CenterConfig c;
  c.perception = Perception::Oracle;
  CenterTask task(c, [] { return CenterWorker{std::make_unique<SeededHead>(), {}}; }, 1);
  Anv1Config ac;
  ac.population = 8;
  Anv1Strategy s(ac, c.shape(), 4);
  const Population& p = s.ask();
  const Evaluation whole = task.evaluate(p, EvalContext{4, 2, nullptr});
  std::vector<double> records(8 * 4);
  for (const std::vector<int>& part : {std::vector<int>{7, 5, 3, 1}, std::vector<int>{6, 4, 2, 0}}) {
    Population sub(p.rows(), 4);
    for (int k = 0; k < 4; ++k) sub.col(k) = p.col(part[static_cast<std::size_t>(k)]);
    std::vector<double> r(4 * 4);
    task.evaluate_subset(sub, part, EvalContext{4, 2, nullptr}, r.data());
    for (int k = 0; k < 4; ++k)
      for (int f = 0; f < 4; ++f) records[static_cast<std::size_t>(part[static_cast<std::size_t>(k)] * 4 + f)] = r[static_cast<std::size_t>(k * 4 + f)];
  }
  const Evaluation split = task.combine(records, 8);
  EXPECT_EQ(split.fitness, whole.fitness);
  EXPECT_EQ(split.metrics, whole.metrics);
  ASSERT_EQ(whole.metrics.size(), 2u);  // at_max and perception_accuracy (the simulator knows the truth)
}

// Building a worker (a GL context, a LocNet import) while another thread runs an episode is what
// crashed a loaded CI run: every pool thread's worker is made before the first episode starts.
TEST(CenterTask, EveryWorkerIsMadeBeforeTheFirstEpisode) {
  struct CountingHead : FakeHead {
    std::atomic<int>* made;
    std::vector<int>* seen;
    std::mutex* m;
    void reset(StartSide s, std::uint64_t seed) override {
      std::lock_guard<std::mutex> lk(*m);
      seen->push_back(made->load());
      FakeHead::reset(s, seed);
    }
  };
  std::atomic<int> made{0};
  std::vector<int> seen;
  std::mutex m;
  CenterConfig c;
  c.perception = Perception::Oracle;
  CenterTask task(
      c,
      [&] {
        auto h = std::make_unique<CountingHead>();
        h->made = &made;
        h->seen = &seen;
        h->m = &m;
        ++made;
        return CenterWorker{std::move(h), {}};
      },
      3);
  Anv1Config ac;
  ac.population = 12;
  Anv1Strategy s(ac, c.shape(), 1);
  ThreadPool pool(3);
  task.evaluate(s.ask(), EvalContext{1, 0, &pool});
  EXPECT_EQ(made.load(), 3);
  ASSERT_EQ(seen.size(), 12u);
  for (int n : seen) EXPECT_EQ(n, 3);
}

TEST(CenterTaskSim, OracleRunConvergesInTheSimulator) {
  SimRun r = run_sim(Perception::Oracle, StartSide::Left, 3, 1);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.generations, 15);
}

TEST(CenterTaskSim, SameSeedGivesSameGenerationsWithOneAndTwoThreads) {
  SimRun a = run_sim(Perception::Oracle, StartSide::Right, 5, 1);
  SimRun b = run_sim(Perception::Oracle, StartSide::Right, 5, 2);
  EXPECT_EQ(a.generations, b.generations);
  EXPECT_EQ(a.best, b.best);
}

TEST(CenterTaskSim, LocNetInTheLoopConvergesFromTheLeftAndPerceivesCorrectly) {
  SimRun r = run_sim(Perception::LocNet, StartSide::Left, 1, 2);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.generations, 15);
  // Rewards are judged on the ground truth (Judge::Auto in the sim), and LocNet must be right about
  // the cells it sees: a model that always says the same class would fail here.
  ASSERT_FALSE(r.perception_accuracy.empty());
  double mean = 0;
  for (double a : r.perception_accuracy) mean += a;
  EXPECT_GE(mean / static_cast<double>(r.perception_accuracy.size()), 0.9);
}

TEST(CenterTask, PerceivedJudgeUsesThePerceptionAndTruthNeedsASimulator) {
  struct Blind : FakeHead {
    std::optional<GroundTruth> ground_truth() override { return std::nullopt; }
  };
  CenterConfig c;
  c.perception = Perception::LocNet;
  c.judge = Judge::Auto;
  // A classifier that always reports "left": a perfect controller moves left every step and, judged
  // on perception (no ground truth here), earns the maximum.
  auto left = [](const Image&) {
    std::array<float, kNumCells> p{};
    p[static_cast<int>(Cell::Left)] = 1.0f;
    return p;
  };
  CenterTask t(c, [&] { return CenterWorker{std::make_unique<Blind>(), left}; }, 1);
  EXPECT_EQ(t.run_episode(perfect_controller(c.shape()), StartSide::Center, 5, 1).fitness, 500);
  c.judge = Judge::Truth;
  CenterTask t2(c, [&] { return CenterWorker{std::make_unique<Blind>(), left}; }, 1);
  EXPECT_THROW(t2.run_episode(perfect_controller(c.shape()), StartSide::Center, 5, 1), std::runtime_error);
}
