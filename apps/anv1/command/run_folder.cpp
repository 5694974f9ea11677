#include "run_folder.hpp"

#include <unistd.h>

#include "anv1/core/files.hpp"
#include "anv1/core/json_text.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/plot.hpp"
#include "cli.hpp"
#include "summary.hpp"

namespace anv1::cli {

namespace {

namespace fs = std::filesystem;

// Files some run folder (train, compare, center, reproduce) writes: a folder holding one is someone's
// output even without config.json (e.g. a run killed before this build wrote config.json first).
bool is_run_output(const std::string& name) {
  static const std::set<std::string> kOutputs = {
      "config.json",     "generations.csv",   "checkpoint.bin",        "champion.genome",
      "summary.json",    "learning_curve.png", "compare.png",          "report.md",   "init_state.bin",
      "center_generations.png", "center_histogram.png"};
  if (kOutputs.count(name)) return true;
  // flappy compare's per-run files: <algo>_seed<N>.csv and .checkpoint.bin.
  return name.find("_seed") != std::string::npos &&
         (name.size() > 4 && (name.compare(name.size() - 4, 4, ".csv") == 0 ||
                              name.find(".checkpoint.bin") != std::string::npos));
}

}  // namespace

RunFolder RunFolder::create(const fs::path& dir, nlohmann::json config) {
  std::error_code ec;
  // The user's --out naming a file, a folder that cannot be made or written: bad usage (2).
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError("--out '" + dir.string() + "' is a file, not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("--out '" + dir.string() + "' cannot be created: " + ec.message());
  RunFolder f{dir, std::move(config), FolderLock::acquire(dir, "--out")};
  // Holding the lock: what the folder holds now is what this run starts on.
  if (fs::exists(dir / "config.json"))
    throw UsageError("'" + dir.string() + "' already holds a run; use --resume " + dir.string() + " or another --out");
  // access() also reports a read-only file system, for root too.
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw UsageError("--out '" + dir.string() + "' is not writable");
  remove_stale_temporaries(dir);
  for (const auto& e : fs::directory_iterator(dir))
    if (is_run_output(e.path().filename().string()))
      throw UsageError("'" + dir.string() + "' already holds " + e.path().filename().string() +
                       "; choose another --out (nothing there is overwritten)");
  f.config["version"] = version();
  f.save_config();
  return f;
}

RunFolder RunFolder::open(const fs::path& dir) {
  if (!fs::exists(dir / "config.json"))
    throw UsageError("'" + dir.string() + "' holds no run to resume (no config.json)");
  RunFolder f{dir, read_json(dir / "config.json"), nullptr};
  remove_stale_temporaries(dir);
  return f;
}

RunFolder RunFolder::for_run(const std::optional<RunFolder>& resumed, const fs::path& out, nlohmann::json config) {
  if (!resumed) return create(out, std::move(config));
  RunFolder f = *resumed;
  if (!f.lock) f.lock = FolderLock::acquire(f.dir, "--resume");
  return f;
}

std::string resume_if_started(const std::filesystem::path& dir) {
  return std::filesystem::exists(dir / "config.json") ? dir.string() : "";
}

bool finished_under(const std::filesystem::path& dir, int generations) {
  return std::filesystem::exists(dir / "summary.json") &&
         read_json(dir / "config.json").value("generations", -1) == generations;
}

bool RunFolder::has_checkpoint() const { return fs::exists(checkpoint()); }

void RunFolder::save_config() const { write_json(dir / "config.json", config); }

void refuse_conflicts(const RunFolder& folder, const nlohmann::json& options, const std::set<std::string>& given,
                      const std::map<std::string, std::string>& flag_keys) {
  for (const auto& [flag, key] : flag_keys) {
    if (!given.count(flag) || !options.contains(key) || !folder.config.contains(key)) continue;
    const nlohmann::json& want = options.at(key);
    const nlohmann::json& had = folder.config.at(key);
    if (want == had) continue;
    auto word = [](const nlohmann::json& v) { return clip_for_message(v.is_string() ? v.get<std::string>() : v.dump()); };
    throw UsageError(flag + " " + word(want) + " conflicts with the run in '" + folder.dir.string() +
                     "', started with " + key + " = " + word(had) + "; --resume continues a run as it was started");
  }
}

std::optional<RunFolder> resume_folder(const std::string& out, const std::string& resume) {
  if (resume.empty()) return std::nullopt;
  if (!out.empty() && out != resume) throw UsageError("--resume DIR continues DIR; do not also give --out");
  return RunFolder::open(resume);
}

UnitFiles UnitFiles::of_folder(const fs::path& dir) { return {dir / "generations.csv", dir / "checkpoint.bin"}; }

UnitFiles UnitFiles::named(const fs::path& dir, const std::string& stem) {
  return {dir / (stem + ".csv"), dir / (stem + ".checkpoint.bin")};
}

void run_unit(Evolution& ev, const UnitFiles& files, const UnitHooks& hooks) {
  // A checkpoint is validated whole before anything is rewritten (a FormatError otherwise: bad input,
  // exit 2, like a bad genome).
  const bool resumed = fs::exists(files.checkpoint);
  if (resumed) ev.load_checkpoint(files.checkpoint);
  const int done = ev.strategy().generation();  // a run started from a saved state counts its generations
  if (done > ev.config().max_generations)
    throw UsageError("--generations " + std::to_string(ev.config().max_generations) + " is below the " +
                     std::to_string(done) + " generations the run in '" + files.checkpoint.parent_path().string() +
                     "' has already run");
  if (hooks.before_writing) hooks.before_writing();
  if (resumed) write_generations_csv(files.csv, ev.history());
  ev.add_observer([&](const Evolution& e, const GenerationRecord& r) {
    if (hooks.csv_each_generation) write_generations_csv(files.csv, e.history());
    e.save_checkpoint(files.checkpoint);
    if (hooks.on_generation) hooks.on_generation(e, r);
  });
  ev.run();
  if (!hooks.csv_each_generation) write_generations_csv(files.csv, ev.history());
}

double evaluation_seconds(const std::vector<GenerationRecord>& history) {
  double seconds = 0;
  for (const GenerationRecord& r : history) seconds += r.seconds;
  return seconds;
}

void save_learning_curve(const std::vector<GenerationRecord>& history, const std::string& title,
                         const std::string& ylabel, const fs::path& png, const std::vector<CurveMarker>& markers) {
  plot::Series best{"best", {}, {}, {}, {}, plot::palette(1)};
  plot::Series mean{"normalized score", {}, {}, {}, {}, plot::palette(0)};
  for (const auto& r : history) {
    best.x.push_back(r.generation);
    best.y.push_back(r.best);
    mean.x.push_back(r.generation);
    mean.y.push_back(r.mean);
    mean.lo.push_back(r.min);
    mean.hi.push_back(r.best);
  }
  plot::LineChart chart;
  chart.title = title;
  chart.xlabel = "generation";
  chart.ylabel = ylabel;
  chart.series = {mean, best};
  for (const CurveMarker& m : markers) chart.markers.push_back({m.generation, m.label});
  plot::save(chart, png.string());
}

nlohmann::json run_in_folder(Evolution& ev, const RunFolder& folder, const RunReport& report,
                             const std::string& command) {
  Progress progress(report.title, ev.config().max_generations);
  UnitHooks hooks;
  hooks.before_writing = [&] { folder.save_config(); };
  hooks.on_generation = [&](const Evolution& e, const GenerationRecord& r) {
    char status[96];
    std::snprintf(status, sizeof status, "best %.6g  mean %.6g  resistance %.2f", r.best, r.mean, r.resistance);
    progress.update(static_cast<long>(e.strategy().generation()), status);
  };
  run_unit(ev, UnitFiles::of_folder(folder.dir), hooks);
  progress.finish();

  const Strategy& s = ev.strategy();
  save_genome(folder.dir / "champion.genome", {s.shape(), ev.champion(), ev.champion_fitness()});
  save_learning_curve(ev.history(), report.title, report.fitness_label, folder.dir / "learning_curve.png");
  const GenerationRecord& last = ev.history().back();
  nlohmann::json summary = summary_header({command, {ev.config().seed}, s.population_size(), ev.config().threads,
                                          report.mpi_summary ? report.mpi_summary() : nlohmann::json(nullptr)});
  summary.update({
      {"algorithm", s.name()},
      {"network", s.shape().describe()},
      {"parameters", s.shape().num_params()},
      {"generations", static_cast<int>(ev.history().size())},
      {"converged", ev.converged()},
      {"stop_reason", ev.stop_reason()},
      {"champion_fitness", ev.champion_fitness()},
      {"champion_generation", ev.champion_generation()},
      {"final_best", last.best},
      {"final_normalized_score", last.mean},
      {"evaluation_seconds", evaluation_seconds(ev.history())},
  });
  if (report.extend_summary) report.extend_summary(summary);
  write_json(folder.dir / "summary.json", summary);
  return summary;
}

}  // namespace anv1::cli
