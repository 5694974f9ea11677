#pragma once
/// \file A Task whose individuals can be evaluated apart, anywhere, and whose generation result is
/// combined from one fixed-width record per individual.
///
/// Why: a distributed evaluator (anv1::mpi) hands any subset of a generation to any process. For its
/// numbers to be the single-process numbers, (1) individual i of generation g must come out the same in
/// any subset (its seeds derive from (run seed, generation, i), never from its neighbours), and (2) the
/// generation's metrics must be a function of the per-individual records alone, combined in individual
/// order. evaluate() is defined here as exactly that combine over every individual, so the local path and
/// the distributed one run the same reduction on the same records, bit for bit.

#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/evolve/population.hpp"
#include "anv1/evolve/task.hpp"

namespace anv1 {

class PartitionedTask : public Task {
 public:
  /// Doubles per individual's record; record[0] is its fitness. The same every call.
  virtual int record_width() const = 0;

  /// Evaluates individuals `individuals` (global indices in the generation) of generation ctx.generation:
  /// column k of `genomes` is individual individuals[k]. Writes individuals.size() records of
  /// record_width() doubles, one after another, to `records`.
  virtual void evaluate_subset(const Population& genomes, const std::vector<int>& individuals, const EvalContext& ctx,
                               double* records) = 0;

  /// The generation's Evaluation from the records of individuals 0..n-1, in that order (n x width).
  virtual Evaluation combine(const std::vector<double>& records, int n) const = 0;

  /// Every individual through evaluate_subset, then combine: what any partition of the work also gives.
  Evaluation evaluate(const Population& population, const EvalContext& ctx) final {
    const int n = static_cast<int>(population.cols());
    std::vector<int> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    std::vector<double> records(static_cast<std::size_t>(n) * static_cast<std::size_t>(record_width()));
    evaluate_subset(population, all, ctx, records.data());
    return combine(records, n);
  }
};

}  // namespace anv1
