#pragma once
/// \file The flags every command that runs ANv2 has, written once: --anv2-without (mechanisms switched
/// off, for ablations), --anv2-elite, --anv2-immigrants, --anv2-change-immigrants and
/// --anv2-stagnation, their table rows, and the one function that turns them and a command's ANv1
/// settings into an Anv2Config. docs/anv2.md describes each mechanism.

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/anv2_strategy.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// ANv2's mechanisms by the names --anv2-without takes, in docs/anv2.md's order.
inline const std::vector<std::string> kAnv2Mechanisms = {"reevaluation", "hypermutation", "immigrants", "diversity",
                                                         "memory"};

/// What the ANv2 flags set; a command's options struct derives from it.
struct Anv2Settings {
  std::vector<std::string> anv2_without;  ///< mechanisms switched off (kAnv2Mechanisms' names)
  int anv2_elite = Anv2Config{}.elite;    ///< individuals kept and measured again
  int anv2_immigrants = Anv2Config{}.random_immigrants;        ///< random immigrants every generation
  double anv2_change_immigrants = Anv2Config{}.immigrant_share;  ///< share of crossovers replaced after a change
  int anv2_stagnation = Anv2Config{}.stagnation_generations;   ///< generations without progress that respond
};

/// The table row of `flag` (--anv2-without, --anv2-elite, --anv2-immigrants, --anv2-change-immigrants,
/// --anv2-stagnation). `select_anv2` sets O's --algo to anv2: a command checks the ANv2 flags only when
/// it runs ANv2, so --help's probe selects it first.
template <class O, class F>
OptionSpec<O> anv2_option(const std::string& flag, F select_anv2) {
  if (flag == "--anv2-without") {
    std::string names;
    for (const auto& m : kAnv2Mechanisms) names += (names.empty() ? "" : ", ") + m;
    OptionSpec<O> s = option<O>(flag, "anv2_without", &Anv2Settings::anv2_without,
                                "anv2: mechanisms switched off, comma-separated (" + names + "; docs/anv2.md)");
    s.bind = [](CLI::App& app, const std::string& name, O& o, const std::string& h) -> CLI::Option* {
      return app.add_option(name, o.anv2_without, h)->delimiter(',');
    };
    return s;
  }
  if (flag == "--anv2-elite")
    return option<O>(flag, "anv2_elite", &Anv2Settings::anv2_elite,
                     "anv2: individuals kept unchanged and measured again each generation")
        .field("Anv2Config.elite")
        .probe([select_anv2](O& o) {
          select_anv2(o);
          o.anv2_elite = std::numeric_limits<int>::min();
        });
  if (flag == "--anv2-immigrants")
    return option<O>(flag, "anv2_immigrants", &Anv2Settings::anv2_immigrants,
                     "anv2: random genomes added every generation (and one large-step mutant of the Winner)")
        .field("Anv2Config.random_immigrants")
        .probe([select_anv2](O& o) {
          select_anv2(o);
          o.anv2_immigrants = std::numeric_limits<int>::min();
        });
  if (flag == "--anv2-change-immigrants")
    return option<O>(flag, "anv2_change_immigrants", &Anv2Settings::anv2_change_immigrants,
                     "anv2: share of the crossovers that become immigrants after a change or stagnation")
        .field("Anv2Config.immigrant_share")
        .probe([select_anv2](O& o) {
          select_anv2(o);
          o.anv2_change_immigrants = std::numeric_limits<double>::quiet_NaN();
        });
  if (flag == "--anv2-stagnation")
    return option<O>(flag, "anv2_stagnation", &Anv2Settings::anv2_stagnation,
                     "anv2: generations without a better Winner that count as stagnation (0: never)")
        .field("Anv2Config.stagnation_generations")
        .probe([select_anv2](O& o) {
          select_anv2(o);
          o.anv2_stagnation = std::numeric_limits<int>::min();
        });
  throw std::logic_error("anv2_option: no ANv2 option " + flag);
}

/// ANv2 on ANv1's settings `base` with the command's `probes` (inputs x P; empty: random ones) and the
/// flags. Throws UsageError for a mechanism --anv2-without does not know, ConfigError (Anv2Config.<field>)
/// for a value out of range.
inline Anv2Config anv2_config(const Anv1Config& base, const Anv2Settings& s, Eigen::MatrixXf probes) {
  Anv2Config c;
  c.base = base;
  c.elite = s.anv2_elite;
  c.random_immigrants = s.anv2_immigrants;
  c.immigrant_share = s.anv2_change_immigrants;
  c.stagnation_generations = s.anv2_stagnation;
  c.probes = std::move(probes);
  for (const std::string& m : s.anv2_without) {
    if (m == "reevaluation") c.reevaluation = false;
    else if (m == "hypermutation") c.hypermutation = false;
    else if (m == "immigrants") c.immigrants = false;
    else if (m == "diversity") c.diversity = false;
    else if (m == "memory") c.memory = false;
    else {
      std::string names;
      for (const auto& k : kAnv2Mechanisms) names += (names.empty() ? "" : ", ") + k;
      throw UsageError("--anv2-without: no mechanism '" + m + "' (one of " + names + ")");
    }
  }
  c.validate();
  return c;
}

}  // namespace anv1::cli
