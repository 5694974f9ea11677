// anv1._flappy: Flappy Bird (anv1::flappy, anv1::tasks) for Python: the population evaluation of a
// generation (the CLI's own, over the caller's numpy array) and the CLI's presets.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <string>
#include <vector>

#include "anv1/core/thread_pool.hpp"
#include "anv1/tasks/flappy_presets.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "configs.hpp"
#include "errors.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace anv1::python {
namespace {

/// A generation's outcome with the metrics the CLI writes to generations.csv.
struct FlappyResult {
  FlappyOutcome outcome;
  std::vector<std::pair<std::string, double>> metrics;
};

FlappyResult evaluate(const ArrayLike& population_in, const MlpShape& shape, std::uint64_t seed, int generation,
                      int max_frames, int threads) {
  if (shape.inputs() != 3 || shape.outputs() != 1)
    throw nb::value_error(("shape must have 3 inputs and 1 output (the Flappy policy), got " + shape.describe()).c_str());
  if (generation < 0) throw nb::value_error(("generation must be >= 0, got " + std::to_string(generation)).c_str());
  FlappyConfig game;
  game.max_frames = max_frames;
  naming_kwargs({{"FlappyConfig.max_frames", "max_frames"}}, [&] { game.validate(); });
  naming_kwargs({{"ThreadPool.threads", "threads"}}, [&] { require_in("ThreadPool.threads", threads, 1, 1024); });
  InArray<float> pop = as_array<float>(population_in, "population");
  require_ndim(pop, 2, "population", "(N, P)");
  require_dim(pop, 1, static_cast<std::size_t>(shape.num_params()), "population", "parameters of " + shape.describe());
  if (pop.shape(0) < 1) throw nb::value_error("population must hold at least one individual, got shape (0, P)");
  if (pop.shape(0) > 1000000) throw nb::value_error("population must hold at most 1000000 individuals");
  FlappyResult r;
  {
    // The birds fly in C++ on the caller's array (row i = genome i, as a Population's column i).
    nb::gil_scoped_release release;
    std::unique_ptr<ThreadPool> pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
    r.outcome = play_flappy_population(game, shape, pop.data(), static_cast<int>(pop.shape(0)),
                                       FlappyTask::pipe_seed(seed, generation), pool.get());
  }
  r.metrics = flappy_metrics(r.outcome);
  return r;
}

template <class T>
Array1<T> vector_array(const std::vector<T>& v) {
  return copy_array1(v.data(), v.size());
}

}  // namespace
}  // namespace anv1::python

NB_MODULE(_flappy, m) {
  using namespace anv1;
  using namespace anv1::python;
  m.doc() = "Flappy Bird on Box2D: the population evaluation of a generation, and one game stepped from Python.";
  nb::module_::import_("anv1._evolve");  // MlpShape and the strategies' types, for signatures
  bind_flappy_game(m);

  m.attr("ANV1_HIDDEN") = kFlappyAnv1Hidden;
  m.attr("BATCHU_HIDDEN") = kFlappyBatchuHidden;
  m.attr("ROYAL_FAMILY") = kFlappyRoyalFamily;
  m.attr("ANV1_MUTATION_MAGNITUDE") = kFlappyAnv1MutationMagnitude;
  m.attr("ANV1_INIT_SCALE") = kFlappyAnv1InitScale;
  m.attr("MAX_FRAMES") = FlappyConfig{}.max_frames;

  nb::class_<FlappyResult>(m, "FlappyResult",
                           "One generation's game: per bird (in population order) and the generation's metrics.")
      .def_prop_ro("fitness", [](const FlappyResult& r) { return vector_array(r.outcome.fitness); }, nb::rv_policy::move,
                   "(N,) float64: +1 per frame alive, +25 per pipe passed (the paper's fitness).")
      .def_prop_ro("pipes", [](const FlappyResult& r) { return vector_array(r.outcome.pipes); }, nb::rv_policy::move,
                   "(N,) int32: pipes each bird passed.")
      .def_prop_ro("frames", [](const FlappyResult& r) { return vector_array(r.outcome.frames); }, nb::rv_policy::move,
                   "(N,) int32: frames credited to each bird.")
      .def_prop_ro("deaths",
                   [](const FlappyResult& r) {
                     std::vector<std::string> d;
                     for (FlappyDeath x : r.outcome.deaths) d.push_back(flappy_death_name(x));
                     return d;
                   },
                   "How each bird ended ('none': alive at the frame cap).")
      .def_prop_ro("frames_played", [](const FlappyResult& r) { return r.outcome.frames_played; },
                   "Frames the game lasted.")
      .def_prop_ro("bird_frames", [](const FlappyResult& r) { return r.outcome.bird_frames; },
                   "Sum over frames of the birds alive: the simulation work done.")
      .def_prop_ro("metrics",
                   [](const FlappyResult& r) {
                     nb::dict d;
                     for (const auto& kv : r.metrics) d[kv.first.c_str()] = kv.second;
                     return d;
                   },
                   "The generation's metrics as generations.csv has them: best_pipes, mean_pipes, frames\n"
                   "(the game's length) and bird_frames.")
      .def("__repr__", [](const FlappyResult& r) {
        return "FlappyResult(birds=" + std::to_string(r.outcome.fitness.size()) +
               ", frames_played=" + std::to_string(r.outcome.frames_played) + ")";
      });

  m.def(
      "evaluate",
      [](const ArrayLike& population, const MlpShape& shape, std::uint64_t seed, int generation, int max_frames,
         int threads, bool details) -> nb::object {
        FlappyResult r = evaluate(population, shape, seed, generation, max_frames, threads);
        if (details) return nb::cast(std::move(r));
        return nb::cast(vector_array(r.outcome.fitness));
      },
      "population"_a, "shape"_a, "seed"_a, "generation"_a, nb::kw_only(), "max_frames"_a = FlappyConfig{}.max_frames,
      "threads"_a = 1, "details"_a = false,
      nb::sig("def evaluate(population: numpy.typing.ArrayLike, shape: anv1._evolve.MlpShape, seed: int, "
              "generation: int, *, max_frames: int = 10000, threads: int = 1, details: bool = False) -> "
              "numpy.typing.NDArray[numpy.float64] | FlappyResult"),
      "Flies every row of `population` (N, P) as a policy of `shape` (3 inputs, 1 output) in one game of\n"
      "generation `generation` of a run with seed `seed`: the pipes the CLI flies then\n"
      "(derive_seed(seed, generation)), so a loop of ask(), evaluate(), tell() reproduces `anv1 flappy\n"
      "train --seed seed`. Returns the fitness (N,) float64, or with details=True a FlappyResult (per bird\n"
      "pipes, frames, deaths and the generation's metrics). A C-contiguous float32 population (what\n"
      "ask() returns) is read in place; the GIL is released while the birds fly; the numbers do not\n"
      "depend on `threads`.");

  m.def("pipe_seed", &FlappyTask::pipe_seed, "seed"_a, "generation"_a,
        "The pipe seed of generation `generation` of a run with seed `seed` (what evaluate flies).");

  m.def(
      "policy_shape",
      [](int hidden, bool recurrent, int history) {
        return naming_kwargs({{"MlpShape.sizes[1]", "hidden"},
                              {"MlpShape.memory.recurrent", "recurrent"},
                              {"MlpShape.memory.history", "history"}},
                             [&] { return flappy_policy_shape(hidden, MlpMemory{recurrent, history}); });
      },
      "hidden"_a, nb::kw_only(), "recurrent"_a = false, "history"_a = 0,
      "The Flappy policy: 3 inputs, `hidden` sigmoid units, one sigmoid output (flap at <= 0.5);\n"
      "recurrent / history give it memory within a game (`anv1 flappy train --policy/--history`), which\n"
      "evaluate() steps per bird from an empty state.");
  m.def(
      "anv1_config",
      [](int population, double mutation_magnitude, double init_scale, double resistance_floor) {
        return naming_kwargs(anv1_kwargs(), [&] {
          return to_dict(flappy_anv1_config(population, mutation_magnitude, init_scale, resistance_floor));
        });
      },
      "population"_a = 50, "mutation_magnitude"_a = kFlappyAnv1MutationMagnitude,
      "init_scale"_a = kFlappyAnv1InitScale, "resistance_floor"_a = 0.0,
      "Anv1Strategy's keyword arguments as `anv1 flappy train --algo anv1` sets them (the library's\n"
      "flappy_anv1_config): Royal Family 4 (fewer below population 5), U(+-init_scale) init, the paper's\n"
      "resistance schedule with `resistance_floor`.");
  m.def(
      "batchu_config",
      [](int population, const std::string& crossover) {
        const LayerSwapMode mode = parse_swap_mode(crossover, "crossover");
        return naming_kwargs(batchu_kwargs(), [&] { return to_dict(flappy_batchu_config(population, mode)); });
      },
      "population"_a = 50, "crossover"_a = "aliased",
      "BatchuStrategy's keyword arguments as `anv1 flappy train --algo batchu` sets them (the library's\n"
      "flappy_batchu_config): the original code as written, crossover 'aliased'.");
}
