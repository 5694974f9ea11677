#pragma once
/// \file One table per command: each option written once, as a flag, the config.json key that records
/// it, the library fields whose range check it answers, its help and how it binds to the command's
/// options struct. The table drives what used to be four hand-kept lists that drifted apart:
///   - registration on CLI11 (with hidden aliases for renamed flags, kept for one release),
///   - --help's "; must be <range>", found by running the command's own check with a bad value,
///   - the field-to-flag names of ConfigError messages ("--pop must be in 2..1000000, got 1"),
///   - config.json (to_json / from_json of the options struct) and the flags --resume refuses to change.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "enums.hpp"

namespace anv1::cli {

/// One option of a command whose options struct is O.
template <class O>
struct OptionSpec {
  std::string flag;                 ///< "--pop"
  std::string key;                  ///< config.json key; empty: not recorded (--threads, --out, --mpi, ...)
  std::string help;
  std::vector<std::string> fields;  ///< library fields a ConfigError names for this flag: "Anv1Config.population"
  std::vector<std::string> aliases; ///< hidden old names ("--max-generations"), read as `flag`
  /// Given with --resume: the run takes the new value (the generation limit) instead of refusing it.
  bool resume_sets = false;
  bool required = false;
  bool hidden = false;  ///< no --help line: an old flag kept for one release
  /// Binds the option under `name` (the flag or an alias) with `help`.
  std::function<CLI::Option*(CLI::App&, const std::string& name, O&, const std::string& help)> bind;
  /// Sets a value outside every range, for --help's probe of the check; empty: no probe (a range that
  /// depends on another option, such as --converge-count's 1..pop, is stated in `help`).
  std::function<void(O&)> spoil;
  std::function<void(nlohmann::json&, const O&)> write;  ///< empty when `key` is
  std::function<void(const nlohmann::json&, O&)> read;

  OptionSpec& field(std::string f) { return fields.push_back(std::move(f)), *this; }
  OptionSpec& alias(std::string a) { return aliases.push_back(std::move(a)), *this; }
  OptionSpec& sets_on_resume() { return resume_sets = true, *this; }
  OptionSpec& require() { return required = true, *this; }
  OptionSpec& hide() { return hidden = true, *this; }
  OptionSpec& unprobed() { return spoil = nullptr, *this; }
  template <class F>
  OptionSpec& probe(F f) { return spoil = std::move(f), *this; }
};

namespace option_detail {

template <class T>
constexpr bool is_integer = std::is_integral_v<T> && !std::is_same_v<T, bool>;

// A value every range refuses: the smallest integer, or NaN.
template <class T>
T bad_value() {
  if constexpr (std::is_floating_point_v<T>) return std::numeric_limits<T>::quiet_NaN();
  else return std::numeric_limits<T>::min();
}

}  // namespace option_detail

/// The option `flag` bound to member `m` of O (or of a base of O), recorded in config.json as `key`
/// (empty: not recorded). Its kind follows the member's type: an enum by name (add_enum_option), a
/// 64-bit seed as a whole number (add_u64_option), a bool as a flag, a number or a string as a value.
/// A number is probed for --help's range with option_detail::bad_value.
template <class O, class T, class B>
OptionSpec<O> option(std::string flag, std::string key, T B::*m, std::string help) {
  static_assert(std::is_base_of_v<B, O>, "the member belongs to the options struct");
  OptionSpec<O> s;
  s.flag = std::move(flag);
  s.key = std::move(key);
  s.help = std::move(help);
  s.bind = [m](CLI::App& app, const std::string& name, O& o, const std::string& h) -> CLI::Option* {
    T& v = o.*m;
    if constexpr (std::is_enum_v<T>) return add_enum_option(app, name, v, h);
    else if constexpr (std::is_same_v<T, std::uint64_t>) return add_u64_option(app, name, v, h);
    else if constexpr (std::is_same_v<T, bool>) return app.add_flag(name, v, h);
    else if constexpr (option_detail::is_integer<T> || std::is_floating_point_v<T>)
      return app.add_option(name, v, h)->capture_default_str();
    else return app.add_option(name, v, h);
  };
  if constexpr (option_detail::is_integer<T> || std::is_floating_point_v<T>)
    if constexpr (!std::is_same_v<T, std::uint64_t>) s.spoil = [m](O& o) { o.*m = option_detail::bad_value<T>(); };
  if (!s.key.empty()) {
    s.write = [m, k = s.key](nlohmann::json& j, const O& o) { j[k] = o.*m; };
    s.read = [m, k = s.key](const nlohmann::json& j, O& o) { j.at(k).get_to(o.*m); };
  }
  return s;
}

/// A flag that clears member `m` when given ("--no-scratch": scratch = false), recorded as `key`.
template <class O, class B>
OptionSpec<O> negative_flag(std::string flag, std::string key, bool B::*m, std::string help) {
  OptionSpec<O> s = option<O>(std::move(flag), std::move(key), m, std::move(help));
  // A callback rather than CLI11's "--flag{false}" default syntax, which --help prints as the name.
  s.bind = [m](CLI::App& app, const std::string& name, O& o, const std::string& h) -> CLI::Option* {
    return app.add_flag_callback(name, [&o, m] { o.*m = false; }, h);
  };
  return s;
}

/// --threads T (0 = all cores). Its help states the cap of the ThreadPool the evolution commands run on,
/// or, given a probe (.probe(set a huge T)), the cap the command's own check finds. Not recorded:
/// results do not depend on it.
template <class O, class B>
OptionSpec<O> threads_option(int B::*m) {
  OptionSpec<O> s = option<O>("--threads", "", m, "").unprobed();
  s.bind = [m](CLI::App& app, const std::string&, O& o, const std::string& probed) {
    // The table hands the probed requirement as the help of an empty text: "; must be <R>".
    const std::string prefix = "; must be ";
    return add_threads(app, o.*m, probed.rfind(prefix, 0) == 0 ? probed.substr(prefix.size()) : "");
  };
  return s;
}

/// --quiet: nothing on stdout (every command's result is also in its files, or its exit code).
template <class O, class B>
OptionSpec<O> quiet_option(bool B::*m) {
  return option<O>("--quiet", "", m, "Print nothing on stdout (the result line)");
}

/// --mpi (not recorded: a run resumes with or without it, with the same numbers).
template <class O, class B>
OptionSpec<O> mpi_option(bool B::*m) {
  return option<O>("--mpi", "", m,
                   "Run over the ranks of `mpirun -np N anv1 ... --mpi`: at least N runs go to the ranks whole, "
                   "else each generation is spread over them (same numbers at any N; rank 0 alone prints and writes)");
}

/// A command's options: the specs in --help's order, and the command's check of a whole O (the one
/// that runs first when the command runs), which --help probes for each option's range.
template <class O>
class OptionTable {
 public:
  OptionTable(std::vector<OptionSpec<O>> specs, std::function<void(const O&)> check)
      : specs_(std::move(specs)), check_(std::move(check)) {
    for (const OptionSpec<O>& s : specs_) {
      for (const std::string& f : s.fields) flags_[f] = s.flag;
      // The flag itself: the CLI's own checks (require_in("--seeds", ...)) already name it.
      for (const std::string& a : s.aliases) canonical_[a] = s.flag;
    }
  }

  /// Library field -> flag, for naming_flags.
  const FlagNames& flag_names() const { return flags_; }
  const std::vector<OptionSpec<O>>& specs() const { return specs_; }

  /// Registers every option on `app`, bound to `o`, each help followed by the range its check states.
  /// Aliases are registered hidden (no --help line), bound to the same member.
  void add_to(CLI::App& app, O& o) const {
    for (const OptionSpec<O>& s : specs_) {
      CLI::Option* opt = s.bind(app, s.flag, o, with_requirement(s.help, requirement(s)));
      if (s.required) opt->required();
      if (s.hidden) opt->group("");
      for (const std::string& a : s.aliases) s.bind(app, a, o, "")->group("");
    }
  }

  /// The flags given on `app`'s command line, an alias counted as the flag it stands for.
  std::set<std::string> given(const CLI::App& app) const {
    std::set<std::string> out;
    for (const std::string& name : given_flags(app)) {
      const auto c = canonical_.find(name);
      out.insert(c == canonical_.end() ? name : c->second);
    }
    return out;
  }

  /// Runs `command` with ConfigErrors about a library field named by this table's flag.
  void naming(const std::function<void()>& command) const { naming_flags(flags_, command); }

  /// The checked range of `flag` as --help states it ("in 2..1000000"), or "".
  std::string requirement_of_flag(const std::string& flag) const {
    for (const OptionSpec<O>& s : specs_)
      if (s.flag == flag) return requirement(s);
    return "";
  }

  /// config.json's settings of `o`: every recorded option.
  void write(nlohmann::json& j, const O& o) const {
    for (const OptionSpec<O>& s : specs_)
      if (s.write) s.write(j, o);
  }
  /// Reads every recorded option back; nlohmann's exception when one is missing or of the wrong type.
  void read(const nlohmann::json& j, O& o) const {
    for (const OptionSpec<O>& s : specs_)
      if (s.read) s.read(j, o);
  }

  /// Flag -> config.json key of the settings a resumed run must keep as they were.
  std::map<std::string, std::string> kept_on_resume() const {
    std::map<std::string, std::string> m;
    for (const OptionSpec<O>& s : specs_)
      if (!s.key.empty() && !s.resume_sets) m[s.flag] = s.key;
    return m;
  }
  /// The recorded settings a flag given with --resume sets anew: {flag, key}.
  std::vector<std::pair<std::string, std::string>> set_on_resume() const {
    std::vector<std::pair<std::string, std::string>> v;
    for (const OptionSpec<O>& s : specs_)
      if (!s.key.empty() && s.resume_sets) v.emplace_back(s.flag, s.key);
    return v;
  }

 private:
  std::string requirement(const OptionSpec<O>& s) const {
    if (!s.spoil || !check_) return "";
    return requirement_of(flags_, s.flag, [&] {
      O bad;
      s.spoil(bad);
      check_(bad);
    });
  }

  std::vector<OptionSpec<O>> specs_;
  std::function<void(const O&)> check_;
  FlagNames flags_;
  std::map<std::string, std::string> canonical_;
};

/// Registers the command `name` under `parent` with `table`'s options; the callback records the flags
/// given (aliases as their flag) and runs `run` with library fields named by their flags.
template <class O>
CLI::App* add_table_command(CLI::App& parent, const std::string& name, const std::string& description,
                            const OptionTable<O>& table, void (*run)(const O&)) {
  auto o = std::make_shared<O>();
  CLI::App* app = parent.add_subcommand(name, description);
  table.add_to(*app, *o);
  app->callback([o, app, &table, run] {
    o->given = table.given(*app);
    table.naming([&] { run(*o); });
  });
  return app;
}

}  // namespace anv1::cli
