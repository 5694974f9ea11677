#pragma once
// The strategies' configs as Python sees them: enum options as strings, and a config as the dict of the
// keyword arguments that build it (Anv1Strategy(shape, seed, **s.config) makes the same strategy).
// Shared by anv1._evolve (the strategies) and anv1._flappy (the CLI presets).
#include <nanobind/nanobind.h>

#include <cstddef>
#include <cstring>
#include <string>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/anv2_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
#include "arrays.hpp"
#include "errors.hpp"

namespace anv1::python {

namespace nb = nanobind;

// Each option's values, as the CLI spells them.
inline const char* mutation_kind_name(MutationKind k) { return k == MutationKind::Uniform ? "uniform" : "gaussian"; }
inline const char* init_kind_name(InitKind k) { return k == InitKind::Uniform ? "uniform" : "glorot_uniform"; }
inline const char* metric_name(ResistanceMetric m) { return m == ResistanceMetric::Winner ? "winner" : "mean"; }
inline const char* swap_mode_name(LayerSwapMode m) { return m == LayerSwapMode::Intended ? "intended" : "aliased"; }
inline const char* adaptation_name(MagnitudeAdaptation a) { return a == MagnitudeAdaptation::Off ? "off" : "one_fifth"; }

[[noreturn]] inline void bad_choice(const char* kwarg, const char* allowed, const std::string& got) {
  throw nb::value_error((std::string(kwarg) + " must be " + allowed + ", got '" + got + "'").c_str());
}
inline MutationKind parse_mutation_kind(const std::string& s, const char* kwarg) {
  if (s == "uniform") return MutationKind::Uniform;
  if (s == "gaussian") return MutationKind::Gaussian;
  bad_choice(kwarg, "'uniform' or 'gaussian'", s);
}
inline InitKind parse_init_kind(const std::string& s, const char* kwarg) {
  if (s == "uniform") return InitKind::Uniform;
  if (s == "glorot_uniform") return InitKind::GlorotUniform;
  bad_choice(kwarg, "'uniform' or 'glorot_uniform'", s);
}
inline ResistanceMetric parse_metric(const std::string& s, const char* kwarg) {
  if (s == "winner") return ResistanceMetric::Winner;
  if (s == "mean") return ResistanceMetric::Mean;
  bad_choice(kwarg, "'winner' or 'mean'", s);
}
inline MagnitudeAdaptation parse_adaptation(const std::string& s, const char* kwarg) {
  if (s == "off") return MagnitudeAdaptation::Off;
  if (s == "one_fifth") return MagnitudeAdaptation::OneFifth;
  bad_choice(kwarg, "'off' or 'one_fifth'", s);
}
inline LayerSwapMode parse_swap_mode(const std::string& s, const char* kwarg) {
  if (s == "intended") return LayerSwapMode::Intended;
  if (s == "aliased") return LayerSwapMode::Aliased;
  bad_choice(kwarg, "'intended' or 'aliased'", s);
}

/// Library field -> keyword argument, for naming_kwargs.
inline const KwargNames& anv1_kwargs() {
  static const KwargNames names = {{"Anv1Config.population", "population"},
                                   {"Anv1Config.royal_family", "royal_family"},
                                   {"Anv1Config.mutation_magnitude", "mutation_magnitude"},
                                   {"Anv1Config.resistance.start", "resistance_start"},
                                   {"Anv1Config.resistance.step", "resistance_step"},
                                   {"Anv1Config.resistance.floor", "resistance_floor"},
                                   {"Anv1Config.resistance.stagnation_low", "resistance_stagnation_low"},
                                   {"Anv1Config.resistance.stagnation_high", "resistance_stagnation_high"},
                                   {"Anv1Config.init.scale", "init_scale"},
                                   {"Anv1Config.magnitude.min", "magnitude_min"},
                                   {"Anv1Config.magnitude.max", "magnitude_max"},
                                   {"Anv1Config.magnitude.increase", "magnitude_increase"},
                                   {"Anv1Config.magnitude.target", "magnitude_target"},
                                   // MutationResistance checks its config first, under its own prefix
                                   {"ResistanceConfig.start", "resistance_start"},
                                   {"ResistanceConfig.step", "resistance_step"},
                                   {"ResistanceConfig.floor", "resistance_floor"},
                                   {"ResistanceConfig.stagnation_low", "resistance_stagnation_low"},
                                   {"ResistanceConfig.stagnation_high", "resistance_stagnation_high"}};
  return names;
}
/// Anv2Strategy's: ANv1's keyword arguments for `base` (the same names as Anv1Strategy's), the C++ field
/// names for the rest.
inline const KwargNames& anv2_kwargs() {
  static const KwargNames names = [] {
    KwargNames n = anv1_kwargs();
    for (const char* field :
         {"elite", "confidence", "change_drop", "change_noise", "stagnation_generations", "hyper_generations",
          "hyper_resistance", "hyper_magnitude", "random_immigrants", "elite_immigrants", "immigrant_share",
          "immigrant_resistance", "immigrant_magnitude", "probes", "random_probe_count", "memory_size"})
      n[std::string("Anv2Config.") + field] = field;
    return n;
  }();
  return names;
}
inline const KwargNames& batchu_kwargs() {
  static const KwargNames names = {{"BatchuConfig.population", "population"},
                                   {"BatchuConfig.mutation_probability", "mutation_probability"},
                                   {"BatchuConfig.mutation_magnitude", "mutation_magnitude"},
                                   {"BatchuConfig.swap_layer", "swap_layer"},
                                   {"BatchuConfig.init.scale", "init_scale"}};
  return names;
}

/// The keyword arguments of Anv1Strategy that make `c`.
inline nb::dict to_dict(const Anv1Config& c) {
  nb::dict d;
  d["population"] = c.population;
  d["royal_family"] = c.royal_family;
  d["mutation_magnitude"] = c.mutation_magnitude;
  d["mutation_kind"] = mutation_kind_name(c.mutation_kind);
  d["resistance_start"] = c.resistance.start;
  d["resistance_step"] = c.resistance.step;
  d["resistance_floor"] = c.resistance.floor;
  d["resistance_stagnation_low"] = c.resistance.stagnation_low;
  d["resistance_stagnation_high"] = c.resistance.stagnation_high;
  d["resistance_metric"] = metric_name(c.resistance.metric);
  d["init"] = init_kind_name(c.init.kind);
  d["init_scale"] = c.init.scale;
  d["magnitude_adaptation"] = adaptation_name(c.magnitude.adaptation);
  d["magnitude_min"] = c.magnitude.min;
  d["magnitude_max"] = c.magnitude.max;
  d["magnitude_increase"] = c.magnitude.increase;
  d["magnitude_target"] = c.magnitude.target;
  return d;
}

/// The keyword arguments of Anv2Strategy that make `c`: Anv1Strategy's for `c.base`, then ANv2's own;
/// `probes` as a (P, inputs) float32 array, row j = probe j (column j of `c.probes`).
inline nb::dict to_dict(const Anv2Config& c) {
  nb::dict d = to_dict(c.base);
  d["reevaluation"] = c.reevaluation;
  d["elite"] = c.elite;
  d["confidence"] = c.confidence;
  d["hypermutation"] = c.hypermutation;
  d["hyper_on_change"] = c.hyper_on_change;
  d["change_drop"] = c.change_drop;
  d["change_noise"] = c.change_noise;
  d["stagnation_generations"] = c.stagnation_generations;
  d["hyper_generations"] = c.hyper_generations;
  d["hyper_resistance"] = c.hyper_resistance;
  d["hyper_magnitude"] = c.hyper_magnitude;
  d["immigrants"] = c.immigrants;
  d["random_immigrants"] = c.random_immigrants;
  d["elite_immigrants"] = c.elite_immigrants;
  d["immigrant_share"] = c.immigrant_share;
  d["immigrant_resistance"] = c.immigrant_resistance;
  d["immigrant_magnitude"] = c.immigrant_magnitude;
  d["diversity"] = c.diversity;
  if (c.probes.size() == 0) {
    d["probes"] = nb::none();
  } else {
    float* p = nullptr;
    Array2<float> a = new_array2<float>(static_cast<std::size_t>(c.probes.cols()),
                                        static_cast<std::size_t>(c.probes.rows()), &p);
    // Column-major (inputs x P) is row-major (P x inputs): the same bytes.
    std::memcpy(p, c.probes.data(), sizeof(float) * static_cast<std::size_t>(c.probes.size()));
    d["probes"] = nb::cast(std::move(a));
  }
  d["random_probe_count"] = c.random_probe_count;
  d["memory"] = c.memory;
  d["memory_size"] = c.memory_size;
  return d;
}

/// The keyword arguments of BatchuStrategy that make `c`.
inline nb::dict to_dict(const BatchuConfig& c) {
  nb::dict d;
  d["population"] = c.population;
  d["mutation_probability"] = c.mutation_probability;
  d["mutation_magnitude"] = c.mutation_magnitude;
  d["swap_layer"] = c.swap_layer;
  d["crossover"] = swap_mode_name(c.swap_mode);
  d["init"] = init_kind_name(c.init.kind);
  d["init_scale"] = c.init.scale;
  return d;
}

}  // namespace anv1::python
