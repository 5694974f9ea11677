#pragma once
// The bindings' one error rule: a library ConfigError names a C++ field ("Anv1Config.population");
// Python users set a keyword argument, so the ValueError they see names that instead
// ("population must be in 2..1000000, got 1"), as the CLI names its flag.
#include <nanobind/nanobind.h>

#include <map>
#include <string>
#include <utility>

#include "anv1/core/validate.hpp"

namespace anv1::python {

/// Library field -> keyword argument.
using KwargNames = std::map<std::string, std::string>;

/// Runs `f`; a ConfigError for a field in `names` becomes a ValueError naming the keyword argument, any
/// other ConfigError a ValueError with the library's message.
template <class F>
decltype(auto) naming_kwargs(const KwargNames& names, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const ConfigError& e) {
    auto it = names.find(e.field());
    const std::string who = it == names.end() ? e.field() : it->second;
    throw nanobind::value_error((who + " must be " + e.requirement() + ", got " + e.got()).c_str());
  }
}

}  // namespace anv1::python
