// `anv1 flappy compare`: the paper's first experiment, ANv1 (3-50-1) against the Batchu 2017 baseline
// (3-7-1) over several seeds, with the ratio of their normalized scores.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "anv1/core/files.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/plot.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "cli.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"
#include "magnitude_column.hpp"
#include "mpi_run.hpp"
#include "run_folder.hpp"
#include "statistics.hpp"
#include "summary.hpp"

namespace anv1::cli {

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kNumAlgos = 2;  // the ANv side, then the baseline

// The ANv side's strategy (--algo), and its name: the prefix of its summary keys, files and labels.
StrategyKind anv_side(const FlappyCompareOptions& o) {
  return o.algo == AnvKind::Anv2 ? StrategyKind::Anv2 : StrategyKind::Anv1;
}

// One training run per (seed, algorithm), seed-major: runs[2 s] is the ANv side, runs[2 s + 1] the baseline.
struct CompareRun {
  FlappyTrainOptions options;
  FlappyRun settings;
};

// Every run's settings, validated: nothing is run or written before all of them pass.
std::vector<CompareRun> compare_runs(const FlappyCompareOptions& o) {
  require_in("--seeds", o.seeds, 1, kFlappyMaxSeeds);  // only the CLI has a number of seeds
  require_seed_range(o.first_seed, o.seeds);
  std::vector<CompareRun> runs;
  for (int s = 0; s < o.seeds; ++s)
    for (StrategyKind a : {anv_side(o), StrategyKind::Batchu}) {
      FlappyTrainOptions t;
      t.algo = a;
      static_cast<Anv2Settings&>(t) = o;  // every ANv2 setting, whatever joins Anv2Settings later
      t.pop = o.pop;
      t.hidden = paper_hidden(a);
      t.generations = o.generations;
      t.seed = o.first_seed + static_cast<std::uint64_t>(s);
      t.max_frames = o.max_frames;
      t.mutation_magnitude = o.anv1_mutation_magnitude;
      t.init_scale = o.anv1_init_scale;
      t.resistance_floor = o.anv1_resistance_floor;
      t.adaptive_magnitude = o.anv1_adaptive_magnitude;
      t.magnitude_min = o.anv1_magnitude_min;
      t.magnitude_max = o.anv1_magnitude_max;
      t.crossover = o.baseline_crossover;
      runs.push_back({t, flappy_run(t, 1)});  // one thread per run; the runs share the pool
    }
  return runs;
}

// Pipes a run's best bird must pass to count as having learned the game: 50 is far past the first-pipe
// trap (a trapped run's best passes a handful), 200 is a bird that flies on with the pipes.
constexpr int kCapablePipes[] = {50, 200};

// summary.json's "learning" entry of one algorithm (runs algo, algo + kNumAlgos, ...: seed order), from
// the best_pipes metric of every generation.
nlohmann::json learning_of(const std::vector<std::vector<GenerationRecord>>& histories, std::size_t algo) {
  std::vector<std::vector<double>> best_pipes;
  std::vector<double> last;
  for (std::size_t i = algo; i < histories.size(); i += kNumAlgos) {
    std::vector<double> run;
    for (const GenerationRecord& r : histories[i]) run.push_back(metric(r, "best_pipes"));
    last.push_back(run.back());
    best_pipes.push_back(std::move(run));
  }
  nlohmann::json fraction, to_capable, at_last;
  for (int t : kCapablePipes) {
    const LearningStats s = learning_stats(best_pipes, t);
    const std::string key = std::to_string(t);
    fraction[key] = s.capable_fraction;
    at_last[key] = s.capable_at_last_generation;
    nlohmann::json g = nlohmann::json::array();
    for (const std::optional<int>& x : s.generations_to_capable) g.push_back(x ? nlohmann::json(*x) : nlohmann::json(nullptr));
    to_capable[key] = g;
  }
  return {{"capable_fraction", fraction},
          {"generations_to_capable", to_capable},
          {"capable_at_last_generation", at_last},
          {"final_best_pipes_median", quantile(last, 0.5)}};
}

// Every run's history, seed-major as `runs`, and under --mpi where the work went (summary.json's "mpi").
struct CompareHistories {
  std::vector<std::vector<GenerationRecord>> histories;
  nlohmann::json mpi = nullptr;
};

// A run's unit in its folder: <algo>_seed<N> (.csv, .checkpoint.bin).
std::string unit_stem(const CompareRun& run) {
  return name_of(run.options.algo) + "_seed" + std::to_string(run.options.seed);
}

// One comparison run as a run unit of its own in `dir`, <algo>_seed<N>.csv and .checkpoint.bin, so that
// --resume continues an interrupted comparison where each run stopped (a finished run loads as finished).
// `mpi`: each generation spread over the ranks, on each rank's `threads`.
std::vector<GenerationRecord> run_one(const CompareRun& run, const fs::path& dir, bool mpi, int threads,
                                      std::vector<long long>* evaluations_per_rank) {
  std::unique_ptr<Strategy> strategy = run.settings.make_strategy();
  FlappyTask task(run.settings.game, strategy->shape());
  CommandTask evaluator(mpi, task, "flappy", nlohmann::json(run.options));
  EvolutionConfig ec = run.settings.evolution;
  if (mpi) ec.threads = threads;
  std::unique_ptr<Task> column;
  Evolution ev(*strategy, with_magnitude_column(evaluator.task(), *strategy, column), ec);
  UnitHooks hooks;
  hooks.csv_each_generation = false;
  run_unit(ev, UnitFiles::named(dir, unit_stem(run)), hooks);
  if (mpi && evaluations_per_rank) {
    const auto counts = evaluator.summary()["evaluations_per_rank"].get<std::vector<long long>>();
    evaluations_per_rank->resize(counts.size(), 0);
    for (std::size_t r = 0; r < counts.size(); ++r) (*evaluations_per_rank)[r] += counts[r];
  }
  return ev.history();
}

// Whether a run's unit in `dir` is finished: its CSV (written when the unit ends; a resume rewrites it
// at once, with the rows so far) holds every generation.
bool unit_finished(const CompareRun& run, const fs::path& dir) {
  const fs::path csv = dir / (unit_stem(run) + ".csv");
  if (!fs::exists(csv)) return false;
  const std::string text = read_file(csv);
  return std::count(text.begin(), text.end(), '\n') == 1 + run.settings.evolution.max_generations;
}

// The unfinished runs of a comparison as whole runs for the ranks (their indices in `order`), the ANv
// side's first: its 3-50-1 runs cost several times the baseline's 3-7-1, and handing out the longest
// first leaves the shortest to fill the end.
std::vector<WholeRun> whole_runs(const std::vector<CompareRun>& runs, const fs::path& dir,
                                 std::vector<std::size_t>& order) {
  order.clear();
  for (std::size_t side = 0; side < kNumAlgos; ++side)
    for (std::size_t i = side; i < runs.size(); i += kNumAlgos)
      if (!unit_finished(runs[i], dir)) order.push_back(i);
  std::vector<WholeRun> out;
  for (std::size_t i : order) {
    const std::string stem = unit_stem(runs[i]);
    out.push_back({"flappy-unit", {{"options", runs[i].options}}, {stem + ".csv", stem + ".checkpoint.bin"}});
  }
  return out;
}

// Runs (or finishes, or reads back) every run in `dir`. Without MPI the runs share the pool, one run per
// thread. With --mpi and at least as many runs as ranks, whole runs go to the ranks first (each rank its
// `threads` runs at a time), and are then read back here; with fewer runs than ranks they run one after
// another, each generation spread over the ranks. Results depend on none of this.
CompareHistories run_all(const FlappyCompareOptions& o, const std::vector<CompareRun>& runs, const fs::path& dir,
                         ThreadPool& pool, int threads) {
  CompareHistories out;
  out.histories.resize(runs.size());
  std::vector<std::size_t> order;
  const std::vector<WholeRun> jobs = o.mpi ? whole_runs(runs, dir, order) : std::vector<WholeRun>{};
  const bool whole = whole_runs_to_ranks(o.mpi, jobs.size());
  if (whole) {
    Progress progress("flappy compare", static_cast<long>(jobs.size()));
    long finished = 0;
    out.mpi = run_whole_runs(jobs, dir, threads, 1, [&](std::size_t k) {
      const CompareRun& r = runs[order[k]];
      progress.update(++finished, name_of(r.options.algo) + " seed " + std::to_string(r.options.seed) + " done");
    });
    progress.finish();
    per_command_run(out.mpi, order, runs.size());  // in `runs` order
  }
  std::atomic<long> finished{0};
  std::mutex progress_mutex;
  std::vector<long long> evaluations_per_rank;
  std::optional<Progress> progress;  // none while the finished runs are read back
  if (!whole) progress.emplace("flappy compare", static_cast<long>(runs.size()));
  const bool spread = o.mpi && !whole;
  pool.parallel_for(static_cast<int>(runs.size()), [&](int i) {
    const CompareRun& run = runs[static_cast<std::size_t>(i)];
    std::vector<long long> counts;
    out.histories[static_cast<std::size_t>(i)] = run_one(run, dir, spread, threads, &counts);
    std::lock_guard<std::mutex> lk(progress_mutex);
    evaluations_per_rank.resize(std::max(evaluations_per_rank.size(), counts.size()), 0);
    for (std::size_t r = 0; r < counts.size(); ++r) evaluations_per_rank[r] += counts[r];
    if (progress) progress->update(++finished, name_of(run.options.algo) + " seed " + std::to_string(run.options.seed) + " done");
  });
  if (progress) progress->finish();
  if (spread)
    out.mpi = {{"ranks", evaluations_per_rank.size()}, {"mode", "generations"}, {"evaluations_per_rank", evaluations_per_rank}};
  return out;
}

// compare.png: normalized score (mean fitness) per generation, median and inter-quartile band across seeds.
void save_compare_chart(const FlappyCompareOptions& o, const std::vector<std::vector<GenerationRecord>>& histories,
                        const fs::path& png) {
  plot::LineChart chart;
  chart.title = "Flappy Bird: normalized score, median and 25-75% over " + std::to_string(o.seeds) + " seeds";
  chart.xlabel = "generation";
  chart.ylabel = "normalized score (mean fitness)";
  chart.log_y = true;
  for (std::size_t a = 0; a < kNumAlgos; ++a) {
    plot::Series s;
    s.label = a == 0 ? (o.algo == AnvKind::Anv2 ? "ANv2 3-50-1" : "ANv1 3-50-1") : "Batchu 3-7-1";
    s.color = plot::palette(static_cast<int>(a));
    for (int g = 0; g < o.generations; ++g) {
      std::vector<double> v;
      for (std::size_t i = a; i < histories.size(); i += kNumAlgos) v.push_back(histories[i][static_cast<std::size_t>(g)].mean);
      s.x.push_back(g);
      s.y.push_back(quantile(v, 0.5));
      s.lo.push_back(quantile(v, 0.25));
      s.hi.push_back(quantile(v, 0.75));
    }
    chart.series.push_back(s);
  }
  plot::save(chart, png.string());
}

// summary.json's results: the ratio and its statistics, per seed, and how often the runs learned.
nlohmann::json compare_results(const FlappyCompareOptions& o, const std::vector<CompareRun>& runs,
                               const std::vector<std::vector<GenerationRecord>>& histories) {
  nlohmann::json per_seed = nlohmann::json::array();
  std::vector<double> ratios, finals[2];
  // Context for a noisy statistic (the final generation is one game on one pipe sequence per run):
  // the ratio of each seed's normalized scores averaged over all generations.
  std::vector<double> ratios_all_generations;
  const std::string ours = name_of(o.algo);  // "anv1" or "anv2": the ANv side's keys
  const std::string ours_title = o.algo == AnvKind::Anv2 ? "ANv2" : "ANv1";
  const auto last = static_cast<std::size_t>(o.generations - 1);
  for (int s = 0; s < o.seeds; ++s) {
    const auto& h_anv1 = histories[static_cast<std::size_t>(2 * s)];
    const auto& h_base = histories[static_cast<std::size_t>(2 * s + 1)];
    const double fa = h_anv1[last].mean, fb = h_base[last].mean;
    const double r = fa / fb;  // fb >= 1: every bird lives at least one frame
    ratios.push_back(r);
    finals[0].push_back(fa);
    finals[1].push_back(fb);
    double mean_a = 0, mean_b = 0;
    for (const auto& r2 : h_anv1) mean_a += r2.mean / static_cast<double>(h_anv1.size());
    for (const auto& r2 : h_base) mean_b += r2.mean / static_cast<double>(h_base.size());
    ratios_all_generations.push_back(mean_a / mean_b);
    per_seed.push_back({{"seed", runs[static_cast<std::size_t>(2 * s)].options.seed},
                        {ours + "_final_normalized_score", fa},
                        {"batchu_final_normalized_score", fb},
                        {"ratio", r},
                        {ours + "_final_best_pipes", metric(h_anv1[last], "best_pipes")},
                        {"batchu_final_best_pipes", metric(h_base[last], "best_pipes")},
                        {ours + "_mean_over_generations", mean_a},
                        {"batchu_mean_over_generations", mean_b}});
  }
  double seconds = 0;
  for (const auto& h : histories) seconds += evaluation_seconds(h);
  const double ratio = quantile(ratios, 0.5);
  const std::pair<double, double> boot = bootstrap_median_interval(ratios, 0.05, 0.95, 10000, 0xb007);
  const double seeds_anv1_ahead =
      static_cast<double>(std::count_if(ratios.begin(), ratios.end(), [](double r) { return r > 1.0; })) / ratios.size();
  // The paper's claim is about its own experiment's size; a smaller comparison (a smoke test, one seed,
  // a population of 2) neither meets nor misses it.
  const bool assessed = o.seeds >= kClaimMinSeeds && o.pop >= kClaimMinPop && o.generations >= kClaimMinGenerations;
  const nlohmann::json claim_met = assessed ? nlohmann::json(ratio >= 1.7) : nlohmann::json(nullptr);
  const std::string assessment =
      assessed ? "assessed: at least " + std::to_string(kClaimMinSeeds) + " seeds, population " +
                     std::to_string(kClaimMinPop) + ", " + std::to_string(kClaimMinGenerations) + " generations"
               : "not assessed: " + std::to_string(o.seeds) + " seed(s), population " + std::to_string(o.pop) + ", " +
                     std::to_string(o.generations) + " generations; the claim needs at least " +
                     std::to_string(kClaimMinSeeds) + " seeds, population " + std::to_string(kClaimMinPop) + " and " +
                     std::to_string(kClaimMinGenerations) + " generations (the paper's experiment)";
  std::vector<std::uint64_t> seeds;
  for (int s = 0; s < o.seeds; ++s) seeds.push_back(runs[static_cast<std::size_t>(2 * s)].options.seed);
  const nlohmann::json learning = {
      {ours, learning_of(histories, 0)},
      {"batchu", learning_of(histories, 1)},
      {"seeds", seeds},
      {"definition",
       "per algorithm, from the best bird's pipes passed (best_pipes) in each generation of each seed's run; keys "
       "\"50\" and \"200\" are the thresholds in pipes. capable_fraction: share of seeds whose best bird passed >= "
       "the threshold in any generation; generations_to_capable: per seed (in the order of \"seeds\"), the first "
       "such generation (0-based, as in the CSVs) or null; capable_at_last_generation: share of seeds whose last "
       "generation's best bird passed >= the threshold; final_best_pipes_median: median over seeds of the last "
       "generation's best pipes"}};
  return {
      {"ratio", ratio},
      {"ratio_definition",
       "median over seeds of (" + ours_title + " / baseline) normalized score (mean fitness) at the final generation"},
      {"paper_claim", "ratio >= 1.7 (the paper reports 1.7x to 7.1x)"},
      {"claim_met", claim_met},
      {"claim_assessed", assessed},
      {"claim_assessment", assessment},
      {"ratio_min", *std::min_element(ratios.begin(), ratios.end())},
      {"ratio_max", *std::max_element(ratios.begin(), ratios.end())},
      {"ratio_over_all_generations", quantile(ratios_all_generations, 0.5)},
      {"ratio_over_all_generations_definition",
       "median over seeds of (" + ours_title + " / baseline) normalized score averaged over all generations"},
      {"fraction_of_seeds_" + ours + "_ahead", seeds_anv1_ahead},
      {"ratio_bootstrap_5_95", {boot.first, boot.second}},
      {"ratio_bootstrap_definition",
       "5th and 95th percentiles of the median ratio over 10000 resamples (with replacement) of the per-seed "
       "ratios: how far the statistic could move with another draw of as many seeds"},
      {ours + "_final_normalized_score_median", quantile(finals[0], 0.5)},
      {"batchu_final_normalized_score_median", quantile(finals[1], 0.5)},
      {"per_seed", per_seed},
      {"learning", learning},
      {"generations", o.generations},
      {"max_frames", o.max_frames},
      {"baseline_crossover", o.baseline_crossover},
      {"evaluation_seconds", seconds}};
}

}  // namespace

void check_flappy_compare(const FlappyCompareOptions& o) { (void)compare_runs(o); }

void run_compare_unit(const nlohmann::json& spec, const fs::path& dir) {
  CompareRun run;
  run.options = spec.at("options").get<FlappyTrainOptions>();
  run.settings = flappy_run(run.options, 1);
  (void)run_one(run, dir, false, 1, nullptr);
}

nlohmann::json run_flappy_compare(const FlappyCompareOptions& given) {
  const OpenedRun<FlappyCompareOptions> opened =
      open_run(flappy_compare_table(), "flappy compare", given, {kFlappyCompareKeysAddedLater, {}, {}});
  const FlappyCompareOptions& o = opened.options;
  const std::vector<CompareRun> runs = compare_runs(o);
  if (o.mpi && !mpi_lead(o.threads)) return nullptr;  // a worker rank: served rank 0, done
  const int threads = resolve_threads(o.threads);
  ThreadPool pool(o.mpi ? 1 : std::min<int>(threads, static_cast<int>(runs.size())));
  nlohmann::json config = o;
  config["command"] = "flappy compare";
  config["anv1_hidden"] = paper_hidden(anv_side(o));
  config["batchu_hidden"] = paper_hidden(StrategyKind::Batchu);
  const RunFolder folder = RunFolder::for_run(opened.resumed, o.out, config);
  const fs::path& dir = folder.dir;
  if (o.mpi) mpi_note_run_folder(dir.string());
  const CompareHistories h = run_all(o, runs, dir, pool, threads);
  save_compare_chart(o, h.histories, dir / "compare.png");

  std::vector<std::uint64_t> seeds;
  for (int s = 0; s < o.seeds; ++s) seeds.push_back(runs[static_cast<std::size_t>(2 * s)].options.seed);
  nlohmann::json summary = summary_header({"flappy compare", seeds, o.pop, o.mpi ? threads : pool.size(), h.mpi});
  summary.update(compare_results(o, runs, h.histories));
  write_json(dir / "summary.json", summary);
  const char* claim = !summary["claim_assessed"].get<bool>() ? "not assessed"
                      : summary["claim_met"].get<bool>()      ? "met"
                                                              : "missed";
  std::fprintf(stderr, "ratio %.4g (claim %s); final normalized score medians %s %.4g, baseline %.4g; %s\n",
               summary["ratio"].get<double>(), claim, o.algo == AnvKind::Anv2 ? "ANv2" : "ANv1",
               summary[name_of(o.algo) + "_final_normalized_score_median"].get<double>(),
               summary["batchu_final_normalized_score_median"].get<double>(), dir.string().c_str());
  print_result(o.quiet, summary);
  return summary;
}

}  // namespace anv1::cli
