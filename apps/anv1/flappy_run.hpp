#pragma once
/// \file One Flappy training run's library settings: what `anv1 flappy train` runs once and
/// `anv1 flappy compare` once per (seed, algorithm).

#include <cstdint>
#include <memory>

#include "anv1/env/flappy_game.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/anv2_strategy.hpp"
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
  Anv2Config anv2;      ///< ANv2 on `anv1`'s settings; validated when the algorithm is anv2
  BatchuConfig batchu;
  EvolutionConfig evolution;

  /// The strategy (with its initial population).
  std::unique_ptr<Strategy> make_strategy() const;
};

/// Most memory one Flappy run may need, bytes (8 GiB): a run estimated above it is refused up front
/// (flappy_run_memory) rather than ending in std::bad_alloc.
inline constexpr double kFlappyMaxRunBytes = 8.0 * (1ULL << 30);
/// Evaluation memory per bird (its Box2D body, fixture and outcome), bytes: a generous measure.
inline constexpr double kFlappyBytesPerBird = 1024.0;
/// Copies of the population a run holds at its peak: the population, the next one while breeding, and
/// the checkpoint's serialised state, writer and container.
inline constexpr double kFlappyPopulationCopies = 5.0;

/// Estimated peak memory of a run with `params` parameters per genome and `pop` individuals, bytes.
double flappy_run_memory(long long params, int pop);

/// The settings of a run of `o` on `threads` evaluation threads (o.hidden 0 = the paper's). Throws the
/// library's ConfigError (Anv1Config.population, MlpShape.sizes[1], EvolutionConfig.max_generations, ...)
/// for a bad value, before any population is drawn; UsageError (with the numbers) when the run's estimated
/// memory exceeds kFlappyMaxRunBytes.
FlappyRun flappy_run(const FlappyTrainOptions& o, int threads);

}  // namespace anv1::cli
