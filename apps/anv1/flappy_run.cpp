#include "flappy_run.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "cli.hpp"

namespace anv1::cli {

int paper_hidden(StrategyKind algo) { return algo == StrategyKind::Batchu ? kFlappyBatchuHidden : kFlappyAnv1Hidden; }

FlappyConfig flappy_game_config(int max_frames) {
  FlappyConfig c;
  c.max_frames = max_frames;
  c.validate();
  return c;
}

double flappy_run_memory(long long params, int pop) {
  const double population = static_cast<double>(params) * pop * sizeof(float);
  return kFlappyPopulationCopies * population + kFlappyBytesPerBird * pop;
}

namespace {

std::string gigabytes(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f GiB", bytes / static_cast<double>(1ULL << 30));
  return b;
}

// Refuses a run whose population could not be held: the numbers, before anything is allocated.
void check_run_memory(const MlpShape& shape, int pop) {
  const long long params = shape.num_params();
  const double need = flappy_run_memory(params, pop);
  if (need <= kFlappyMaxRunBytes) return;
  throw UsageError("a " + shape.describe() + " network (" + std::to_string(params) + " parameters) with --pop " +
                   std::to_string(pop) + " needs about " + gigabytes(need) + " (the population is " +
                   gigabytes(static_cast<double>(params) * pop * sizeof(float)) + ", held up to " +
                   std::to_string(static_cast<int>(kFlappyPopulationCopies)) +
                   " times), over the limit of " + gigabytes(kFlappyMaxRunBytes) + "; lower --pop or --hidden");
}

}  // namespace

FlappyRun flappy_run(const FlappyTrainOptions& o, int threads) {
  FlappyRun r;
  r.algo = o.algo;
  r.seed = o.seed;
  r.game = flappy_game_config(o.max_frames);
  r.shape = flappy_policy_shape(o.hidden == 0 ? paper_hidden(o.algo) : o.hidden, policy_memory(o));
  r.anv1 = flappy_anv1_config(o.pop, o.mutation_magnitude, o.init_scale, o.resistance_floor,
                              flappy_magnitude_config(o.adaptive_magnitude, o.magnitude_min, o.magnitude_max));
  r.anv1.init = policy_init(r.anv1.init, o);
  r.batchu = flappy_batchu_config(o.pop, o.crossover);
  r.batchu.init = policy_init(r.batchu.init, o);
  if (o.algo == StrategyKind::Anv2) r.anv2 = anv2_config(r.anv1, o, flappy_probes(r.shape));

  r.evolution.seed = o.seed;
  r.evolution.threads = threads;
  r.evolution.max_generations = o.generations;
  r.evolution.validate();
  check_run_memory(r.shape, o.pop);
  return r;
}

std::unique_ptr<Strategy> FlappyRun::make_strategy() const {
  if (algo == StrategyKind::Anv1) return std::make_unique<Anv1Strategy>(anv1, shape, seed);
  if (algo == StrategyKind::Anv2) return std::make_unique<Anv2Strategy>(anv2, shape, seed);
  return std::make_unique<BatchuStrategy>(batchu, shape, seed);
}

}  // namespace anv1::cli
