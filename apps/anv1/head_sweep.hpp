#pragma once
/// \file `--seeds N --first-seed S` on center and track: N runs of the command, seeds S .. S+N-1, each a
/// run folder of its own (DIR/seed<k>: config.json, generations.csv, checkpoint.bin, champion.genome,
/// summary.json, learning_curve.png), then DIR/summary.json, DIR/sweep.csv and DIR/sweep.png over them.
/// `--resume DIR` continues each run: a finished one is read back, a started one (or a finished one whose
/// --generations the resume raises) continues from its checkpoint, the others start. Under --mpi at least as many unfinished runs as ranks go to the ranks
/// whole; fewer run one after another, each generation spread. The numbers are those of the runs made
/// one by one without MPI.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "mpi_run.hpp"
#include "option_table.hpp"
#include "run_folder.hpp"
#include "summary.hpp"

namespace anv1::cli {

/// Most runs in one sweep.
inline constexpr int kMaxSweepSeeds = 1000;

/// A head command's sweep settings (center and track derive from it beside HeadOptions).
struct SeedSweep {
  int seeds = 0;                 ///< --seeds: 0 = no sweep, the one run of --seed
  std::uint64_t first_seed = 1;  ///< --first-seed: the first run's seed (the others follow it)
};

/// The table row of --seeds or --first-seed.
template <class O>
OptionSpec<O> sweep_option(const std::string& flag) {
  if (flag == "--seeds")
    return option<O>(flag, "seeds", &O::seeds,
                     "Sweep: this many runs, seeds --first-seed onwards, each in DIR/seed<k> (0: one run of --seed)");
  return option<O>("--first-seed", "first_seed", &O::first_seed, "Seed of a sweep's first run (with --seeds)");
}

/// Refuses (UsageError) --seeds outside 0..kMaxSweepSeeds, --seed with --seeds (a sweep's seeds come from
/// --first-seed), --first-seed without --seeds, and a seed range past 2^64.
void check_sweep(const SeedSweep& s, const std::set<std::string>& given);

/// The folder of the sweep's run of `seed`, relative to the sweep's folder.
std::string sweep_run_folder(std::uint64_t seed);

/// What a sweep's report takes from each run's summary.json beside seed, converged and generations
/// (numbers: their medians join the sweep's summary).
using SweepRow = std::function<nlohmann::json(const nlohmann::json& run_summary)>;

/// The sweep's results over every run's summary.json: writes DIR/summary.json (`header` then the per-run
/// rows and their medians), DIR/sweep.csv and DIR/sweep.png, prints the closing line; returns the summary.
nlohmann::json finish_sweep(const std::string& command, const std::filesystem::path& dir, const SeedSweep& sweep,
                            nlohmann::json header, const SweepRow& row);

/// Runs the sweep of `opened` (check_sweep'd, o.seeds > 0): `run_one` is the command's single run, `kind`
/// its whole-run kind for the ranks ("center-run", "track-run").
template <class O>
nlohmann::json run_sweep(const OpenedRun<O>& opened, const std::string& command, const std::string& kind,
                         const std::function<nlohmann::json(const O&)>& run_one, int threads, const SweepRow& row) {
  namespace fs = std::filesystem;
  const O& o = opened.options;
  nlohmann::json config = o;
  config["command"] = command;
  const RunFolder folder = RunFolder::for_run(opened.resumed, o.out, config);
  const fs::path& dir = folder.dir;
  if (o.mpi) mpi_note_run_folder(dir.string());
  // Each run: the sweep's options with its own seed and folder; its flags are the sweep's but those that
  // only the sweep has.
  std::vector<O> runs;
  std::vector<std::size_t> todo;
  for (int k = 0; k < o.seeds; ++k) {
    O c = o;
    c.seeds = 0;
    c.seed = o.first_seed + static_cast<std::uint64_t>(k);
    c.out = (dir / sweep_run_folder(c.seed)).string();
    c.resume = resume_if_started(c.out);
    c.quiet = true;
    c.mpi = false;
    c.sweep = dir.string();
    for (const char* f : {"--seeds", "--first-seed", "--seed", "--out", "--resume"}) c.given.erase(f);
    if (!finished_under(c.out, o.generations)) todo.push_back(runs.size());
    runs.push_back(c);
  }
  Progress progress(command + " sweep", static_cast<long>(todo.size()));
  long finished = 0;
  nlohmann::json mpi = nullptr;
  if (whole_runs_to_ranks(o.mpi, todo.size())) {
    std::vector<WholeRun> whole;
    for (std::size_t i : todo) whole.push_back(folder_whole_run(kind, runs[i], sweep_run_folder(runs[i].seed)));
    mpi = run_whole_runs(whole, dir, threads, threads, [&](std::size_t k) {
      progress.update(++finished, "seed " + std::to_string(runs[todo[k]].seed) + " done");
    });
    per_command_run(mpi, todo, runs.size());  // per seed
  } else {
    for (std::size_t i : todo) {
      O c = runs[i];
      c.mpi = o.mpi;  // each generation spread, when there are more ranks than runs
      const nlohmann::json s = run_one(c);
      if (o.mpi && mpi.is_null()) mpi = {{"mode", "generations"}, {"ranks", s.at("mpi").at("ranks")}};
      progress.update(++finished, "seed " + std::to_string(c.seed) + " done");
    }
  }
  progress.finish();
  std::vector<std::uint64_t> seeds;
  for (const O& c : runs) seeds.push_back(c.seed);
  return finish_sweep(command, dir, o, summary_header({command, seeds, o.pop, threads, mpi}), row);
}

}  // namespace anv1::cli
