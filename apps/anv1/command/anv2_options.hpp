#pragma once
/// \file The flags every command that runs ANv2 has, written once: --anv2-without (mechanisms switched
/// off, for ablations), --anv2-elite, --anv2-immigrants, --anv2-change-immigrants and
/// --anv2-stagnation, their table rows, and the one function that turns them and a command's ANv1
/// settings into an Anv2Config. docs/anv2.md describes each mechanism.

#include <memory>
#include <stdexcept>
#include <type_traits>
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

/// kAnv2Mechanisms as --help and the errors list them: "reevaluation, hypermutation, ...".
inline std::string anv2_mechanism_list() {
  std::string names;
  for (const auto& m : kAnv2Mechanisms) names += (names.empty() ? "" : ", ") + m;
  return names;
}

/// The table row of `flag` (--anv2-without, --anv2-elite, --anv2-immigrants, --anv2-change-immigrants,
/// --anv2-stagnation). `select_anv2` sets O's --algo to anv2: a command checks the ANv2 flags only when
/// it runs ANv2, so --help's probe selects it first.
template <class O, class F>
OptionSpec<O> anv2_option(const std::string& flag, F select_anv2) {
  // A number naming library field `field`, probed with ANv2 selected and a value every range refuses.
  auto number = [&](const char* key, auto Anv2Settings::*member, const std::string& help, const char* field) {
    using T = std::remove_reference_t<decltype(std::declval<O&>().*member)>;
    return option<O>(flag, key, member, help).field(field).probe([select_anv2, member](O& o) {
      select_anv2(o);
      o.*member = option_detail::bad_value<T>();
    });
  };
  if (flag == "--anv2-without") {
    OptionSpec<O> s = option<O>(flag, "anv2_without", &Anv2Settings::anv2_without,
                                "anv2: mechanisms switched off, comma-separated (" + anv2_mechanism_list() +
                                    "; docs/anv2.md)");
    s.bind = [](CLI::App& app, const std::string& name, O& o, const std::string& h) -> CLI::Option* {
      return app.add_option(name, o.anv2_without, h)->delimiter(',');
    };
    return s;
  }
  if (flag == "--anv2-elite")
    return number("anv2_elite", &Anv2Settings::anv2_elite,
                  "anv2: individuals kept unchanged and measured again each generation", "Anv2Config.elite");
  if (flag == "--anv2-immigrants")
    return number("anv2_immigrants", &Anv2Settings::anv2_immigrants,
                  "anv2: random genomes added every generation (and one large-step mutant of the Winner)",
                  "Anv2Config.random_immigrants");
  if (flag == "--anv2-change-immigrants")
    return number("anv2_change_immigrants", &Anv2Settings::anv2_change_immigrants,
                  "anv2: share of the crossovers that become immigrants after a change or stagnation",
                  "Anv2Config.immigrant_share");
  if (flag == "--anv2-stagnation")
    return number("anv2_stagnation", &Anv2Settings::anv2_stagnation,
                  "anv2: generations without a better Winner that count as stagnation (0: never)",
                  "Anv2Config.stagnation_generations");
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
    else
      throw UsageError("--anv2-without: no mechanism '" + m + "' (one of " + anv2_mechanism_list() + ")");
  }
  c.validate();
  return c;
}

}  // namespace anv1::cli
