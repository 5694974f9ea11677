#include "run_folder.hpp"

#include <signal.h>

#include <cerrno>
#include <cstdlib>

#include "anv1/evolve/genome_io.hpp"
#include "anv1/plot.hpp"
#include "cli.hpp"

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

// The pid of an atomic-write temporary ".<name>.tmp.<pid>[.<counter>]"; 0 when `name` is none.
long temporary_pid(const std::string& name) {
  if (name.empty() || name[0] != '.') return 0;
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return 0;
  const std::string rest = name.substr(at + 5);
  char* end = nullptr;
  errno = 0;
  const long pid = std::strtol(rest.c_str(), &end, 10);
  if (errno != 0 || end == rest.c_str() || pid <= 0) return 0;
  if (*end == '.') {  // the counter
    const char* counter = end + 1;
    if (*counter == '\0') return 0;
    for (const char* c = counter; *c; ++c)
      if (*c < '0' || *c > '9') return 0;
  } else if (*end != '\0') {
    return 0;
  }
  return pid;
}

}  // namespace

int remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  int removed = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = temporary_pid(it->path().filename().string());
    if (pid == 0 || !it->is_regular_file(ec)) continue;
    // ESRCH: no such process, so no writer will ever rename it. EPERM means it lives (another user's).
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      if (fs::remove(it->path(), rm)) ++removed;
    }
  }
  return removed;
}

RunFolder RunFolder::create(const fs::path& dir, nlohmann::json config) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError("--out '" + dir.string() + "' is a file, not a folder");
  if (fs::is_directory(dir, ec) && !fs::exists(dir / "config.json")) {
    remove_stale_temporaries(dir);
    for (const auto& e : fs::directory_iterator(dir))
      if (is_run_output(e.path().filename().string()))
        throw UsageError("'" + dir.string() + "' already holds " + e.path().filename().string() +
                         "; choose another --out (nothing there is overwritten)");
  }
  prepare_new_run_dir(dir);
  config["version"] = version();
  RunFolder f{dir, std::move(config)};
  f.save_config();
  return f;
}

RunFolder RunFolder::open(const fs::path& dir) {
  if (!fs::exists(dir / "config.json"))
    throw UsageError("'" + dir.string() + "' holds no run to resume (no config.json)");
  RunFolder f{dir, read_json(dir / "config.json")};
  remove_stale_temporaries(dir);
  return f;
}

bool RunFolder::has_checkpoint() const { return fs::exists(checkpoint()); }

void RunFolder::save_config() const { write_json(dir / "config.json", config); }

std::set<std::string> given_flags(const CLI::App& app) {
  std::set<std::string> given;
  for (const CLI::Option* opt : app.get_options())
    if (opt->count() > 0) given.insert(opt->get_name());
  return given;
}

void refuse_conflicts(const RunFolder& folder, const nlohmann::json& options, const std::set<std::string>& given,
                      const std::map<std::string, std::string>& flag_keys) {
  for (const auto& [flag, key] : flag_keys) {
    if (!given.count(flag) || !options.contains(key) || !folder.config.contains(key)) continue;
    const nlohmann::json& want = options.at(key);
    const nlohmann::json& had = folder.config.at(key);
    if (want == had) continue;
    auto word = [](const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
    throw UsageError(flag + " " + word(want) + " conflicts with the run in '" + folder.dir.string() +
                     "', started with " + key + " = " + word(had) + "; --resume continues a run as it was started");
  }
}

std::optional<RunFolder> resume_folder(const std::string& out, const std::string& resume) {
  if (resume.empty()) return std::nullopt;
  if (!out.empty() && out != resume) throw UsageError("--resume DIR continues DIR; do not also give --out");
  return RunFolder::open(resume);
}

void save_learning_curve(const std::vector<GenerationRecord>& history, const std::string& title,
                         const std::string& ylabel, const std::filesystem::path& png) {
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
  plot::save(chart, png.string());
}

nlohmann::json run_in_folder(Evolution& ev, const RunFolder& folder, bool resume, const RunReport& report) {
  if (resume) {
    // No checkpoint: killed in generation 0, which starts over. A checkpoint is validated whole before
    // anything below is rewritten (a FormatError otherwise: bad input, exit 2, like a bad genome).
    if (folder.has_checkpoint()) ev.load_checkpoint(folder.checkpoint());
    const int done = ev.strategy().generation();  // a run started from a saved state counts its generations
    if (done > ev.config().max_generations)
      throw UsageError(report.generations_flag + " " + std::to_string(ev.config().max_generations) +
                       " is below the " + std::to_string(done) + " generations the run in '" + folder.dir.string() +
                       "' has already run");
    folder.save_config();
    // The CSV may hold a row the checkpoint does not (killed between the two writes): rewrite it.
    write_generations_csv(folder.dir / "generations.csv", ev.history());
  }
  const int total = ev.config().max_generations;
  Progress progress(report.title, total);
  ev.add_observer([&](const Evolution& e, const GenerationRecord& r) {
    write_generations_csv(folder.dir / "generations.csv", e.history());
    e.save_checkpoint(folder.checkpoint());
    char status[96];
    std::snprintf(status, sizeof status, "best %.6g  mean %.6g  resistance %.2f", r.best, r.mean, r.resistance);
    progress.update(static_cast<long>(e.strategy().generation()), status);
  });
  ev.run();
  progress.finish();

  const Strategy& s = ev.strategy();
  save_genome(folder.dir / "champion.genome", {s.shape(), ev.champion(), ev.champion_fitness()});
  save_learning_curve(ev.history(), report.title, report.fitness_label, folder.dir / "learning_curve.png");
  const GenerationRecord& last = ev.history().back();
  double seconds = 0;
  for (const auto& r : ev.history()) seconds += r.seconds;
  nlohmann::json summary = {
      {"algorithm", s.name()},
      {"network", s.shape().describe()},
      {"parameters", s.shape().num_params()},
      {"population", s.population_size()},
      {"seed", ev.config().seed},
      {"generations", static_cast<int>(ev.history().size())},
      {"converged", ev.converged()},
      {"stop_reason", ev.stop_reason()},
      {"champion_fitness", ev.champion_fitness()},
      {"champion_generation", ev.champion_generation()},
      {"final_best", last.best},
      {"final_normalized_score", last.mean},
      {"evaluation_seconds", seconds},
      {"version", version()},
  };
  if (report.extend_summary) report.extend_summary(summary);
  write_json(folder.dir / "summary.json", summary);
  return summary;
}

}  // namespace anv1::cli
