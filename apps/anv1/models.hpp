#pragma once
/// \file Where the shipped models are found when the user names none.

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli.hpp"

namespace anv1::cli {

/// models/<name>: $ANV1_MODELS_DIR when set, else the source tree's models/ (a build that has not
/// been installed), else the installed share/anv1/models.
inline std::filesystem::path default_model_file(const std::string& name) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("ANV1_MODELS_DIR"); env && *env) return fs::path(env) / name;
  fs::path build = fs::path(ANV1_MODELS_DIR_BUILD) / name;
  if (fs::exists(build)) return build;
  return fs::path(ANV1_MODELS_DIR_INSTALL) / name;
}

/// The LocNet card a command uses: `given` (--model), which must be a file (a UsageError otherwise: the
/// user's bad path is bad input, exit 2), or the shipped models/locnet.json when empty.
inline std::filesystem::path model_card_or_default(const std::string& given) {
  if (given.empty()) return default_model_file("locnet.json");
  if (!std::filesystem::is_regular_file(given))
    throw UsageError("model card '" + given + "' not found (use --model CARD)");
  return given;
}

}  // namespace anv1::cli
