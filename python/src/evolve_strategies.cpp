// anv1.Anv1Strategy, anv1.Anv2Strategy and anv1.BatchuStrategy: the library's strategies with an ask/tell
// API on numpy.
#include <nanobind/nanobind.h>
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstddef>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/anv2_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
#include "anv1/evolve/loop.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "configs.hpp"
#include "errors.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace anv1::python {

namespace {

/// The best individual of one told generation.
struct Winner {
  Genome genome;
  double fitness = 0.0;
  int index = 0;       ///< its row in that generation's ask()
  int generation = 0;  ///< the generation it was told in
};

/// A strategy with what Python adds: its seed (for pickling) and the Winner of the last tell().
template <class S>
struct Handle {
  S strategy;
  std::uint64_t seed;
  std::optional<Winner> best;
};

using Anv1Handle = Handle<Anv1Strategy>;
using Anv2Handle = Handle<Anv2Strategy>;
using BatchuHandle = Handle<BatchuStrategy>;

Array2<float> population_copy(const Strategy& s) {
  const Population& p = s.ask();
  float* d = nullptr;
  Array2<float> out = new_array2<float>(static_cast<std::size_t>(p.cols()), static_cast<std::size_t>(p.rows()), &d);
  std::memcpy(d, p.data(), sizeof(float) * static_cast<std::size_t>(p.size()));  // column i of p = row i
  return out;
}

template <class H>
void tell(H& h, const ArrayLike& fitness_in) {
  InArray<double> a = as_array<double>(fitness_in, "fitness");
  require_ndim(a, 1, "fitness", "(N,)");
  std::vector<double> f(a.data(), a.data() + a.shape(0));
  const Population& pop = h.strategy.ask();
  if (std::string problem = fitness_problem(f, pop.cols()); !problem.empty())
    throw nb::value_error(("fitness: " + problem).c_str());
  Winner w;
  w.index = winner_index(f);
  w.fitness = f[static_cast<std::size_t>(w.index)];
  w.genome = pop.col(w.index);
  w.generation = h.strategy.generation();
  // Breeding keeps the GIL: another thread's ask() on this strategy must not see a half-bred population.
  h.strategy.tell(f);
  h.best = std::move(w);
}

template <class H>
void load_file(H& h, const std::filesystem::path& path) {
  const std::string st = read_strategy_state(path);
  h.strategy.restore(st, "'" + path.string() + "'");
  h.best.reset();
}

template <class H>
std::string repr(const H& h, const char* cls) {
  return std::string(cls) + "(" + h.strategy.shape().describe() + ", seed=" + std::to_string(h.seed) +
         ", population=" + std::to_string(h.strategy.population_size()) +
         ", generation=" + std::to_string(h.strategy.generation()) + ")";
}

// What both strategies offer, on top of their own constructors.
template <class H>
void bind_common(nb::class_<H>& c, const char* cls) {
  c.def("ask", [](const H& h) { return population_copy(h.strategy); },
        "The population to evaluate now: a fresh (N, P) float32 array, row i = individual i. A copy, so\n"
        "it stays valid (and unchanged) after tell(); float32 C-contiguous, so anv1.flappy.evaluate and\n"
        "Mlp read it without another copy.")
      .def("tell", &tell<H>, "fitness"_a,
           nb::sig("def tell(self, fitness: numpy.typing.ArrayLike) -> None"),
           "Takes one finite fitness per row of ask() (higher is better; any 1-D real array-like of length\n"
           "N) and breeds the next generation. Raises ValueError naming `fitness` for a wrong length or a\n"
           "NaN/inf value, leaving the strategy unchanged.")
      .def_prop_ro("best", [](const H& h) { return h.best; },
                   "The Winner of the last told generation (genome, fitness, index, generation), or None before\n"
                   "the first tell() and after restore()/load() (a strategy state holds no fitness).")
      .def_prop_ro("generation", [](const H& h) { return h.strategy.generation(); },
                   "Generations told so far (ask() returns generation `generation`).")
      .def_prop_ro("resistance", [](const H& h) { return h.strategy.mutation_resistance(); },
                   "Mutation resistance: the probability that a weight is NOT mutated in the offspring ask()\n"
                   "returns now (ANv1: the adaptive schedule; the baseline: 1 - mutation_probability).")
      .def_prop_ro("population_size", [](const H& h) { return h.strategy.population_size(); }, "N.")
      .def_prop_ro("num_params", [](const H& h) { return static_cast<long long>(h.strategy.shape().num_params()); },
                   "P, parameters per genome.")
      .def_prop_ro("shape", [](const H& h) { return h.strategy.shape(); }, "The genomes' MlpShape.")
      .def_prop_ro("seed", [](const H& h) { return h.seed; }, "The seed the strategy was made with.")
      .def_prop_ro("config", [](const H& h) { return to_dict(h.strategy.config()); },
                   "The settings as a dict of this class's keyword arguments: cls(shape, seed, **config)\n"
                   "makes the same strategy.")
      .def("state", [](const H& h) { const std::string s = h.strategy.state(); return nb::bytes(s.data(), s.size()); },
           "The whole state (population, RNG, schedule, generation) as the bytes of the ANV1STAT\n"
           "strategy-state container that checkpoints embed.")
      .def(
          "restore",
          [](H& h, nb::bytes b) {
            h.strategy.restore(std::string(b.c_str(), b.size()));
            h.best.reset();
          },
          "state"_a,
          "Restores a state() of a strategy of the same kind, shape and population size. Raises\n"
          "anv1.FormatError (a ValueError) otherwise, leaving the strategy unchanged.")
      .def("save", [](const H& h, const std::filesystem::path& p) { h.strategy.save(p); }, "path"_a,
           "Writes state() to `path` atomically: a file `anv1 flappy train --init-state` starts a CLI run\n"
           "from. Raises OSError when it cannot be written.")
      .def("load", &load_file<H>, "path"_a,
           "Restores the state in `path`: a file save() wrote, or a run folder's checkpoint.bin. Raises\n"
           "OSError (file missing or unreadable) or anv1.FormatError (a ValueError: not such a file, damaged,\n"
           "or for another strategy, shape or population size), both naming the file; the strategy is then\n"
           "unchanged.")
      .def("__copy__", [](const H& h) { return H(h); })
      .def("__deepcopy__", [](const H& h, nb::handle) { return H(h); }, "memo"_a)
      .def("__getstate__",
           [](const H& h) {
             const std::string s = h.strategy.state();
             nb::object best = nb::none();
             if (h.best)
               best = nb::make_tuple(copy_array1(h.best->genome.data(), static_cast<std::size_t>(h.best->genome.size())),
                                     h.best->fitness, h.best->index, h.best->generation);
             return nb::make_tuple(h.strategy.shape(), h.seed, to_dict(h.strategy.config()), nb::bytes(s.data(), s.size()),
                                   best);
           })
      .def("__setstate__",
           [](H& self, nb::tuple t) {
             // Built as the constructor builds it (the same checks), then the state on top.
             nb::object cls = nb::borrow(nb::type<H>());
             nb::object fresh = cls(t[0], t[1], **nb::borrow<nb::dict>(t[2]));
             H& built = nb::cast<H&>(fresh);
             nb::bytes b = nb::borrow<nb::bytes>(t[3]);
             built.strategy.restore(std::string(b.c_str(), b.size()));
             if (!t[4].is_none()) {
               nb::tuple w = nb::borrow<nb::tuple>(t[4]);
               InArray<float> g = nb::cast<InArray<float>>(w[0]);
               // The pickled best genome is the user's bytes too: one of another length is refused.
               const MlpShape& shape = built.strategy.shape();
               if (static_cast<Eigen::Index>(g.shape(0)) != shape.num_params())
                 throw nb::value_error(("the pickled best genome has " + std::to_string(g.shape(0)) + " parameters; a " +
                                        shape.describe() + " needs " + std::to_string(shape.num_params()))
                                           .c_str());
               built.best = Winner{Eigen::Map<const Genome>(g.data(), static_cast<Eigen::Index>(g.shape(0))),
                                   nb::cast<double>(w[1]), nb::cast<int>(w[2]), nb::cast<int>(w[3])};
             }
             // Only what passed every check becomes `self`.
             new (&self) H(built);
           })
      .def("__repr__", [cls](const H& h) { return repr(h, cls); });
}

// Anv1Strategy's keyword arguments, which Anv2Strategy takes too (for its `base`): the config they make,
// their annotations with the library's defaults (passed to `f` as a pack), and their help.
Anv1Config anv1_config(int population, int royal_family, double mutation_magnitude, const std::string& mutation_kind,
                       double resistance_start, double resistance_step, double resistance_floor,
                       double resistance_stagnation_low, double resistance_stagnation_high,
                       const std::string& resistance_metric, const std::string& init, double init_scale,
                       const std::string& magnitude_adaptation, double magnitude_min, double magnitude_max,
                       double magnitude_increase, double magnitude_target) {
  Anv1Config c;
  c.population = population;
  c.royal_family = royal_family;
  c.mutation_magnitude = mutation_magnitude;
  c.mutation_kind = parse_mutation_kind(mutation_kind, "mutation_kind");
  c.resistance.start = resistance_start;
  c.resistance.step = resistance_step;
  c.resistance.floor = resistance_floor;
  c.resistance.stagnation_low = resistance_stagnation_low;
  c.resistance.stagnation_high = resistance_stagnation_high;
  c.resistance.metric = parse_metric(resistance_metric, "resistance_metric");
  c.init = InitConfig{parse_init_kind(init, "init"), init_scale};
  c.magnitude.adaptation = parse_adaptation(magnitude_adaptation, "magnitude_adaptation");
  c.magnitude.min = magnitude_min;
  c.magnitude.max = magnitude_max;
  c.magnitude.increase = magnitude_increase;
  c.magnitude.target = magnitude_target;
  return c;
}

template <class F>
void with_anv1_args(F&& f) {
  const Anv1Config a;  // the library's defaults are the keyword arguments' defaults
  f("population"_a = a.population, "royal_family"_a = a.royal_family, "mutation_magnitude"_a = a.mutation_magnitude,
    "mutation_kind"_a = mutation_kind_name(a.mutation_kind), "resistance_start"_a = a.resistance.start,
    "resistance_step"_a = a.resistance.step, "resistance_floor"_a = a.resistance.floor,
    "resistance_stagnation_low"_a = a.resistance.stagnation_low,
    "resistance_stagnation_high"_a = a.resistance.stagnation_high,
    "resistance_metric"_a = metric_name(a.resistance.metric), "init"_a = init_kind_name(a.init.kind),
    "init_scale"_a = a.init.scale, "magnitude_adaptation"_a = adaptation_name(a.magnitude.adaptation),
    "magnitude_min"_a = a.magnitude.min, "magnitude_max"_a = a.magnitude.max,
    "magnitude_increase"_a = a.magnitude.increase, "magnitude_target"_a = a.magnitude.target);
}

const char* const anv1_args_help =
    "population: N (2..1000000); royal_family: mutated Winner clones (0..N-1).\n"
    "mutation_magnitude: perturbation size m; mutation_kind: 'uniform' adds U(-m, m), 'gaussian' N(0, m^2).\n"
    "resistance_*: the adaptive mutation resistance (the probability that a weight is not mutated):\n"
    "  start (initial and reset value), step (drop per stagnant generation), floor (lowest value),\n"
    "  stagnation_low/high (a relative change of the metric in [low, high] is stagnation), metric\n"
    "  ('winner': the Winner's fitness, as the paper; 'mean': the generation's mean).\n"
    "init: 'uniform' draws every parameter from U(-init_scale, init_scale); 'glorot_uniform' as Keras.\n"
    "magnitude_*: the adaptive mutation magnitude (not the paper's; the CLI's --adaptive-magnitude):\n"
    "  adaptation ('off': the constant mutation_magnitude; 'one_fifth': Rechenberg's 1/5th success rule,\n"
    "  a generation whose Winner is an offspring, not the kept Winner, multiplies m by `increase`, any\n"
    "  other by increase^(-target/(1-target))), min and max (the bounds, which must hold\n"
    "  mutation_magnitude when it adapts), increase (> 1, default exp(1/3)), target (the success rate\n"
    "  at which m is steady, default 1/5).\n";

/// Anv2Config.probes from the keyword argument: None (empty: the strategy draws them) or (P, inputs), row j
/// probe j, which is column j of the (inputs x P) matrix: the same bytes.
Eigen::MatrixXf probes_from(const std::optional<ArrayLike>& probes, const MlpShape& shape) {
  if (!probes || probes->obj.is_none()) return {};
  InArray<float> a = as_array<float>(*probes, "probes");
  require_ndim(a, 2, "probes", "(P, inputs), one row per probe input");
  require_dim(a, 1, static_cast<std::size_t>(shape.inputs()), "probes", "net inputs");
  if (a.shape(0) == 0)
    throw nb::value_error(("probes must hold at least one probe input (a row), got shape " + shape_text(a) +
                           "; None draws random ones")
                              .c_str());
  Eigen::MatrixXf m(static_cast<Eigen::Index>(a.shape(1)), static_cast<Eigen::Index>(a.shape(0)));
  std::memcpy(m.data(), a.data(), sizeof(float) * static_cast<std::size_t>(m.size()));
  return m;
}

const char* event_name(Anv2Event e) {
  switch (e) {
    case Anv2Event::Change: return "change";
    case Anv2Event::Stagnation: return "stagnation";
    case Anv2Event::None: break;
  }
  return "none";
}

}  // namespace

void bind_strategies(nb::module_& m) {
  nb::class_<Winner>(m, "Winner", "The best individual of one told generation.")
      .def_prop_ro("genome",
                   [](const Winner& w) { return copy_array1(w.genome.data(), static_cast<std::size_t>(w.genome.size())); },
                   nb::rv_policy::move, "Its genome, (P,) float32 (a copy).")
      .def_ro("fitness", &Winner::fitness, "Its fitness.")
      .def_ro("index", &Winner::index, "Its row in that generation's ask() (ties: the lowest).")
      .def_ro("generation", &Winner::generation, "The generation it was told in (0-based).")
      .def("__repr__", [](const Winner& w) {
        return "Winner(fitness=" + format_number(w.fitness) + ", index=" + std::to_string(w.index) +
               ", generation=" + std::to_string(w.generation) + ")";
      });

  nb::class_<Anv1Handle> anv1(m, "Anv1Strategy",
                              "ANv1 (Aly & Dugan): the Winner kept, a Royal Family of mutated Winner clones, every\n"
                              "other slot a checkered crossover of the Winner with the next best, then mutated, with\n"
                              "adaptive mutation resistance.\n\n"
                              "    s = anv1.Anv1Strategy(anv1.MlpShape([3, 50, 1]), seed=1)\n"
                              "    for _ in range(75):\n"
                              "        pop = s.ask()          # (N, P) float32\n"
                              "        s.tell(my_fitness(pop))  # (N,), higher is better\n"
                              "\nThe same seed and settings give the same numbers as the C++ library and the CLI.");
  with_anv1_args([&](auto... base) {
    anv1.def(
        "__init__",
        [](Anv1Handle* self, const MlpShape& shape, std::uint64_t seed, int population, int royal_family,
           double mutation_magnitude, const std::string& mutation_kind, double resistance_start,
           double resistance_step, double resistance_floor, double resistance_stagnation_low,
           double resistance_stagnation_high, const std::string& resistance_metric, const std::string& init,
           double init_scale, const std::string& magnitude_adaptation, double magnitude_min, double magnitude_max,
           double magnitude_increase, double magnitude_target) {
          naming_kwargs(anv1_kwargs(), [&] {
            const Anv1Config c = anv1_config(population, royal_family, mutation_magnitude, mutation_kind,
                                             resistance_start, resistance_step, resistance_floor,
                                             resistance_stagnation_low, resistance_stagnation_high, resistance_metric,
                                             init, init_scale, magnitude_adaptation, magnitude_min, magnitude_max,
                                             magnitude_increase, magnitude_target);
            new (self) Anv1Handle{Anv1Strategy(c, shape, seed), seed, std::nullopt};
          });
        },
        "shape"_a, "seed"_a, nb::kw_only(), base...,
        (std::string("shape: the genomes' MlpShape; seed: the run's seed (the CLI's --seed).\n") + anv1_args_help +
         "A value out of range raises ValueError naming the keyword argument.")
            .c_str());
  });
  bind_common(anv1, "Anv1Strategy");
  anv1.def_prop_ro("magnitude", [](const Anv1Handle& h) { return h.strategy.mutation_magnitude(); },
                   "Mutation magnitude m that bred the offspring ask() now returns (mutation_magnitude unless\n"
                   "magnitude_adaptation adapts it).");

  const Anv2Config v;  // ANv2's defaults likewise
  nb::class_<Anv2Handle> anv2(
      m, "Anv2Strategy",
      "ANv2: ANv1's operators (Royal Family, checkered crossover, adaptive mutation resistance) in a\n"
      "strategy that keeps searching after it converges and judges its Winner on more than one episode.\n"
      "Five mechanisms, each with a switch: re-evaluation (the `elite` best pass on unchanged and are\n"
      "measured again; the Winner has the best lower confidence bound of its mean), change and stagnation\n"
      "detection with hypermutation, immigrants (random genomes and large-step Winner mutants),\n"
      "behavioural diversity among the elites (their actions on probe inputs), and a memory of past\n"
      "worlds' Winners, tried again after a change.\n\n"
      "    s = anv1.Anv2Strategy(anv1.MlpShape([3, 50, 1]), seed=1)\n"
      "    for _ in range(75):\n"
      "        pop = s.ask()          # (N, P) float32; rows 0..elite-1 the elites, row 0 the Winner\n"
      "        s.tell(my_fitness(pop))  # (N,), higher is better; noisy is fine\n"
      "        if s.last_event != 'none': print(s.generation, s.last_event)\n"
      "\nThe same seed and settings give the same numbers as the C++ library (anv1::Anv2Strategy).");
  with_anv1_args([&](auto... base) {
    anv2.def(
        "__init__",
        [](Anv2Handle* self, const MlpShape& shape, std::uint64_t seed, int population, int royal_family,
           double mutation_magnitude, const std::string& mutation_kind, double resistance_start,
           double resistance_step, double resistance_floor, double resistance_stagnation_low,
           double resistance_stagnation_high, const std::string& resistance_metric, const std::string& init,
           double init_scale, const std::string& magnitude_adaptation, double magnitude_min, double magnitude_max,
           double magnitude_increase, double magnitude_target, bool reevaluation, int elite, double confidence,
           bool hypermutation, bool hyper_on_change, double change_drop, double change_noise,
           int stagnation_generations, int hyper_generations, double hyper_resistance, double hyper_magnitude, bool immigrants,
           int random_immigrants, int elite_immigrants, double immigrant_share, double immigrant_resistance,
           double immigrant_magnitude, bool diversity, const std::optional<ArrayLike>& probes,
           int random_probe_count, bool memory, int memory_size) {
          Anv2Config c;
          c.probes = probes_from(probes, shape);
          naming_kwargs(anv2_kwargs(), [&] {
            c.base = anv1_config(population, royal_family, mutation_magnitude, mutation_kind, resistance_start,
                                 resistance_step, resistance_floor, resistance_stagnation_low,
                                 resistance_stagnation_high, resistance_metric, init, init_scale,
                                 magnitude_adaptation, magnitude_min, magnitude_max, magnitude_increase,
                                 magnitude_target);
            c.reevaluation = reevaluation;
            c.elite = elite;
            c.confidence = confidence;
            c.hypermutation = hypermutation;
            c.hyper_on_change = hyper_on_change;
            c.change_drop = change_drop;
            c.change_noise = change_noise;
            c.stagnation_generations = stagnation_generations;
            c.hyper_generations = hyper_generations;
            c.hyper_resistance = hyper_resistance;
            c.hyper_magnitude = hyper_magnitude;
            c.immigrants = immigrants;
            c.random_immigrants = random_immigrants;
            c.elite_immigrants = elite_immigrants;
            c.immigrant_share = immigrant_share;
            c.immigrant_resistance = immigrant_resistance;
            c.immigrant_magnitude = immigrant_magnitude;
            c.diversity = diversity;
            c.random_probe_count = random_probe_count;
            c.memory = memory;
            c.memory_size = memory_size;
            new (self) Anv2Handle{Anv2Strategy(std::move(c), shape, seed), seed, std::nullopt};
          });
        },
        "shape"_a, "seed"_a, nb::kw_only(), base..., "reevaluation"_a = v.reevaluation, "elite"_a = v.elite,
        "confidence"_a = v.confidence, "hypermutation"_a = v.hypermutation,
        "hyper_on_change"_a = v.hyper_on_change, "change_drop"_a = v.change_drop,
        "change_noise"_a = v.change_noise, "stagnation_generations"_a = v.stagnation_generations,
        "hyper_generations"_a = v.hyper_generations, "hyper_resistance"_a = v.hyper_resistance,
        "hyper_magnitude"_a = v.hyper_magnitude, "immigrants"_a = v.immigrants,
        "random_immigrants"_a = v.random_immigrants, "elite_immigrants"_a = v.elite_immigrants,
        "immigrant_share"_a = v.immigrant_share, "immigrant_resistance"_a = v.immigrant_resistance,
        "immigrant_magnitude"_a = v.immigrant_magnitude, "diversity"_a = v.diversity, "probes"_a = nb::none(),
        "random_probe_count"_a = v.random_probe_count, "memory"_a = v.memory, "memory_size"_a = v.memory_size,
        (std::string("shape: the genomes' MlpShape; seed: the run's seed.\n"
                     "ANv1's keyword arguments, as Anv1Strategy (the same names and defaults):\n") +
         anv1_args_help +
         "ANv2's (anv1::Anv2Config's fields, by the same names):\n"
         "reevaluation: keep the elites and rank them on the mean of all their measurements (off: on this\n"
         "  generation's score alone); elite: individuals kept unchanged (>= 1, at most N-1); confidence: the Winner has\n"
         "  the highest mean - confidence * noise / sqrt(measurements) (>= 0).\n"
         "hypermutation: the crossovers' mutation jumps after stagnation (and with hyper_on_change after a\n"
         "  change, not by default: measured slower there); change_drop ([0, 1]) and change_noise (>= 0): a\n"
         "  change is a drop of the elites' re-measured fitness by more than change_drop of their level and\n"
         "  more than change_noise standard errors of the noise; stagnation_generations: generations without\n"
         "  a better Winner that are stagnation (0: never); hyper_generations: how long the response lasts,\n"
         "  with resistance min(resistance, hyper_resistance) and magnitude x hyper_magnitude (> 0).\n"
         "immigrants: random_immigrants random genomes and elite_immigrants Winner mutants (resistance\n"
         "  immigrant_resistance, magnitude x immigrant_magnitude) every generation, and immigrant_share\n"
         "  ([0, 1]) of the crossover slots after a change or stagnation.\n"
         "diversity: elites that act alike on every probe are skipped; probes: None (random_probe_count\n"
         "  inputs ~ U(-1, 1) drawn from the seed) or a (P, inputs) array-like, one probe input per row.\n"
         "memory: store the old world's Winner on a change (up to memory_size, >= 1) and try the stored\n"
         "  ones again after the next.\n"
         "A value out of range raises ValueError naming the keyword argument.")
            .c_str());
  });
  bind_common(anv2, "Anv2Strategy");
  anv2.def_prop_ro("magnitude", [](const Anv2Handle& h) { return h.strategy.mutation_magnitude(); },
                   "Mutation magnitude m that bred the Royal Family and crossovers ask() now returns (with\n"
                   "hypermutation's factor while it lasts).")
      .def_prop_ro("noise", [](const Anv2Handle& h) { return h.strategy.noise(); },
                   "The pooled standard deviation of the elites' repeated measurements (0 until one was\n"
                   "measured twice; on a deterministic task it stays 0).")
      .def_prop_ro("changes", [](const Anv2Handle& h) { return h.strategy.changes(); }, "Changes detected so far.")
      .def_prop_ro("stagnations", [](const Anv2Handle& h) { return h.strategy.stagnations(); },
                   "Stagnations detected so far.")
      .def_prop_ro("hyper_left", [](const Anv2Handle& h) { return h.strategy.hyper_left(); },
                   "Generations of hypermutation left, counting the one ask() now returns (0: none).")
      .def_prop_ro("last_event", [](const Anv2Handle& h) { return std::string(event_name(h.strategy.last_event())); },
                   "What the last tell() detected: 'none', 'change' or 'stagnation'.")
      .def_prop_ro(
          "elites",
          [](const Anv2Handle& h) {
            std::vector<std::pair<std::uint64_t, double>> out;
            for (const EliteRecord& e : h.strategy.elites()) out.emplace_back(e.count, e.mean);
            return out;
          },
          "The measurements of the elites in rows 0..len(elites)-1 of ask(), row 0 first: a list of\n"
          "(count, mean) tuples, the times each was measured and the mean of those fitnesses. Empty before\n"
          "the first tell().")
      .def_prop_ro(
          "memory",
          [](const Anv2Handle& h) {
            const std::vector<Genome>& mem = h.strategy.memory();
            const std::size_t p = static_cast<std::size_t>(h.strategy.shape().num_params());
            float* d = nullptr;
            Array2<float> out = new_array2<float>(mem.size(), p, &d);
            for (std::size_t i = 0; i < mem.size(); ++i) std::memcpy(d + i * p, mem[i].data(), sizeof(float) * p);
            return out;
          },
          nb::rv_policy::move,
          "The stored Winners of past worlds, oldest first: a fresh (M, P) float32 array, row i = genome i\n"
          "(M = 0 until a change is detected). Not the `memory` keyword argument (config['memory']), which\n"
          "switches the mechanism.");

  const BatchuConfig b;
  nb::class_<BatchuHandle> batchu(m, "BatchuStrategy",
                                  "The Batchu 2017 Flappy Bird GA (the paper's baseline): N/2 roulette-drawn pairs, a\n"
                                  "layer-swap crossover, per-row mutation, no elitism.");
  batchu.def(
      "__init__",
      [](BatchuHandle* self, const MlpShape& shape, std::uint64_t seed, int population, double mutation_probability,
         double mutation_magnitude, int swap_layer, const std::string& crossover, const std::string& init,
         double init_scale) {
        BatchuConfig c;
        c.population = population;
        c.mutation_probability = mutation_probability;
        c.mutation_magnitude = mutation_magnitude;
        c.swap_layer = swap_layer;
        c.swap_mode = parse_swap_mode(crossover, "crossover");
        c.init = InitConfig{parse_init_kind(init, "init"), init_scale};
        naming_kwargs(batchu_kwargs(),
                      [&] { new (self) BatchuHandle{BatchuStrategy(c, shape, seed), seed, std::nullopt}; });
      },
      "shape"_a, "seed"_a, nb::kw_only(), "population"_a = b.population,
      "mutation_probability"_a = b.mutation_probability, "mutation_magnitude"_a = b.mutation_magnitude,
      "swap_layer"_a = b.swap_layer, "crossover"_a = swap_mode_name(b.swap_mode), "init"_a = init_kind_name(b.init.kind),
      "init_scale"_a = b.init.scale,
      "shape: the genomes' MlpShape; seed: the run's seed.\n"
      "population: N; mutation_probability: per site (a row of a weight matrix, a bias); mutation_magnitude:\n"
      "one U(-m, m) added to a whole site; swap_layer: the weight matrix crossover exchanges;\n"
      "crossover: 'intended' (both children swap) or 'aliased' (the original code as written: the second\n"
      "child is the second parent, sharing the swapped matrix); init: 'glorot_uniform' (Keras' default)\n"
      "or 'uniform' U(-init_scale, init_scale). A value out of range raises ValueError naming it.");
  bind_common(batchu, "BatchuStrategy");
}

}  // namespace anv1::python
