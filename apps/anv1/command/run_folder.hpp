#pragma once
/// \file A run folder and the one resumable run unit every evolving command is made of.
///
/// A run folder holds config.json (the settings, written first), then per run unit a CSV and a
/// checkpoint rewritten atomically after every generation, then the command's results. A run unit is
/// one Evolution to its stop: train, center and track are one unit (generations.csv, checkpoint.bin,
/// then champion.genome, summary.json, learning_curve.png); compare is one unit per (algorithm, seed),
/// lifelong one per (seed, phase, carried or scratch), reproduce a compare and nine centre runs. So
/// `--resume DIR` works the same everywhere: a finished unit reads back as finished, an interrupted one
/// continues from its checkpoint, one never started starts.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "anv1/evolve/loop.hpp"
#include "cli.hpp"
#include "folder_lock.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// Where a run lives and the settings it was started with.
struct RunFolder {
  std::filesystem::path dir;
  nlohmann::json config;  ///< as written to config.json: every resolved value, plus "command" and "version"
  /// Held from before the folder is checked until the last copy of this RunFolder goes (folder_lock.hpp).
  std::shared_ptr<FolderLock> lock;

  /// A new run: creates and locks the folder, then refuses one that already holds a run or any file a
  /// run writes, or that is not writable (UsageError), so that nothing is overwritten; removes dead
  /// processes' temporaries; writes config.json.
  static RunFolder create(const std::filesystem::path& dir, nlohmann::json config);
  /// An existing run, for --resume: needs config.json (UsageError otherwise). Removes temporaries that
  /// killed processes left behind. Reads only: every rank of an MPI job reads the options from it, and
  /// the rank that writes takes the lock with for_run.
  static RunFolder open(const std::filesystem::path& dir);
  /// The folder the run writes, from the point where the command is past its checks, on the rank that
  /// writes: `resumed` with its lock taken (UsageError when another anv1 holds it), or a new
  /// create(out, config).
  static RunFolder for_run(const std::optional<RunFolder>& resumed, const std::filesystem::path& out,
                           nlohmann::json config);

  std::filesystem::path checkpoint() const { return dir / "checkpoint.bin"; }
  /// Whether a generation completed (checkpoint.bin exists): resume from it, else start at generation 0.
  bool has_checkpoint() const;
  /// Rewrites config.json from `config` (a resumed run whose generation limit was raised records it).
  void save_config() const;
};

/// `dir` when it holds a run (config.json): what a command of several run folders gives a folder's run
/// as --resume, so that a started run continues; "" otherwise (the run starts).
std::string resume_if_started(const std::filesystem::path& dir);

/// Whether the run folder `dir` holds a finished run (summary.json) whose recorded generation limit is
/// `generations` (a resume may raise the limit: the run then continues).
bool finished_under(const std::filesystem::path& dir, int generations);

/// For a resumed run: refuses (UsageError) a flag in `given` that `flag_keys` maps to a config.json key
/// whose recorded value differs from `options[key]` ("--pop 20 conflicts with the run in DIR, started
/// with pop = 50"), since --resume continues a run as it was started.
void refuse_conflicts(const RunFolder& folder, const nlohmann::json& options, const std::set<std::string>& given,
                      const std::map<std::string, std::string>& flag_keys);

/// For `--resume DIR`: refuses an --out other than DIR and opens DIR. Empty when `resume` is empty.
std::optional<RunFolder> resume_folder(const std::string& out, const std::string& resume);

/// The options a resumed run was started with: `given` with every value config.json records read back
/// (O's from_json). UsageError when config.json is not a `command` run, lacks one of them, or holds one
/// this build would not write back the same (an enum name it does not know, which nlohmann would
/// otherwise read as the first).
template <class O>
O resumed_options(const RunFolder& folder, const std::string& command, O given) {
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

/// A command's options ready to run, and the folder of the run it resumes (empty for a new run).
template <class O>
struct OpenedRun {
  O options;
  std::optional<RunFolder> resumed;
};

/// How a config.json written by an older build reads: settings added since (absent: O{}'s value, the
/// behaviour of the build that wrote it), keys renamed since (old -> new), and settings added since
/// whose default changed with them (absent: the value given here, what the older build ran).
struct OlderConfigs {
  std::set<std::string> added_later;
  std::map<std::string, std::string> renamed;
  std::map<std::string, nlohmann::json> added_later_as;
};

/// The one resume preamble. Without --resume: `given` as it is (--out required). With --resume DIR:
/// `given` with every setting config.json records, after refusing a recorded setting given otherwise
/// (the table's kept_on_resume) and taking the ones a flag sets anew (the generation limit, recorded in
/// the folder's config). Members out, resume and given are every options struct's.
template <class O>
OpenedRun<O> open_run(const OptionTable<O>& table, const std::string& command, const O& given,
                      const OlderConfigs& older = {}) {
  OpenedRun<O> run{given, resume_folder(given.out, given.resume)};
  if (run.resumed) {
    RunFolder& f = *run.resumed;
    for (const auto& [old_key, key] : older.renamed)
      if (f.config.contains(old_key) && !f.config.contains(key)) {
        f.config[key] = f.config[old_key];
        f.config.erase(old_key);
      }
    const nlohmann::json defaults = O{};
    for (const std::string& key : older.added_later)
      if (!f.config.contains(key)) f.config[key] = defaults.at(key);
    for (const auto& [key, value] : older.added_later_as)
      if (!f.config.contains(key)) f.config[key] = value;
    const nlohmann::json wanted = given;
    refuse_conflicts(f, wanted, given.given, table.kept_on_resume());
    for (const auto& [flag, key] : table.set_on_resume())
      if (given.given.count(flag)) f.config[key] = wanted.at(key);
    run.options = resumed_options(f, command, given);
    run.options.out = given.resume;
  }
  if (run.options.out.empty()) throw UsageError("--out DIR is required (or --resume DIR)");
  return run;
}

/// The files of one run unit: its per-generation CSV and its checkpoint.
struct UnitFiles {
  std::filesystem::path csv, checkpoint;
  /// A folder's single unit: generations.csv and checkpoint.bin.
  static UnitFiles of_folder(const std::filesystem::path& dir);
  /// One of several units in `dir`: <stem>.csv and <stem>.checkpoint.bin.
  static UnitFiles named(const std::filesystem::path& dir, const std::string& stem);
};

/// What a caller of run_unit adds: a write of its own once the checkpoint has been checked (a refused
/// resume changes nothing), and a word after every generation (progress).
struct UnitHooks {
  std::function<void()> before_writing;
  std::function<void(const Evolution&, const GenerationRecord&)> on_generation;
  /// false: the CSV is written when the unit ends (the checkpoint, which holds the same history, still
  /// every generation). For commands of many short units, whose CSVs are read when they finish: each
  /// atomic write is an fsync (flappy compare's 20 runs x 75 generations: 6.1 s with the CSV at the
  /// end, 7.3 s with it every generation, 2 cores).
  bool csv_each_generation = true;
};

/// Runs one unit to its stop, continuing from its checkpoint when there is one (a finished unit reads
/// back as finished and runs nothing). Refuses (UsageError) a generation limit (--generations) below
/// the generations already run, before anything is written. A resumed unit's CSV is rewritten first
/// (it may hold a row the checkpoint does not: killed between the two writes); both files are written
/// after every generation, so a unit stopped in its first generation leaves neither.
void run_unit(Evolution& ev, const UnitFiles& files, const UnitHooks& hooks = {});

/// What run_in_folder draws and writes beyond the generic columns.
struct RunReport {
  std::string title;                 ///< learning-curve title and progress label
  std::string fitness_label = "fitness";
  /// Adds task-specific keys to summary.json after the run.
  std::function<void(nlohmann::json& summary)> extend_summary;
  /// The header's "mpi" after the run (CommandTask::summary); empty: null.
  std::function<nlohmann::json()> mpi_summary;
};

/// A folder's single run unit (run_unit on of_folder) with a progress line, then champion.genome,
/// learning_curve.png and summary.json (summary_header, then the run's keys, then the report's).
/// Rewrites config.json once the checkpoint is checked, so that it records the limit a resumed run
/// continues under.
nlohmann::json run_in_folder(Evolution& ev, const RunFolder& folder, const RunReport& report,
                             const std::string& command);

/// A phase boundary on a learning curve: the generation it starts at and its name.
struct CurveMarker {
  double generation;
  std::string label;
};
/// The learning curve: best and normalized score (with the min..best band) per generation of
/// `history`, with optional phase markers.
void save_learning_curve(const std::vector<GenerationRecord>& history, const std::string& title,
                         const std::string& ylabel, const std::filesystem::path& png,
                         const std::vector<CurveMarker>& markers = {});

/// Evaluation seconds summed over `history` (GenerationRecord::seconds).
double evaluation_seconds(const std::vector<GenerationRecord>& history);

}  // namespace anv1::cli
