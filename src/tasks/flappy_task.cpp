// The Flappy Bird task: MLP policies (with or without memory) in shared Box2D games, a game's policies
// stepped as one batch, games chunked over the thread pool.
#include "anv1/tasks/flappy_task.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "anv1/core/rng.hpp"
#include "anv1/evolve/batched_mlp.hpp"

namespace anv1 {

namespace {
void check_policy(const MlpShape& shape) {
  shape.validate();
  if (shape.inputs() != 3 || shape.outputs() != 1)
    throw std::invalid_argument("Flappy policy must have 3 inputs and 1 output, got " + shape.describe());
}
}  // namespace

FlappyOutcome play_flappy(const FlappyConfig& cfg, const MlpShape& shape, const std::vector<const float*>& genomes,
                          std::uint64_t pipe_seed, const std::function<void(const FlappyGame&)>& on_frame) {
  check_policy(shape);
  const int n = static_cast<int>(genomes.size());
  FlappyGame game(cfg, n, pipe_seed);
  FlappyOutcome out;
  out.lifetimes.assign(static_cast<std::size_t>(n), 0);
  if (on_frame) on_frame(game);
  // Every bird's policy in one batch, one lane per bird, each remembering its own game from an empty
  // state; lane_bird[k] is lane k's bird. The dead birds' lanes are dropped once they fill a block of
  // lanes the batch computes together and an eighth of the batch: a step computes at most a block or an
  // eighth more lanes than there are living birds, and a game copies the genomes about 8 ln(n) times at
  // most.
  BatchedMlp net(shape, genomes);
  std::vector<int> lane_bird(static_cast<std::size_t>(n));
  std::iota(lane_bird.begin(), lane_bird.end(), 0);
  std::vector<std::uint8_t> flap(static_cast<std::size_t>(n), 0);
  float obs[3];
  while (!game.done()) {
    out.bird_frames += game.alive();
    float* in0 = net.input_row(0);
    float* in1 = net.input_row(1);
    float* in2 = net.input_row(2);
    for (std::size_t k = 0; k < lane_bird.size(); ++k) {
      const int i = lane_bird[k];
      if (!game.bird(i).alive) continue;
      ++out.lifetimes[static_cast<std::size_t>(i)];
      game.observe(i, obs);
      in0[k] = obs[0];
      in1[k] = obs[1];
      in2[k] = obs[2];
    }
    net.step();
    const float* y = net.output_row(0);
    for (std::size_t k = 0; k < lane_bird.size(); ++k) {
      const int i = lane_bird[k];
      if (game.bird(i).alive) flap[static_cast<std::size_t>(i)] = y[k] <= 0.5f;  // the baseline flaps on <= 0.5
    }
    game.step(flap);
    if (on_frame) on_frame(game);
    const int dead_lanes = net.lanes() - game.alive();
    if (!game.done() && dead_lanes >= std::max(BatchedMlp::kLaneBlock, net.lanes() / 8)) {
      std::vector<int> keep, birds;
      for (std::size_t k = 0; k < lane_bird.size(); ++k)
        if (game.bird(lane_bird[k]).alive) {
          keep.push_back(static_cast<int>(k));
          birds.push_back(lane_bird[k]);
        }
      net.keep_lanes(keep);
      lane_bird.swap(birds);
    }
  }
  out.frames_played = game.frame();
  for (int i = 0; i < n; ++i) {
    const FlappyBird& b = game.bird(i);
    out.fitness.push_back(b.fitness);
    out.pipes.push_back(b.pipes);
    out.frames.push_back(b.frames);
    out.deaths.push_back(b.death);
  }
  return out;
}

FlappyTask::FlappyTask(FlappyConfig game, MlpShape policy) : game_(std::move(game)), policy_(std::move(policy)) {
  game_.validate();
  check_policy(policy_);
}

std::uint64_t FlappyTask::pipe_seed(std::uint64_t run_seed, int generation) {
  return derive_seed(run_seed, {static_cast<std::uint64_t>(generation)});
}

FlappyOutcome play_flappy_population(const FlappyConfig& cfg, const MlpShape& shape, const float* genomes, int n,
                                     std::uint64_t pipe_seed, ThreadPool* pool) {
  check_policy(shape);
  if (n < 1) throw std::invalid_argument("FlappyTask: empty population");
  const Eigen::Index params = shape.num_params();
  const int chunks = std::max(1, std::min(n, pool ? pool->size() : 1));
  std::vector<FlappyOutcome> parts(static_cast<std::size_t>(chunks));
  // Chunk c holds individuals c, c + chunks, c + 2 chunks, ...: interleaving spreads strong and weak
  // birds (neighbours in a population are often relatives) evenly over the threads.
  auto run_chunk = [&](int c) {
    std::vector<const float*> g;
    for (int i = c; i < n; i += chunks) g.push_back(genomes + static_cast<Eigen::Index>(i) * params);
    parts[static_cast<std::size_t>(c)] = play_flappy(cfg, shape, g, pipe_seed);
  };
  if (pool && chunks > 1) pool->parallel_for(chunks, run_chunk);
  else for (int c = 0; c < chunks; ++c) run_chunk(c);

  FlappyOutcome out;
  const auto un = static_cast<std::size_t>(n);
  out.fitness.assign(un, 0.0);
  out.pipes.assign(un, 0);
  out.frames.assign(un, 0);
  out.deaths.assign(un, FlappyDeath::None);
  out.lifetimes.assign(un, 0);
  for (int c = 0; c < chunks; ++c) {
    const FlappyOutcome& p = parts[static_cast<std::size_t>(c)];
    for (std::size_t k = 0; k < p.fitness.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(c) + k * static_cast<std::size_t>(chunks);
      out.fitness[i] = p.fitness[k];
      out.pipes[i] = p.pipes[k];
      out.frames[i] = p.frames[k];
      out.deaths[i] = p.deaths[k];
      out.lifetimes[i] = p.lifetimes[k];
    }
    out.frames_played = std::max(out.frames_played, p.frames_played);
    out.bird_frames += p.bird_frames;
  }
  return out;
}

namespace {
constexpr int kRecordWidth = FlappyTask::kRecordWidth;

// The records of every bird of `o`, in its order.
void write_records(const FlappyOutcome& o, double* records) {
  for (std::size_t i = 0; i < o.fitness.size(); ++i) {
    double* r = records + i * kRecordWidth;
    r[0] = o.fitness[i];
    r[1] = o.pipes[i];
    r[2] = o.lifetimes[i];
  }
}

// A generation's fitness and metrics from its birds' records: the one reduction, whether the birds flew
// in one process or were spread over MPI ranks.
Evaluation combine_records(const std::vector<double>& records, int n) {
  if (n < 1 || records.size() != static_cast<std::size_t>(n) * kRecordWidth)
    throw std::invalid_argument("FlappyTask::combine: " + std::to_string(records.size()) + " values for " +
                                std::to_string(n) + " records of " + std::to_string(kRecordWidth));
  Evaluation ev;
  ev.fitness.resize(static_cast<std::size_t>(n));
  // Integer totals (exact in any order): pipes and lifetimes are counts, held exactly in a double.
  long long best_pipes = 0, pipes_sum = 0, frames = 0, bird_frames = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const double* r = &records[i * kRecordWidth];
    ev.fitness[i] = r[0];
    const auto pipes = static_cast<long long>(r[1]), life = static_cast<long long>(r[2]);
    best_pipes = std::max(best_pipes, pipes);
    pipes_sum += pipes;
    frames = std::max(frames, life);  // the game lasts as long as its longest-lived bird
    bird_frames += life;
  }
  ev.metrics = {{"best_pipes", static_cast<double>(best_pipes)},
                {"mean_pipes", static_cast<double>(pipes_sum) / n},
                {"frames", static_cast<double>(frames)},
                {"bird_frames", static_cast<double>(bird_frames)}};
  return ev;
}
}  // namespace

std::vector<std::pair<std::string, double>> flappy_metrics(const FlappyOutcome& outcome) {
  const int n = static_cast<int>(outcome.fitness.size());
  std::vector<double> records(outcome.fitness.size() * kRecordWidth);
  write_records(outcome, records.data());
  return combine_records(records, n).metrics;
}

void FlappyTask::evaluate_subset(const Population& genomes, const std::vector<int>& individuals,
                                 const EvalContext& ctx, double* records) {
  if (genomes.rows() != policy_.num_params())
    throw std::invalid_argument("FlappyTask: population has " + std::to_string(genomes.rows()) +
                                " parameters per individual, the policy " + policy_.describe() + " needs " +
                                std::to_string(policy_.num_params()));
  const int n = static_cast<int>(genomes.cols());
  if (n < 1) throw std::invalid_argument("FlappyTask: empty population");
  if (static_cast<int>(individuals.size()) != n)
    throw std::invalid_argument("FlappyTask: " + std::to_string(individuals.size()) + " indices for " +
                                std::to_string(n) + " genomes");
  // Every bird of a generation flies the same pipes and birds never interact, so a bird's outcome does
  // not depend on which game (or process) it flies in: only the generation sets the seed.
  write_records(play_flappy_population(game_, policy_, genomes.data(), n, pipe_seed(ctx.seed, ctx.generation), ctx.pool),
                records);
}

Evaluation FlappyTask::combine(const std::vector<double>& records, int n) const { return combine_records(records, n); }

}  // namespace anv1
