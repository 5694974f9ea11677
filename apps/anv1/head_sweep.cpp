// The seed sweep of center and track: checks, and the sweep's summary, CSV and chart over its runs.
#include "head_sweep.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "anv1/core/files.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/plot.hpp"
#include "cli.hpp"
#include "statistics.hpp"
#include "summary.hpp"

namespace anv1::cli {

namespace fs = std::filesystem;

void check_sweep(const SeedSweep& s, const std::set<std::string>& given) {
  require_in("--seeds", s.seeds, 0, kMaxSweepSeeds);
  if (s.seeds > 0 && given.count("--seed"))
    throw UsageError("--seed with --seeds: a sweep's seeds are --first-seed onwards; give --first-seed instead");
  if (s.seeds == 0 && given.count("--first-seed"))
    throw UsageError("--first-seed needs --seeds N (a sweep); a single run takes --seed");
  if (s.seeds > 0) require_seed_range(s.first_seed, s.seeds);
}

std::string sweep_run_folder(std::uint64_t seed) { return "seed" + std::to_string(seed); }

nlohmann::json finish_sweep(const std::string& command, const fs::path& dir, const SeedSweep& sweep,
                            nlohmann::json header, const SweepRow& row) {
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> converged_generations;
  std::map<std::string, std::vector<double>> numbers;  // per row key, over the runs
  std::vector<std::string> keys;
  plot::BarChart chart;
  int converged = 0;
  for (int k = 0; k < sweep.seeds; ++k) {
    const std::uint64_t seed = sweep.first_seed + static_cast<std::uint64_t>(k);
    const std::string folder = sweep_run_folder(seed);
    const nlohmann::json s = read_json(dir / folder / "summary.json");
    const bool conv = s.at("converged").get<bool>();
    const int generations = s.at("generations").get<int>();
    nlohmann::json r = {{"seed", seed}, {"converged", conv}, {"generations", generations}};
    const nlohmann::json extra = row(s);
    for (const auto& item : extra.items()) {
      r[item.key()] = item.value();
      if (item.value().is_number()) {
        if (!numbers.count(item.key())) keys.push_back(item.key());
        numbers[item.key()].push_back(item.value().get<double>());
      }
    }
    r["folder"] = folder;
    converged += conv;
    if (conv) converged_generations.push_back(generations);
    chart.labels.push_back("s" + std::to_string(seed));
    chart.values.push_back(conv ? generations : std::nan(""));
    rows.push_back(r);
  }
  nlohmann::json& summary = header;
  summary["sweep"] = {{"seeds", sweep.seeds}, {"first_seed", sweep.first_seed}};
  summary["runs"] = rows;
  summary["converged"] = converged;
  summary["converged_fraction"] = static_cast<double>(converged) / sweep.seeds;
  summary["converged_generations_median"] =
      converged_generations.empty() ? nlohmann::json(nullptr) : nlohmann::json(quantile(converged_generations, 0.5));
  for (const std::string& key : keys) summary[key + "_median"] = quantile(numbers[key], 0.5);
  summary["definition"] =
      "runs: one per seed, from each run's summary.json in its folder; converged_generations_median: over the "
      "runs that converged; <key>_median: over every run";
  write_json(dir / "summary.json", summary);

  std::ostringstream csv;
  csv << "seed,converged,generations";
  for (const std::string& key : keys) csv << "," << key;
  csv << "\n";
  for (const nlohmann::json& r : rows) {
    csv << r["seed"].get<std::uint64_t>() << "," << (r["converged"].get<bool>() ? 1 : 0) << ","
        << r["generations"].get<int>();
    for (const std::string& key : keys) csv << "," << format_number(r[key].get<double>());
    csv << "\n";
  }
  atomic_write_file(dir / "sweep.csv", csv.str());

  chart.title = "anv1 " + command + ": generations to convergence per seed (" + std::to_string(converged) + " of " +
                std::to_string(sweep.seeds) + " converged)";
  chart.ylabel = "generations";
  plot::save(chart, (dir / "sweep.png").string());
  std::fprintf(stderr, "%d of %d runs converged; %s\n", converged, sweep.seeds, dir.string().c_str());
  return summary;
}

}  // namespace anv1::cli
