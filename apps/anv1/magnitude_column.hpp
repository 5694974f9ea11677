#pragma once
/// \file generations.csv's `mutation_magnitude` column, for runs whose ANv1 adapts its magnitude only: a
/// run with a constant magnitude keeps the columns it always had.

#include <memory>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/task.hpp"

namespace anv1::cli {

/// `inner`'s evaluation with one metric more, `mutation_magnitude`: the magnitude that bred the
/// population evaluated (as the mutation_resistance column, the configured one in generation 0).
class MagnitudeColumnTask : public Task {
 public:
  MagnitudeColumnTask(Task& inner, const Anv1Strategy& strategy) : inner_(inner), strategy_(strategy) {}
  Evaluation evaluate(const Population& population, const EvalContext& ctx) override {
    Evaluation e = inner_.evaluate(population, ctx);
    e.metrics.emplace_back("mutation_magnitude", strategy_.mutation_magnitude());
    return e;
  }

 private:
  Task& inner_;
  const Anv1Strategy& strategy_;
};

/// The task a run evaluates with: `inner` itself, or, when `strategy` is an ANv1 whose magnitude adapts,
/// a MagnitudeColumnTask around it held in `holder`.
inline Task& with_magnitude_column(Task& inner, const Strategy& strategy, std::unique_ptr<Task>& holder) {
  const auto* anv1 = dynamic_cast<const Anv1Strategy*>(&strategy);
  if (!anv1 || anv1->config().magnitude.adaptation == MagnitudeAdaptation::Off) return inner;
  holder = std::make_unique<MagnitudeColumnTask>(inner, *anv1);
  return *holder;
}

}  // namespace anv1::cli
