#pragma once
/// \file The evolution loop's only view of the world: a Task turns a population into fitness values.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/population.hpp"
#include "anv1/core/thread_pool.hpp"

namespace anv1 {

/// What a task may use while evaluating one generation.
struct EvalContext {
  std::uint64_t seed = 0;      ///< the run's seed; derive per-generation/individual seeds from it
  int generation = 0;          ///< 0-based generation being evaluated
  ThreadPool* pool = nullptr;  ///< workers to spread the evaluation over (never null inside Evolution)
};

/// A generation's result: one fitness per individual (higher is better) and optional extra columns
/// for the per-generation record, e.g. {"best_pipes", 12}. Metric names must be the same every generation.
struct Evaluation {
  std::vector<double> fitness;
  std::vector<std::pair<std::string, double>> metrics;
};

/// A problem to evolve controllers for. Implementations must make evaluate() a function of
/// (population, ctx.seed, ctx.generation) alone, whatever the pool size, so that runs are reproducible.
class Task {
 public:
  virtual ~Task() = default;
  /// Evaluates every column of `population`.
  virtual Evaluation evaluate(const Population& population, const EvalContext& ctx) = 0;
};

}  // namespace anv1
