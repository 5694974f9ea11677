#pragma once
/// \file A run folder: config.json, generations.csv and checkpoint.bin (rewritten atomically every
/// generation), then champion.genome, summary.json and learning_curve.png. Shared by every command that
/// evolves something, so `--resume DIR` works the same everywhere.

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "anv1/evolve/loop.hpp"
#include "cli.hpp"

namespace anv1::cli {

/// Where a run lives and the settings it was started with.
struct RunFolder {
  std::filesystem::path dir;
  nlohmann::json config;  ///< as written to config.json: every resolved value, plus "version"

  /// A new run: refuses a folder that already holds one or any file a run writes (UsageError), so that
  /// nothing is overwritten; removes dead processes' temporaries; creates it, writes config.json.
  static RunFolder create(const std::filesystem::path& dir, nlohmann::json config);
  /// An existing run, for --resume: needs config.json (UsageError otherwise). Without checkpoint.bin
  /// (killed in generation 0) the run starts over from generation 0 in the folder. Removes temporaries
  /// that killed processes left behind.
  static RunFolder open(const std::filesystem::path& dir);

  std::filesystem::path checkpoint() const { return dir / "checkpoint.bin"; }
  /// Whether a generation completed (checkpoint.bin exists): resume from it, else start at generation 0.
  bool has_checkpoint() const;
  /// Rewrites config.json from `config` (a resumed run whose generation limit was raised records it).
  void save_config() const;
};

/// Removes the atomic-write temporaries in `dir` (".<name>.tmp.<pid>" or ".<name>.tmp.<pid>.<n>") whose
/// process no longer exists: a killed process leaves its temporary behind for good. Returns how many.
int remove_stale_temporaries(const std::filesystem::path& dir);

/// The flags given on the command line (CLI11 counted them), by their long name ("--pop").
std::set<std::string> given_flags(const CLI::App& app);

/// For a resumed run: refuses (UsageError) a flag in `given` that `flag_keys` maps to a config.json key
/// whose recorded value differs from `options[key]` ("--pop 20 conflicts with the run in DIR, started
/// with pop = 50"), since --resume continues a run as it was started.
void refuse_conflicts(const RunFolder& folder, const nlohmann::json& options, const std::set<std::string>& given,
                      const std::map<std::string, std::string>& flag_keys);

/// For `--resume DIR`: refuses an --out other than DIR and opens DIR, whose config.json values replace
/// the command line's. Empty when `resume` is empty (a new run).
std::optional<RunFolder> resume_folder(const std::string& out, const std::string& resume);

/// The options a resumed run was started with: `given` with every value config.json records (the
/// fields Options' NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE names) read back. UsageError when config.json is
/// not a `command` run, lacks one of them, or holds one this build would not write back the same (an
/// enum name it does not know, which nlohmann would otherwise read as the first).
template <class Options>
Options resumed_options(const RunFolder& folder, const std::string& command, Options given) {
  const nlohmann::json& j = folder.config;
  try {
    if (j.at("command").get<std::string>() != command)
      throw UsageError("the run to resume is not a " + command + " run");
    j.get_to(given);
    const nlohmann::json back = given;
    for (const auto& item : back.items())
      if (j.at(item.key()) != item.value())
        throw UsageError("config.json of the run to resume holds " + item.key() + " = " + j.at(item.key()).dump() +
                         ", which this build does not know");
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(std::string("config.json of the run to resume is incomplete: ") + e.what());
  }
  return given;
}

/// `folder` whose config.json lacks some of the settings `added_later` (written by a build before they
/// existed) with each of them set to Options{}'s value, the behaviour that build had; resumed_options
/// and refuse_conflicts then treat the run as started with it.
template <class Options>
RunFolder with_settings_added_later(RunFolder folder, const std::set<std::string>& added_later) {
  const nlohmann::json defaults = Options{};
  for (const std::string& key : added_later)
    if (!folder.config.contains(key)) folder.config[key] = defaults.at(key);
  return folder;
}

/// What run_in_folder draws and writes beyond the generic columns.
struct RunReport {
  std::string title;                 ///< learning-curve title
  std::string generations_flag = "--generations";  ///< the flag that sets the generation limit
  std::string fitness_label = "fitness";
  /// Adds task-specific keys to summary.json after the run.
  std::function<void(nlohmann::json& summary)> extend_summary;
};

/// Runs (or resumes, when `resume`) `ev` to its stop, keeping the folder's CSV and checkpoint current
/// after every generation, with a progress line on a terminal. Returns summary.json's content. On resume,
/// refuses (UsageError) a generation limit below the generations already run, then rewrites config.json
/// (folder.config) so that it records the limit the run continues under.
nlohmann::json run_in_folder(Evolution& ev, const RunFolder& folder, bool resume, const RunReport& report);

/// Draws best and normalized score per generation from a history.
void save_learning_curve(const std::vector<GenerationRecord>& history, const std::string& title,
                         const std::string& ylabel, const std::filesystem::path& png);

}  // namespace anv1::cli
