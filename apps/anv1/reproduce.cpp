// `anv1 reproduce`: the paper's experiments on the embedded defaults, in one folder with a report.
//   flappy/   the Flappy comparison, ANv1 vs the Batchu baseline (anv1 flappy compare)
//   center/   the 9 object-centering experiments: 3 starts x 3 seeds, LocNet in the loop (anv1 center)
//   report.md, summary.json, center_generations.png
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "anv1/core/files.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/plot.hpp"
#include "center.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "enums.hpp"
#include "flappy.hpp"
#include "mpi_run.hpp"
#include "run_folder.hpp"
#include "summary.hpp"

namespace anv1::cli {

namespace {

struct ReproduceOptions {
  std::string out;
  std::string resume;  ///< continue in this folder: finished experiments are kept, the others resume
  std::set<std::string> given;  ///< flags given on the command line: with --resume, a setting given is checked
  bool quiet = false;
  std::uint64_t seed = 1;
  int threads = 0;
  int flappy_seeds = 10;
  int flappy_generations = 75;
  int center_seeds = 3;
  bool skip_flappy = false;
  bool skip_center = false;
  Perception perception = Perception::LocNet;
  bool mpi = false;  ///< --mpi: every experiment's generations spread over the ranks (not in config.json)
};
// The checks of every experiment's settings, before the first is run or anything written.
void check_reproduce(const ReproduceOptions& o);

const OptionTable<ReproduceOptions>& reproduce_table() {
  using O = ReproduceOptions;
  static const OptionTable<O> table(
      {option<O>("--out", "", &O::out, "Folder for the report and every run"),
       option<O>("--resume", "", &O::resume,
                 "Continue in this folder: finished experiments are kept, the others continue from their checkpoints"),
       option<O>("--seed", "seed", &O::seed, "Random seed; the same seed gives the same run"),
       threads_option<O>(&O::threads).field("EvolutionConfig.threads").field("ThreadPool.threads"),
       option<O>("--seeds", "flappy_seeds", &O::flappy_seeds, "Flappy comparison seeds"),
       option<O>("--generations", "flappy_generations", &O::flappy_generations, "Flappy generations per run")
           .field("EvolutionConfig.max_generations"),
       option<O>("--center-seeds", "center_seeds", &O::center_seeds, "Centering seeds per start (3 starts)"),
       option<O>("--perception", "perception", &O::perception, "Centering perception: locnet (the paper) or oracle"),
       option<O>("--skip-flappy", "", &O::skip_flappy, "Only the centering experiments"),
       option<O>("--skip-center", "", &O::skip_center, "Only the Flappy comparison"), quiet_option<O>(&O::quiet),
       mpi_option<O>(&O::mpi)},
      check_reproduce);
  return table;
}

void to_json(nlohmann::json& j, const ReproduceOptions& o) { reproduce_table().write(j, o); }
void from_json(const nlohmann::json& j, ReproduceOptions& o) { reproduce_table().read(j, o); }

// The experiments' options; `start` and `k` pick one centering run.
FlappyCompareOptions flappy_options(const ReproduceOptions& o, const std::filesystem::path& dir) {
  FlappyCompareOptions f;
  f.seeds = o.flappy_seeds;  // --seeds: compare's check names the same flag
  f.generations = o.flappy_generations;
  f.first_seed = o.seed;
  f.threads = o.threads;
  f.out = (dir / "flappy").string();
  f.quiet = true;
  f.mpi = o.mpi;
  return f;
}
CenterOptions center_options(const ReproduceOptions& o, StartSide start, int k, const std::filesystem::path& dir) {
  CenterOptions c;
  c.start = start;
  c.seed = o.seed + static_cast<std::uint64_t>(k);
  c.threads = o.threads;
  c.perception = o.perception;
  c.out = (dir / (name_of(start) + "_seed" + std::to_string(c.seed))).string();
  c.quiet = true;
  c.mpi = o.mpi;
  return c;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// How often the runs learned the game (summary.json's "learning"): the ratio alone hides runs whose best
// bird never leaves the first pipes.
void flappy_learning_table(const nlohmann::json& learning, std::ostream& md) {
  const nlohmann::json& a = learning["anv1"];
  const nlohmann::json& b = learning["batchu"];
  const auto seeds = static_cast<double>(learning["seeds"].size());
  auto share = [&](const nlohmann::json& v) {
    return fmt("%.0f%%", 100.0 * v.get<double>()) + fmt(" (%.0f", v.get<double>() * seeds) + fmt(" of %.0f)", seeds);
  };
  auto firsts = [](const nlohmann::json& gens) {
    std::string s;
    for (const auto& g : gens) s += (s.empty() ? "" : ", ") + (g.is_null() ? std::string("-") : std::to_string(g.get<int>()));
    return s;
  };
  md << "How often a run learned the game (share of seeds; the best bird of a generation):\n\n"
     << "| | ANv1 | baseline |\n|---|---|---|\n";
  for (const char* t : {"50", "200"})
    md << "| passed >= " << t << " pipes in some generation | " << share(a["capable_fraction"][t]) << " | "
       << share(b["capable_fraction"][t]) << " |\n";
  for (const char* t : {"50", "200"})
    md << "| passed >= " << t << " pipes in the last generation | " << share(a["capable_at_last_generation"][t])
       << " | " << share(b["capable_at_last_generation"][t]) << " |\n";
  md << "| median best pipes, last generation | " << fmt("%g", a["final_best_pipes_median"].get<double>()) << " | "
     << fmt("%g", b["final_best_pipes_median"].get<double>()) << " |\n"
     << "| first generation >= 50 pipes, seeds " << firsts(learning["seeds"]) << " | "
     << firsts(a["generations_to_capable"]["50"]) << " | " << firsts(b["generations_to_capable"]["50"]) << " |\n\n";
}

nlohmann::json run_center_suite(const ReproduceOptions& o, const std::filesystem::path& dir, std::ostream& md) {
  nlohmann::json runs = nlohmann::json::array();
  std::vector<std::string> labels;
  std::vector<double> gens;
  std::vector<plot::Rgb> colors;
  int converged = 0, within5 = 0, total = 0;
  const StartSide sides[] = {StartSide::Left, StartSide::Center, StartSide::Right};  // the paper's (1-DOF)
  // --mpi with at least as many runs as ranks: the unfinished runs go to the ranks whole first, and the
  // loop below reads them back; otherwise the loop runs them, each generation spread.
  std::vector<WholeRun> unfinished;
  for (StartSide side : sides)
    for (int k = 0; k < o.center_seeds; ++k) {
      const CenterOptions c = center_options(o, side, k, dir);
      if (!finished_under(c.out, c.generations))
        unfinished.push_back(folder_whole_run("center-run", c, std::filesystem::path(c.out).filename().string()));
    }
  const bool whole = whole_runs_to_ranks(o.mpi, unfinished.size());
  nlohmann::json mpi = nullptr;
  if (whole) {
    Progress progress("center", static_cast<long>(unfinished.size()));
    long finished = 0;
    const int threads = resolve_threads(o.threads);
    mpi = run_whole_runs(unfinished, dir, threads, threads, [&](std::size_t) { progress.update(++finished); });
    progress.finish();
  }
  Progress progress("center", 3L * o.center_seeds);
  for (StartSide side : sides) {
    const std::string start = name_of(side);
    for (int k = 0; k < o.center_seeds; ++k) {
      CenterOptions c = center_options(o, side, k, dir);
      if (whole) c.mpi = false;  // every run is finished: read back here
      // On --resume a started run continues (a finished one is kept); the others start.
      c.resume = resume_if_started(c.out);
      nlohmann::json s = run_center(c);
      const bool conv = s["converged"].get<bool>();
      const int g = s["generations"].get<int>();
      converged += conv;
      within5 += conv && g <= 5;
      ++total;
      labels.push_back(start + " s" + std::to_string(c.seed));
      gens.push_back(conv ? g : std::nan(""));
      colors.push_back(plot::palette(start[0] == 'l' ? 0 : start[0] == 'c' ? 2 : 3));
      runs.push_back({{"start", start},
                      {"seed", c.seed},
                      {"converged", conv},
                      {"generations", g},
                      {"closing_check_all_centered", s.value("closing_check_all_centered", false)},
                      {"closing_check", s.value("closing_check", nlohmann::json::object())},
                      {"folder", c.out}});
      progress.update(total, start + " seed " + std::to_string(c.seed) + ": " + std::to_string(g));
    }
  }
  progress.finish();
  plot::BarChart chart;
  chart.title = "Object centering: generations to convergence (7 of 15 at 500), LocNet in the loop";
  chart.ylabel = "generations";
  chart.labels = labels;
  chart.values = gens;
  chart.colors = colors;
  chart.reference = 5;
  chart.reference_label = "5 generations";
  plot::save(chart, (dir.parent_path() / "center_generations.png").string());

  // The distribution of generations to convergence (the paper's figure counts experiments per value).
  int longest = 0;
  for (double g : gens)
    if (std::isfinite(g)) longest = std::max(longest, static_cast<int>(g));
  plot::BarChart hist;
  hist.title = "Generations to convergence over " + std::to_string(total) + " experiments";
  hist.ylabel = "experiments";
  std::vector<int> counts(static_cast<std::size_t>(longest) + 1, 0);
  int failed = 0;
  for (double g : gens) {
    if (std::isfinite(g)) ++counts[static_cast<std::size_t>(g)];
    else ++failed;
  }
  for (int g = 1; g <= longest; ++g) {
    hist.labels.push_back(std::to_string(g));
    hist.values.push_back(counts[static_cast<std::size_t>(g)]);
  }
  if (failed) {
    hist.labels.push_back("not converged");
    hist.values.push_back(failed);
  }
  plot::save(hist, (dir.parent_path() / "center_histogram.png").string());
  nlohmann::json distribution = nlohmann::json::object();
  for (int g = 1; g <= longest; ++g)
    if (counts[static_cast<std::size_t>(g)]) distribution[std::to_string(g)] = counts[static_cast<std::size_t>(g)];
  if (failed) distribution["not_converged"] = failed;

  md << "## Object centering (simulated NAO head, LocNet in the loop)\n\n"
     << "Population 15, control net 10-10-3, 5 perceive-act steps per individual, +100 per correct action; "
     << "converged when 7 of the 15 score 500. Paper: 9/9 converged, all but one within 5 generations.\n\n"
     << "Measured: **" << converged << "/" << total << " converged, " << within5 << " within 5 generations.**\n\n"
     << "![generations to convergence](center_generations.png)\n\n"
     << "![distribution](center_histogram.png)\n\n"
     << "| start | seed | converged | generations | champion centres from left / center / right |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    std::string check;
    for (const char* s : {"left", "center", "right"}) {
      const auto& c = r["closing_check"];
      check += (c.contains(s) && c[s]["centered"].get<bool>()) ? "yes" : "no";
      if (s[0] != 'r') check += " / ";
    }
    md << "| " << r["start"].get<std::string>() << " | " << r["seed"].get<std::uint64_t>() << " | "
       << (r["converged"].get<bool>() ? "yes" : "no") << " | " << r["generations"].get<int>() << " | " << check
       << " |\n";
  }
  md << "\n";
  return {{"experiments", runs}, {"converged", converged},       {"within_5", within5},
          {"total", total},      {"distribution", distribution}, {"mpi", mpi}};
}

void check_reproduce(const ReproduceOptions& o) {
  if (o.skip_flappy && o.skip_center)
    throw UsageError("--skip-flappy with --skip-center leaves no experiment to run; give at most one");
  check_flappy_compare(flappy_options(o, o.out));
  require_at_least("--center-seeds", o.center_seeds, 1);
  check_center(center_options(o, StartSide::Left, 0, o.out));
}

void run_reproduce(const ReproduceOptions& given) {
  namespace fs = std::filesystem;
  const OpenedRun<ReproduceOptions> opened = open_run(reproduce_table(), "reproduce", given);
  const ReproduceOptions& o = opened.options;
  const std::optional<RunFolder>& resumed = opened.resumed;
  check_reproduce(o);
  if (o.mpi && !mpi_lead(o.threads)) return;  // a worker rank: served rank 0, done
  nlohmann::json config = o;
  config["command"] = "reproduce";
  const RunFolder folder = RunFolder::for_run(resumed, o.out, config);
  const fs::path& dir = folder.dir;
  if (o.mpi) mpi_note_run_folder(dir.string());
  std::ostringstream md;
  md << "# anv1 reproduce: the experiments of Aly & Dugan\n\n"
     << "anv1 " << version() << "; seed " << o.seed << ". Every number below was measured by this run; "
     << "the folders beside this report hold the CSVs, checkpoints and champions.\n\n";
  nlohmann::json summary = summary_header({"reproduce", {o.seed}, nullptr, resolve_threads(o.threads), nullptr});
  if (!o.skip_flappy) {
    FlappyCompareOptions f = flappy_options(o, dir);
    if (resumed && fs::exists(fs::path(f.out) / "config.json")) f.resume = f.out;  // started: continue it
    nlohmann::json fs_ = run_flappy_compare(f);
    summary["flappy"] = fs_;
    md << "## Flappy Bird: ANv1 against the Batchu 2017 baseline\n\n"
       << "ANv1 3-50-1, baseline 3-7-1, population 50, " << o.flappy_generations << " generations, "
       << o.flappy_seeds << " seeds. Paper: ANv1's normalized generational score 1.7x to 7.1x the baseline's.\n\n"
       << "Measured: median ratio at the final generation **" << fmt("%.2f", fs_.value("ratio", 0.0)) << "x**; the paper's claim "
       << fs_.value("claim_assessment", std::string()) << ".\n\n"
       << "![normalized score per generation](flappy/compare.png)\n\n";
    flappy_learning_table(fs_["learning"], md);
  }
  if (!o.skip_center) {
    fs::create_directories(dir / "center");
    summary["center"] = run_center_suite(o, dir / "center", md);
  }
  atomic_write_file(dir / "report.md", md.str());
  write_json(dir / "summary.json", summary);
  std::fprintf(stderr, "%sreport: %s\n", md.str().c_str(), (dir / "report.md").string().c_str());
  print_result(o.quiet, summary);
}

}  // namespace

void setup_reproduce(CLI::App& root) {
  add_table_command<ReproduceOptions>(root, "reproduce",
                                      "Run the paper's experiments (Flappy comparison, 9 centering runs) and write a "
                                      "report",
                                      reproduce_table(), run_reproduce);
}

}  // namespace anv1::cli
