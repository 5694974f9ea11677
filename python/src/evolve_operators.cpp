// anv1.Rng and the genetic operators, for people who build their own GA on numpy.
//
// Convention: an operator never changes its inputs. It returns new float32 arrays; the Rng it is given
// advances, so the same seed gives the same numbers as the C++ functions called in the same order.
#include <nanobind/nanobind.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/batchu_strategy.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/evolve/strategy.hpp"
#include "arrays.hpp"
#include "bindings.hpp"
#include "configs.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace anv1::python {

namespace {

// A 1-D genome argument, copied into a Genome the operator may change (the caller's array stays as is).
Genome genome_copy(const ArrayLike& x, const char* name) {
  InArray<float> a = as_array<float>(x, name);
  require_ndim(a, 1, name, "(P,)");
  return Eigen::Map<const Genome>(a.data(), static_cast<Eigen::Index>(a.shape(0)));
}

Genome shaped_genome_copy(const MlpShape& s, const ArrayLike& x, const char* name) {
  Genome g = genome_copy(x, name);
  if (g.size() != s.num_params())
    throw nb::value_error((std::string(name) + " has " + std::to_string(g.size()) + " parameters, shape " +
                           s.describe() + " needs " + std::to_string(s.num_params()))
                              .c_str());
  return g;
}

Array1<float> to_numpy(const Genome& g) { return copy_array1(g.data(), static_cast<std::size_t>(g.size())); }

// A fitness argument: a non-empty 1-D vector of finite values.
std::vector<double> fitness_arg(const ArrayLike& x) {
  InArray<double> a = as_array<double>(x, "fitness");
  require_ndim(a, 1, "fitness", "(N,)");
  std::vector<double> f(a.data(), a.data() + a.shape(0));
  if (f.empty()) throw nb::value_error("fitness must not be empty");
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!std::isfinite(f[i]))
      throw nb::value_error(("fitness: the fitness of individual " + std::to_string(i) + " is not finite").c_str());
  return f;
}

InitConfig init_arg(const std::string& init, double scale) {
  InitConfig c{parse_init_kind(init, "init"), scale};
  naming_kwargs({{"InitConfig.scale", "scale"}}, [&] { c.validate(); });
  return c;
}

}  // namespace

void bind_operators(nb::module_& m) {
  nb::class_<Rng>(m, "Rng",
                  "The library's random numbers (xoshiro256**, seeded through SplitMix64): the same stream on\n"
                  "every platform, so an operator given Rng(seed) draws what the C++ draws for that seed.")
      .def(nb::init<std::uint64_t>(), "seed"_a = 0)
      .def("next", &Rng::next, "The next raw 64-bit value.")
      .def("uniform", nb::overload_cast<double, double>(&Rng::uniform), "lo"_a = 0.0, "hi"_a = 1.0,
           "A uniform double in [lo, hi).")
      .def("below",
           [](Rng& r, std::uint64_t n) {
             if (n == 0) throw nb::value_error("n must be >= 1, got 0");
             return r.below(n);
           },
           "n"_a, "A uniform integer in [0, n), unbiased.")
      .def("normal", &Rng::normal, "A standard normal draw (Box-Muller).")
      .def("bernoulli", &Rng::bernoulli, "p"_a, "True with probability p.")
      .def_prop_rw(
          "state",
          [](const Rng& r) {
            return nb::make_tuple(r.state()[0], r.state()[1], r.state()[2], r.state()[3]);
          },
          [](Rng& r, const std::tuple<std::uint64_t, std::uint64_t, std::uint64_t, std::uint64_t>& t) {
            const std::uint64_t s[4] = {std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t)};
            r.set_state(s);
          },
          "The four 64-bit words of the generator's state.")
      .def("__copy__", [](const Rng& r) { return Rng(r); })
      .def("__deepcopy__", [](const Rng& r, nb::handle) { return Rng(r); }, "memo"_a)
      .def("__getstate__",
           [](const Rng& r) { return std::make_tuple(r.state()[0], r.state()[1], r.state()[2], r.state()[3]); })
      .def("__setstate__",
           [](Rng& self, const std::tuple<std::uint64_t, std::uint64_t, std::uint64_t, std::uint64_t>& t) {
             new (&self) Rng(0);
             const std::uint64_t s[4] = {std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t)};
             self.set_state(s);
           })
      .def("__repr__", [](const Rng& r) { return "Rng(state=" + std::to_string(r.state()[0]) + "...)"; });

  m.def(
      "derive_seed",
      [](std::uint64_t seed, const std::vector<std::uint64_t>& p) {
        // The library's function takes its path as an initializer list: one call per length.
        switch (p.size()) {
          case 0: return derive_seed(seed, {});
          case 1: return derive_seed(seed, {p[0]});
          case 2: return derive_seed(seed, {p[0], p[1]});
          case 3: return derive_seed(seed, {p[0], p[1], p[2]});
          case 4: return derive_seed(seed, {p[0], p[1], p[2], p[3]});
          default: throw nb::value_error(("path must hold at most 4 indices, got " + std::to_string(p.size())).c_str());
        }
      },
      "seed"_a, "path"_a = std::vector<std::uint64_t>{},
      "The library's seed derivation: a seed from a parent seed and a path of indices (a strategy's Rng is\n"
      "Rng(derive_seed(seed, [0x5eed])), generation g's pipes derive_seed(seed, [g])).");

  m.def(
      "checkered_crossover",
      [](const ArrayLike& a_in, const ArrayLike& b_in) {
        const Genome a = genome_copy(a_in, "a"), b = genome_copy(b_in, "b");
        if (a.size() != b.size())
          throw nb::value_error(("a and b differ in length (" + std::to_string(a.size()) + " vs " +
                                 std::to_string(b.size()) + ")")
                                    .c_str());
        auto kids = checkered_crossover(a, b);
        return std::make_pair(to_numpy(kids.first), to_numpy(kids.second));
      },
      "a"_a, "b"_a,
      nb::sig("def checkered_crossover(a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike) -> "
              "tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]"),
      "ANv1's crossover over the flat genome: child 1 = a[0], b[1], a[2], b[3], ...; child 2 starts\n"
      "with b: b[0], a[1], b[2], ... Returns two new float32 arrays; a and b are not changed.");

  m.def(
      "layer_swap_crossover",
      [](const MlpShape& s, const ArrayLike& a_in, const ArrayLike& b_in, int layer, const std::string& mode) {
        const Genome a = shaped_genome_copy(s, a_in, "a"), b = shaped_genome_copy(s, b_in, "b");
        const LayerSwapMode md = parse_swap_mode(mode, "mode");
        if (layer < 0 || layer >= s.num_layers())
          throw nb::value_error(("layer must be in 0.." + std::to_string(s.num_layers() - 1) + ", got " +
                                 std::to_string(layer))
                                    .c_str());
        auto kids = layer_swap_crossover(s, a, b, layer, md);
        return std::make_pair(to_numpy(kids.first), to_numpy(kids.second));
      },
      "shape"_a, "a"_a, "b"_a, "layer"_a = 0, "mode"_a = "intended",
      nb::sig("def layer_swap_crossover(shape: MlpShape, a: numpy.typing.ArrayLike, b: numpy.typing.ArrayLike, "
              "layer: int = 0, mode: str = 'intended') -> "
              "tuple[numpy.typing.NDArray[numpy.float32], numpy.typing.NDArray[numpy.float32]]"),
      "The baseline's crossover: the children exchange the whole weight matrix W_layer (biases stay).\n"
      "mode='intended': child 1 = a with b's W_layer, child 2 = b with a's W_layer. mode='aliased' (the\n"
      "original code as written): child 2 is an unchanged copy of b. Returns new arrays.");

  m.def(
      "mutate",
      [](const ArrayLike& g_in, double probability, double magnitude, Rng& rng, const std::string& kind) {
        Genome g = genome_copy(g_in, "genome");
        const MutationKind k = parse_mutation_kind(kind, "kind");
        if (!(probability >= 0.0 && probability <= 1.0))
          throw nb::value_error(("probability must be in [0, 1], got " + format_number(probability)).c_str());
        if (!(magnitude >= 0.0) || !std::isfinite(magnitude))
          throw nb::value_error(("magnitude must be finite and >= 0, got " + format_number(magnitude)).c_str());
        mutate(g, probability, magnitude, rng, k);
        return to_numpy(g);
      },
      "genome"_a, "probability"_a, "magnitude"_a, "rng"_a, "kind"_a = "uniform",
      nb::sig("def mutate(genome: numpy.typing.ArrayLike, probability: float, magnitude: float, rng: Rng, "
              "kind: str = 'uniform') -> numpy.typing.NDArray[numpy.float32]"),
      "ANv1's mutation: each parameter, independently with `probability`, gets U(-magnitude, magnitude)\n"
      "(kind='uniform') or N(0, magnitude^2) (kind='gaussian'). Returns a new array; `genome` is not\n"
      "changed; `rng` advances.");

  m.def(
      "mutate_rows",
      [](const MlpShape& s, const ArrayLike& g_in, double probability, double magnitude, Rng& rng) {
        Genome g = shaped_genome_copy(s, g_in, "genome");
        if (!(probability >= 0.0 && probability <= 1.0))
          throw nb::value_error(("probability must be in [0, 1], got " + format_number(probability)).c_str());
        if (!(magnitude >= 0.0) || !std::isfinite(magnitude))
          throw nb::value_error(("magnitude must be finite and >= 0, got " + format_number(magnitude)).c_str());
        mutate_rows(s, g, probability, magnitude, rng);
        return to_numpy(g);
      },
      "shape"_a, "genome"_a, "probability"_a, "magnitude"_a, "rng"_a,
      nb::sig("def mutate_rows(shape: MlpShape, genome: numpy.typing.ArrayLike, probability: float, "
              "magnitude: float, rng: Rng) -> numpy.typing.NDArray[numpy.float32]"),
      "The baseline's mutation: per site (the weights leaving one input of a layer, or one bias), with\n"
      "`probability` ONE value from U(-magnitude, magnitude) is added to the whole site. Sites are visited\n"
      "layer by layer, W_l's rows in input order then b_l. Returns a new array; `rng` advances.");

  m.def(
      "random_genome",
      [](const MlpShape& s, Rng& rng, const std::string& init, double scale) {
        return to_numpy(random_genome(s, init_arg(init, scale), rng));
      },
      "shape"_a, "rng"_a, "init"_a = "uniform", "scale"_a = 1.0,
      nb::sig("def random_genome(shape: MlpShape, rng: Rng, init: str = 'uniform', scale: float = 1.0) -> "
              "numpy.typing.NDArray[numpy.float32]"),
      "One genome (P,): init='uniform' draws every parameter from U(-scale, scale); 'glorot_uniform'\n"
      "(Keras' Dense default) draws W_l from U(+-sqrt(6 / (in + out))) with zero biases.");

  m.def(
      "random_population",
      [](const MlpShape& s, int n, Rng& rng, const std::string& init, double scale) {
        if (n < 1) throw nb::value_error(("n must be >= 1, got " + std::to_string(n)).c_str());
        const Population p = random_population(s, n, init_arg(init, scale), rng);
        float* d = nullptr;
        Array2<float> out = new_array2<float>(static_cast<std::size_t>(n), static_cast<std::size_t>(p.rows()), &d);
        std::memcpy(d, p.data(), sizeof(float) * static_cast<std::size_t>(p.size()));  // column i = row i
        return out;
      },
      "shape"_a, "n"_a, "rng"_a, "init"_a = "uniform", "scale"_a = 1.0,
      "n genomes as an (n, P) float32 array, one row per individual, drawn as random_genome in row order.");

  m.def(
      "roulette_select", [](const ArrayLike& f, Rng& rng) { return roulette_select(fitness_arg(f), rng); },
      "fitness"_a, "rng"_a,
      nb::sig("def roulette_select(fitness: numpy.typing.ArrayLike, rng: Rng) -> int"),
      "Fitness-proportional draw of an index (the baseline's selection). Negative values are shifted so\n"
      "that the lowest is 0; all equal gives a uniform draw.");

  m.def(
      "winner_index", [](const ArrayLike& f) { return winner_index(fitness_arg(f)); }, "fitness"_a,
      nb::sig("def winner_index(fitness: numpy.typing.ArrayLike) -> int"),
      "Index of the highest fitness; ties go to the lowest index (ANv1's Winner).");
}

}  // namespace anv1::python
