#pragma once
/// \file One Flappy training run's library settings: what `anv1 flappy train` runs once and
/// `anv1 flappy compare` once per (seed, algorithm).

#include <cstdint>
#include <memory>

#include "anv1/env/flappy_game.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/evolve/mlp.hpp"
#include "flappy.hpp"

namespace anv1::cli {

/// Hidden neurons the paper uses: 50 for ANv1, 7 for the baseline.
int paper_hidden(StrategyKind algo);

/// The game every command plays: the defaults with `max_frames`, validated (FlappyConfig.max_frames).
FlappyConfig flappy_game_config(int max_frames);

/// A run's settings, each validated by its library config.
struct FlappyRun {
  StrategyKind algo = StrategyKind::Anv1;
  std::uint64_t seed = 1;
  FlappyConfig game;
  MlpShape shape;
  Anv1Config anv1;      ///< validated whatever the algorithm: config.json records these settings
  BatchuConfig batchu;
  EvolutionConfig evolution;

  /// The strategy (with its initial population).
  std::unique_ptr<Strategy> make_strategy() const;
};

/// The settings of a run of `o` on `threads` evaluation threads (o.hidden 0 = the paper's). Throws the
/// library's ConfigError (Anv1Config.population, MlpShape.sizes[1], EvolutionConfig.max_generations, ...)
/// for a bad value, before any population is drawn.
FlappyRun flappy_run(const FlappyTrainOptions& o, int threads);

}  // namespace anv1::cli
