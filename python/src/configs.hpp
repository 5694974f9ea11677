#pragma once
// The strategies' configs as Python sees them: enum options as strings, and a config as the dict of the
// keyword arguments that build it (Anv1Strategy(shape, seed, **s.config) makes the same strategy).
// Shared by anv1._evolve (the strategies) and anv1._flappy (the CLI presets).
#include <nanobind/nanobind.h>

#include <string>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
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
