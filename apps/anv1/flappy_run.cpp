#include "flappy_run.hpp"

#include <algorithm>

namespace anv1::cli {

int paper_hidden(StrategyKind algo) { return algo == StrategyKind::Anv1 ? 50 : 7; }

FlappyConfig flappy_game_config(int max_frames) {
  FlappyConfig c;
  c.max_frames = max_frames;
  c.validate();
  return c;
}

FlappyRun flappy_run(const FlappyTrainOptions& o, int threads) {
  FlappyRun r;
  r.algo = o.algo;
  r.seed = o.seed;
  r.game = flappy_game_config(o.max_frames);
  r.shape = MlpShape({3, o.hidden == 0 ? paper_hidden(o.algo) : o.hidden, 1}, Activation::Sigmoid, Activation::Sigmoid);

  r.anv1.population = o.pop;
  r.anv1.royal_family = std::min(4, std::max(o.pop, 1) - 1);  // max: no overflow for a bad --pop, refused below
  r.anv1.mutation_magnitude = o.mutation_magnitude;
  r.anv1.init = InitConfig{InitKind::Uniform, o.init_scale};
  r.anv1.resistance.floor = o.resistance_floor;
  r.anv1.validate();

  r.batchu.population = o.pop;
  r.batchu.swap_mode = o.crossover;
  r.batchu.validate();

  r.evolution.seed = o.seed;
  r.evolution.threads = threads;
  r.evolution.max_generations = o.generations;
  r.evolution.validate();
  return r;
}

std::unique_ptr<Strategy> FlappyRun::make_strategy() const {
  if (algo == StrategyKind::Anv1) return std::make_unique<Anv1Strategy>(anv1, shape, seed);
  return std::make_unique<BatchuStrategy>(batchu, shape, seed);
}

}  // namespace anv1::cli
