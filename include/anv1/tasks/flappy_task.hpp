#pragma once
/// \file The Flappy Bird task: a population of MLP policies flies one shared game per generation.
///
/// Policy: the baseline's 3 inputs (FlappyGame::observe) into an MLP with one output; the bird flaps
/// when the output is <= 0.5 (the baseline's rule). Fitness: FlappyBird::fitness (+1 per frame alive,
/// +25 per pipe). Generation g of a run with seed s flies the pipe sequence of derive_seed(s, {g}).
///
/// Threads: the population is dealt into interleaved chunks, one game per chunk, all with the same pipe
/// seed. Birds never interact and Box2D positions are exact (see flappy.hpp), so the fitness values
/// are identical for any number of threads.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "anv1/core/thread_pool.hpp"
#include "anv1/env/flappy_game.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/evolve/partitioned_task.hpp"

namespace anv1 {

/// What a batch of policies achieved in one game.
struct FlappyOutcome {
  std::vector<double> fitness;     ///< per bird
  std::vector<int> pipes;          ///< per bird
  std::vector<int> frames;         ///< per bird, frames credited
  std::vector<FlappyDeath> deaths; ///< per bird (None: alive at the frame cap)
  int frames_played = 0;           ///< frames the game lasted
  long long bird_frames = 0;       ///< sum over frames of the birds alive (simulation work done)
  /// per bird, frames it was alive at the start of: sums to bird_frames, its maximum is frames_played,
  /// so a population's totals follow from any split of it into games
  std::vector<int> lifetimes;
};

/// Flies genomes[0..n) (each shape.num_params() floats) in one game with `pipe_seed`. `on_frame`, when
/// set, is called before the first frame and after every frame (for rendering).
/// Throws std::invalid_argument unless the shape has 3 inputs and 1 output.
FlappyOutcome play_flappy(const FlappyConfig& cfg, const MlpShape& shape, const std::vector<const float*>& genomes,
                          std::uint64_t pipe_seed, const std::function<void(const FlappyGame&)>& on_frame = {});

/// Flies the `n` genomes stored one after another at `genomes` (genome i at genomes + i *
/// shape.num_params(): the columns of a Population, or the rows of a C-contiguous (N, P) array) in games
/// with `pipe_seed`, spread over `pool` (null: the calling thread) in interleaved chunks, one game per
/// chunk. Results per bird in population order; frames_played is the longest game's, bird_frames the sum.
/// FlappyTask::evaluate and the Python package share this one implementation.
FlappyOutcome play_flappy_population(const FlappyConfig& cfg, const MlpShape& shape, const float* genomes, int n,
                                     std::uint64_t pipe_seed, ThreadPool* pool);

/// A generation's metrics from its outcome: best_pipes, mean_pipes, frames (the game's length), bird_frames.
std::vector<std::pair<std::string, double>> flappy_metrics(const FlappyOutcome& outcome);

/// The evolution loop's view of Flappy Bird.
/// evaluate() (PartitionedTask): fitness per column; metrics best_pipes, mean_pipes, frames (the length
/// of the generation's game) and bird_frames, combined from records {fitness, pipes, lifetime}.
class FlappyTask : public PartitionedTask {
 public:
  /// Validates both; the policy must have 3 inputs and 1 output.
  FlappyTask(FlappyConfig game, MlpShape policy);
  /// A bird's record: {fitness, pipes, lifetime}.
  static constexpr int kRecordWidth = 3;
  int record_width() const override { return kRecordWidth; }
  /// Throws std::invalid_argument when the genomes' rows are not the policy's parameter count or there
  /// are none.
  void evaluate_subset(const Population& genomes, const std::vector<int>& individuals, const EvalContext& ctx,
                       double* records) override;
  Evaluation combine(const std::vector<double>& records, int n) const override;

  /// Pipe seed of generation `generation` of a run with seed `run_seed`.
  static std::uint64_t pipe_seed(std::uint64_t run_seed, int generation);
  const FlappyConfig& game() const { return game_; }
  const MlpShape& policy() const { return policy_; }

 private:
  FlappyConfig game_;
  MlpShape policy_;
};

}  // namespace anv1
