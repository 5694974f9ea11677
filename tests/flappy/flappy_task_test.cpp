// The Flappy task: MLP policies, seeds per generation, thread-count independence, a golden trajectory.
#include <gtest/gtest.h>

#include <cstring>

#include "anv1/core/binary.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/tasks/flappy_task.hpp"

namespace anv1 {
namespace {

// A 3-H-1 sigmoid genome that flaps when the bird is more than `margin` px below the gap centre
// (hidden unit 0), with small random weights elsewhere that do not reach the output.
Genome playing_genome(const MlpShape& s, float margin, std::uint64_t seed) {
  Rng rng(seed);
  Genome g(s.num_params());
  for (int i = 0; i < g.size(); ++i) g[i] = static_cast<float>(rng.uniform(-0.05, 0.05));
  const int h = s.sizes[1];
  g[s.weight_offset(0) + 0] = 512.0f;           // W0(0, y)
  g[s.weight_offset(0) + h] = 0.0f;             // W0(0, distance)
  g[s.weight_offset(0) + 2 * h] = -512.0f;      // W0(0, gap centre)
  g[s.bias_offset(0)] = -margin;
  for (int j = 0; j < h; ++j) g[s.weight_offset(1) + j] = 0.0f;
  g[s.weight_offset(1)] = -40.0f;
  g[s.bias_offset(1)] = 20.0f;
  return g;
}

Population mixed_population(const MlpShape& s, int n, std::uint64_t seed) {
  Population p(s.num_params(), n);
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    if (i % 3 == 0) {
      p.col(i) = playing_genome(s, 8.0f + static_cast<float>(i % 10), seed + static_cast<std::uint64_t>(i));
    } else {
      for (int k = 0; k < p.rows(); ++k) p(k, i) = static_cast<float>(rng.uniform(-1.0, 1.0));
    }
  }
  return p;
}

// The columns of `p` as play_flappy takes them.
std::vector<const float*> genome_pointers(const Population& p) {
  std::vector<const float*> g;
  for (Eigen::Index i = 0; i < p.cols(); ++i) g.push_back(p.col(i).data());
  return g;
}

TEST(FlappyTask, RejectsPoliciesOfTheWrongShape) {
  EXPECT_THROW(FlappyTask(FlappyConfig{}, MlpShape({4, 7, 1})), std::invalid_argument);
  EXPECT_THROW(FlappyTask(FlappyConfig{}, MlpShape({3, 7, 2})), std::invalid_argument);
  FlappyTask t(FlappyConfig{}, MlpShape({3, 7, 1}));
  Population wrong(10, 4);
  wrong.setZero();
  ThreadPool pool(1);
  EXPECT_THROW(t.evaluate(wrong, EvalContext{1, 0, &pool}), std::invalid_argument);
}

TEST(FlappyTask, FitnessIsFramesPlus25PerPipeAndTheGenomePolicyPlays) {
  FlappyConfig c;
  c.max_frames = 1500;
  MlpShape s({3, 7, 1});
  Population p(s.num_params(), 2);
  p.col(0) = playing_genome(s, 12.0f, 1);
  p.col(1).setZero();  // output sigmoid(0) = 0.5 <= 0.5: flaps every frame, dies at the top
  FlappyTask t(c, s);
  ThreadPool pool(1);
  Evaluation ev = t.evaluate(p, EvalContext{3, 0, &pool});
  ASSERT_EQ(ev.fitness.size(), 2u);
  EXPECT_GT(ev.fitness[0], 121.0 + 25.0);  // passed the first pipe (its edge reaches the bird at frame 121)
  EXPECT_EQ(ev.fitness[1], 28.0);  // 244 - 9k < 0 first at frame 28: 28 frames credited, no pipe
  double best_pipes = -1;
  for (const auto& m : ev.metrics)
    if (m.first == "best_pipes") best_pipes = m.second;
  EXPECT_GE(best_pipes, 1.0);
  EXPECT_EQ(std::fmod(ev.fitness[0] - best_pipes * 25.0, 1.0), 0.0);
}

TEST(FlappyTask, ResultsAreIdenticalForAnyThreadCount) {
  FlappyConfig c;
  c.max_frames = 2000;
  MlpShape s({3, 50, 1});
  FlappyTask t(c, s);
  Population p = mixed_population(s, 50, 9);
  ThreadPool one(1), two(2), three(3);
  for (int gen : {0, 1}) {
    Evaluation a = t.evaluate(p, EvalContext{17, gen, &one});
    Evaluation b = t.evaluate(p, EvalContext{17, gen, &two});
    Evaluation d = t.evaluate(p, EvalContext{17, gen, &three});
    EXPECT_EQ(a.fitness, b.fitness);
    EXPECT_EQ(a.fitness, d.fitness);
    ASSERT_EQ(a.metrics.size(), b.metrics.size());
    for (std::size_t k = 0; k < a.metrics.size(); ++k) {
      EXPECT_EQ(a.metrics[k], b.metrics[k]);
      EXPECT_EQ(a.metrics[k], d.metrics[k]);
    }
  }
}

TEST(FlappyTask, ARecurrentPolicyGivesTheSameResultsAtAnyThreadCountAndRemembersPerBird) {
  FlappyConfig c;
  c.max_frames = 1500;
  const MlpShape s({3, 6, 1}, Activation::Sigmoid, Activation::Sigmoid, MlpMemory{true, 1});
  FlappyTask t(c, s);
  Rng rng(4);
  Population p(s.num_params(), 12);
  for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
  ThreadPool one(1), two(2), three(3);
  const Evaluation a = t.evaluate(p, EvalContext{5, 0, &one});
  EXPECT_EQ(a.fitness, t.evaluate(p, EvalContext{5, 0, &two}).fitness);
  EXPECT_EQ(a.fitness, t.evaluate(p, EvalContext{5, 0, &three}).fitness);
  // A bird's memory is its own: flown alone it scores what it scored beside the others.
  for (int i : {0, 5, 11}) {
    const FlappyOutcome alone = play_flappy(c, s, {p.col(i).data()}, FlappyTask::pipe_seed(5, 0));
    EXPECT_EQ(alone.fitness[0], a.fitness[static_cast<std::size_t>(i)]) << i;
  }
}

// What anv1::mpi relies on: individuals evaluated in any subsets, in any order, give the records that
// combine into the whole generation's Evaluation, and the metrics are the one game's own totals.
TEST(FlappyTask, AnySplitOfAGenerationCombinesToItsEvaluation) {
  FlappyConfig c;
  c.max_frames = 2000;
  MlpShape s({3, 7, 1});
  FlappyTask t(c, s);
  const int n = 40;
  Population p = mixed_population(s, n, 5);
  ThreadPool two(2);
  const EvalContext ctx{23, 3, &two};
  const Evaluation whole = t.evaluate(p, ctx);
  std::vector<double> records(static_cast<std::size_t>(n) * 3);
  // Three subsets: every third individual from 2, a reversed run, and the rest.
  std::vector<std::vector<int>> parts(3);
  for (int i = 2; i < n; i += 3) parts[0].push_back(i);
  for (int i = n - 1; i >= 0; --i)
    if (i % 3 != 2 && i >= n / 2) parts[1].push_back(i);
  for (int i = 0; i < n / 2; ++i)
    if (i % 3 != 2) parts[2].push_back(i);
  for (const auto& part : parts) {
    Population sub(p.rows(), static_cast<Eigen::Index>(part.size()));
    for (std::size_t k = 0; k < part.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = p.col(part[k]);
    std::vector<double> r(part.size() * 3);
    t.evaluate_subset(sub, part, EvalContext{23, 3, nullptr}, r.data());
    for (std::size_t k = 0; k < part.size(); ++k)
      for (int f = 0; f < 3; ++f) records[static_cast<std::size_t>(part[k]) * 3 + f] = r[k * 3 + f];
  }
  const Evaluation split = t.combine(records, n);
  EXPECT_EQ(split.fitness, whole.fitness);
  EXPECT_EQ(split.metrics, whole.metrics);
  // The metrics are the game's: its length and its bird-frames, with all birds in one game.
  const FlappyOutcome game = play_flappy(c, s, genome_pointers(p), FlappyTask::pipe_seed(23, 3));
  EXPECT_EQ(split.metrics[2], std::make_pair(std::string("frames"), static_cast<double>(game.frames_played)));
  EXPECT_EQ(split.metrics[3], std::make_pair(std::string("bird_frames"), static_cast<double>(game.bird_frames)));
  EXPECT_THROW(t.combine(records, n - 1), std::invalid_argument);
}

// play_flappy_population (what FlappyTask::evaluate and the Python package share): per-bird results in
// population order whatever the chunking, the same as one game of all the birds, and the task's numbers.
TEST(FlappyTask, PopulationPlayKeepsPopulationOrderAndMatchesEvaluate) {
  FlappyConfig c;
  c.max_frames = 2000;
  MlpShape s({3, 50, 1});
  Population p = mixed_population(s, 11, 4);
  const std::vector<const float*> all = genome_pointers(p);
  const std::uint64_t seed = FlappyTask::pipe_seed(5, 2);
  const FlappyOutcome one_game = play_flappy(c, s, all, seed);
  ThreadPool three(3);
  for (ThreadPool* pool : {static_cast<ThreadPool*>(nullptr), &three}) {
    const FlappyOutcome o = play_flappy_population(c, s, p.data(), static_cast<int>(p.cols()), seed, pool);
    EXPECT_EQ(o.fitness, one_game.fitness);
    EXPECT_EQ(o.pipes, one_game.pipes);
    EXPECT_EQ(o.frames, one_game.frames);
    EXPECT_EQ(o.deaths, one_game.deaths);
    EXPECT_EQ(o.frames_played, one_game.frames_played);
    EXPECT_EQ(o.bird_frames, one_game.bird_frames);
    EXPECT_EQ(o.lifetimes, one_game.lifetimes);
  }
  FlappyTask t(c, s);
  Evaluation ev = t.evaluate(p, EvalContext{5, 2, &three});
  EXPECT_EQ(ev.fitness, one_game.fitness);
  EXPECT_EQ(ev.metrics, flappy_metrics(one_game));
  EXPECT_THROW(play_flappy_population(c, s, p.data(), 0, seed, nullptr), std::invalid_argument);
}

TEST(FlappyTask, EachGenerationFliesItsOwnSeededPipes) {
  EXPECT_EQ(FlappyTask::pipe_seed(5, 3), derive_seed(5, {3}));
  EXPECT_NE(FlappyTask::pipe_seed(5, 3), FlappyTask::pipe_seed(5, 4));
  FlappyConfig c;
  c.max_frames = 3000;
  MlpShape s({3, 7, 1});
  FlappyTask t(c, s);
  Population p = mixed_population(s, 12, 2);
  ThreadPool pool(1);
  Evaluation g0 = t.evaluate(p, EvalContext{5, 0, &pool});
  Evaluation g0again = t.evaluate(p, EvalContext{5, 0, &pool});
  Evaluation g1 = t.evaluate(p, EvalContext{5, 1, &pool});
  EXPECT_EQ(g0.fitness, g0again.fitness);
  EXPECT_NE(g0.fitness, g1.fitness);
}

// Golden: positions of every bird in every frame for a fixed population and seed. A change to the
// physics, the rules, the observation or the policy's arithmetic changes this hash.
TEST(FlappyTask, GoldenTrajectoryHashOfAFixedPopulation) {
  FlappyConfig c;
  c.max_frames = 3000;
  MlpShape s({3, 7, 1});
  Population p = mixed_population(s, 9, 4);
  const std::vector<const float*> g = genome_pointers(p);
  std::uint64_t h = fnv1a64("", 0);
  int frames = 0;
  FlappyOutcome out = play_flappy(c, s, g, 1234, [&](const FlappyGame& game) {
    ++frames;
    for (int i = 0; i < game.num_birds(); ++i) {
      const float y = game.bird(i).y;
      h = fnv1a64(&y, sizeof y, h);
    }
    for (const FlappyPipe& pipe : game.pipes()) h = fnv1a64(&pipe.x, sizeof pipe.x, h);
  });
  EXPECT_EQ(frames, out.frames_played + 1);
  EXPECT_GT(out.frames_played, 1000);  // the playing genomes fly long enough to meet many pipes
  EXPECT_EQ(h, 0x70f9307addb9fb8bULL) << std::hex << h;
}

}  // namespace
}  // namespace anv1
