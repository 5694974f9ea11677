#pragma once
/// \file generations.csv's `mutation_magnitude` column, for runs whose ANv1 or ANv2 adapts its magnitude
/// only: a run with a constant magnitude keeps the columns it always had.

#include <functional>
#include <memory>
#include <utility>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/anv2_strategy.hpp"
#include "anv1/evolve/task.hpp"

namespace anv1::cli {

/// `inner`'s evaluation with one metric more, `mutation_magnitude`: the magnitude that bred the
/// population evaluated (as the mutation_resistance column, the configured one in generation 0).
class MagnitudeColumnTask : public Task {
 public:
  MagnitudeColumnTask(Task& inner, std::function<double()> magnitude) : inner_(inner), magnitude_(std::move(magnitude)) {}
  Evaluation evaluate(const Population& population, const EvalContext& ctx) override {
    Evaluation e = inner_.evaluate(population, ctx);
    e.metrics.emplace_back("mutation_magnitude", magnitude_());
    return e;
  }

 private:
  Task& inner_;
  std::function<double()> magnitude_;
};

/// The task a run evaluates with: `inner` itself, or, when `strategy` is an ANv1 or ANv2 whose magnitude
/// adapts, a MagnitudeColumnTask around it held in `holder`.
inline Task& with_magnitude_column(Task& inner, const Strategy& strategy, std::unique_ptr<Task>& holder) {
  if (const auto* a = dynamic_cast<const Anv1Strategy*>(&strategy);
      a && a->config().magnitude.adaptation != MagnitudeAdaptation::Off)
    holder = std::make_unique<MagnitudeColumnTask>(inner, [a] { return a->mutation_magnitude(); });
  else if (const auto* b = dynamic_cast<const Anv2Strategy*>(&strategy);
           b && b->config().base.magnitude.adaptation != MagnitudeAdaptation::Off)
    holder = std::make_unique<MagnitudeColumnTask>(inner, [b] { return b->mutation_magnitude(); });
  else
    return inner;
  return *holder;
}

}  // namespace anv1::cli
