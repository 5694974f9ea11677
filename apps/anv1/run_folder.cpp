#include "run_folder.hpp"

#include "anv1/evolve/genome_io.hpp"
#include "anv1/plot.hpp"
#include "cli.hpp"

namespace anv1::cli {

RunFolder RunFolder::create(const std::filesystem::path& dir, nlohmann::json config) {
  prepare_new_run_dir(dir);
  config["version"] = version();
  RunFolder f{dir, std::move(config)};
  write_json(dir / "config.json", f.config);
  return f;
}

RunFolder RunFolder::open(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir / "config.json"))
    throw UsageError("'" + dir.string() + "' holds no run to resume (no config.json)");
  if (!std::filesystem::exists(dir / "checkpoint.bin"))
    throw UsageError("'" + dir.string() + "' holds no checkpoint to resume from (no checkpoint.bin)");
  return RunFolder{dir, read_json(dir / "config.json")};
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
    try {
      ev.load_checkpoint(folder.checkpoint());  // validated whole before the CSV below is rewritten
    } catch (const FormatError& e) {
      throw UsageError(e.what());  // a corrupted or inconsistent checkpoint is bad input, like a bad genome
    }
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
    progress.update(static_cast<long>(e.history().size()), status);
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
