// The Flappy Bird task: MLP policies in shared Box2D games, chunked over the thread pool.
#include "anv1/tasks/flappy_task.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "anv1/core/rng.hpp"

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
  Mlp mlp(shape);
  std::vector<std::uint8_t> flap(static_cast<std::size_t>(n), 0);
  FlappyOutcome out;
  out.lifetimes.assign(static_cast<std::size_t>(n), 0);
  if (on_frame) on_frame(game);
  float obs[3];
  float y = 0.0f;
  while (!game.done()) {
    out.bird_frames += game.alive();
    for (int i = 0; i < n; ++i) {
      if (!game.bird(i).alive) continue;
      ++out.lifetimes[static_cast<std::size_t>(i)];
      game.observe(i, obs);
      mlp.forward_unchecked(genomes[static_cast<std::size_t>(i)], obs, &y);
      flap[static_cast<std::size_t>(i)] = y <= 0.5f;  // the baseline flaps on <= 0.5
    }
    game.step(flap);
    if (on_frame) on_frame(game);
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
  const std::uint64_t seed = pipe_seed(ctx.seed, ctx.generation);
  const int chunks = std::max(1, std::min(n, ctx.pool ? ctx.pool->size() : 1));
  // Chunk c holds columns c, c + chunks, c + 2 chunks, ...: interleaving spreads strong and weak birds
  // (neighbours in a population are often relatives) evenly over the threads.
  auto run_chunk = [&](int c) {
    std::vector<const float*> g;
    for (int i = c; i < n; i += chunks) g.push_back(genomes.col(i).data());
    const FlappyOutcome p = play_flappy(game_, policy_, g, seed);
    for (std::size_t k = 0; k < p.fitness.size(); ++k) {
      double* r = records + (static_cast<std::size_t>(c) + k * static_cast<std::size_t>(chunks)) * 3;
      r[0] = p.fitness[k];
      r[1] = p.pipes[k];
      r[2] = p.lifetimes[k];
    }
  };
  if (ctx.pool && chunks > 1) ctx.pool->parallel_for(chunks, run_chunk);
  else for (int c = 0; c < chunks; ++c) run_chunk(c);
}

Evaluation FlappyTask::combine(const std::vector<double>& records, int n) const {
  if (n < 1 || records.size() != static_cast<std::size_t>(n) * 3)
    throw std::invalid_argument("FlappyTask::combine: " + std::to_string(records.size()) + " values for " +
                                std::to_string(n) + " records of 3");
  Evaluation ev;
  ev.fitness.resize(static_cast<std::size_t>(n));
  // Integer totals (exact in any order): pipes and lifetimes are counts, held exactly in a double.
  long long best_pipes = 0, pipes_sum = 0, frames = 0, bird_frames = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const double* r = &records[i * 3];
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

}  // namespace anv1
