// `anv1 flappy train | play | compare`: the paper's first experiment, ANv1 against the Batchu 2017
// baseline on Flappy Bird (Box2D).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "anv1/env/flappy_game.hpp"
#include "anv1/env/flappy_render.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/batchu_strategy.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/plot.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "flappy.hpp"
#include "run_folder.hpp"

namespace anv1::cli {

namespace {

namespace fs = std::filesystem;

/// Hidden neurons the paper uses: 50 for ANv1, 7 for the baseline.
int paper_hidden(const std::string& algo) { return algo == "anv1" ? 50 : 7; }

using TrainOptions = FlappyTrainOptions;

void validate(const TrainOptions& o) {
  if (o.algo != "anv1" && o.algo != "batchu") throw UsageError("--algo must be anv1 or batchu, got '" + o.algo + "'");
  if (o.pop < 2 || o.pop > 100000) throw UsageError("--pop must be in 2..100000, got " + std::to_string(o.pop));
  if (o.hidden < 0 || o.hidden > 4096) throw UsageError("--hidden must be in 1..4096 (0 = the paper's), got " + std::to_string(o.hidden));
  if (o.generations < 1 || o.generations > 1000000)
    throw UsageError("--generations must be in 1..1000000, got " + std::to_string(o.generations));
  if (o.max_frames < 1 || o.max_frames > 100000000)
    throw UsageError("--max-frames must be in 1..100000000, got " + std::to_string(o.max_frames));
  if (!(o.mutation_magnitude >= 0.0 && o.mutation_magnitude <= 100.0))
    throw UsageError("--mutation-magnitude must be in [0, 100]");
  if (!(o.init_scale > 0.0 && o.init_scale <= 100.0)) throw UsageError("--init-scale must be in (0, 100]");
  if (o.crossover != "intended" && o.crossover != "aliased")
    throw UsageError("--crossover must be intended or aliased, got '" + o.crossover + "'");
}

nlohmann::json to_json(const TrainOptions& o, const FlappyConfig& game) {
  return {{"command", "flappy train"},
          {"algo", o.algo},
          {"pop", o.pop},
          {"hidden", o.hidden},
          {"generations", o.generations},
          {"seed", o.seed},
          {"max_frames", o.max_frames},
          {"mutation_magnitude", o.mutation_magnitude},
          {"init_scale", o.init_scale},
          {"resistance_floor", o.resistance_floor},
          {"crossover", o.crossover},
          {"network", MlpShape({3, o.hidden, 1}).describe()},
          {"game",
           {{"screen", {game.screen_width, game.screen_height}},
            {"ground_y", game.ground_y},
            {"pipe_gap", game.pipe_gap},
            {"gap_top_range", {game.gap_top_min, game.gap_top_max}},
            {"scroll_speed", game.scroll_speed},
            {"flap_velocity", game.flap_velocity},
            {"gravity", game.gravity},
            {"max_fall_velocity", game.max_fall_velocity},
            {"fitness_per_frame", game.fitness_per_frame},
            {"fitness_per_pipe", game.fitness_per_pipe},
            {"first_pipe_read_early", game.first_pipe_read_early},
            {"pixels_per_meter", game.pixels_per_meter},
            {"time_step", game.time_step}}}};
}

TrainOptions from_json(const nlohmann::json& j, TrainOptions o) {
  try {
    if (j.at("command").get<std::string>() != "flappy train") throw UsageError("the run to resume is not a flappy train run");
    o.algo = j.at("algo").get<std::string>();
    o.pop = j.at("pop").get<int>();
    o.hidden = j.at("hidden").get<int>();
    o.seed = j.at("seed").get<std::uint64_t>();
    o.max_frames = j.at("max_frames").get<int>();
    o.mutation_magnitude = j.at("mutation_magnitude").get<double>();
    o.init_scale = j.at("init_scale").get<double>();
    o.resistance_floor = j.at("resistance_floor").get<double>();
    o.crossover = j.at("crossover").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(std::string("config.json of the run to resume is incomplete: ") + e.what());
  }
  return o;  // --generations may be raised on resume; it is the caller's
}

FlappyConfig game_config(int max_frames) {
  FlappyConfig c;
  c.max_frames = max_frames;
  c.validate();
  return c;
}

std::unique_ptr<Strategy> make_strategy(const TrainOptions& o) {
  const MlpShape shape({3, o.hidden, 1}, Activation::Sigmoid, Activation::Sigmoid);
  if (o.algo == "anv1") {
    Anv1Config c;
    c.population = o.pop;
    c.royal_family = std::min(4, o.pop - 1);
    c.mutation_magnitude = o.mutation_magnitude;
    c.init = InitConfig{InitKind::Uniform, o.init_scale};
    c.resistance.floor = o.resistance_floor;
    return std::make_unique<Anv1Strategy>(c, shape, o.seed);
  }
  BatchuConfig c;
  c.population = o.pop;
  c.swap_mode = o.crossover == "aliased" ? LayerSwapMode::Aliased : LayerSwapMode::Intended;
  return std::make_unique<BatchuStrategy>(c, shape, o.seed);
}

// --- train ------------------------------------------------------------------------------------------

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

std::pair<double, double> bootstrap_median_interval(const std::vector<double>& values, double lo_q, double hi_q,
                                                    int resamples, std::uint64_t seed) {
  if (values.empty()) throw std::invalid_argument("bootstrap_median_interval: no values");
  if (!(lo_q >= 0.0 && lo_q <= hi_q && hi_q <= 1.0))
    throw std::invalid_argument("bootstrap_median_interval: need 0 <= lo_q <= hi_q <= 1");
  if (resamples < 1) throw std::invalid_argument("bootstrap_median_interval: resamples must be >= 1");
  Rng rng(seed);
  std::vector<double> medians, sample(values.size());
  medians.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (double& x : sample) x = values[rng.below(values.size())];
    medians.push_back(quantile(sample, 0.5));
  }
  return {quantile(medians, lo_q), quantile(medians, hi_q)};
}

nlohmann::json run_flappy_train(const TrainOptions& given) {
  TrainOptions o = given;
  const std::optional<RunFolder> resumed = resume_folder(o.out, o.resume);
  if (resumed) {
    o = from_json(resumed->config, o);
    o.out = o.resume;
  }
  if (o.out.empty()) throw UsageError("--out DIR is required (or --resume DIR)");
  if (o.hidden == 0) o.hidden = paper_hidden(o.algo);
  validate(o);
  const FlappyConfig game = game_config(o.max_frames);
  std::unique_ptr<Strategy> strategy = make_strategy(o);  // validates everything before a file is written
  FlappyTask task(game, strategy->shape());

  const RunFolder folder = resumed ? *resumed : RunFolder::create(o.out, to_json(o, game));
  EvolutionConfig ec;
  ec.seed = o.seed;
  ec.threads = resolve_threads(o.threads);
  ec.max_generations = o.generations;
  Evolution ev(*strategy, task, ec);
  RunReport report;
  report.title = "flappy " + o.algo + " " + strategy->shape().describe() + " seed " + std::to_string(o.seed);
  report.fitness_label = "fitness (+1/frame, +25/pipe)";
  report.extend_summary = [&](nlohmann::json& s) {
    const GenerationRecord& last = ev.history().back();
    s["final_best_pipes"] = metric(last, "best_pipes");
    s["final_mean_pipes"] = metric(last, "mean_pipes");
    double best_pipes = 0;
    for (const auto& r : ev.history()) best_pipes = std::max(best_pipes, metric(r, "best_pipes"));
    s["best_pipes_any_generation"] = best_pipes;
    s["max_frames"] = o.max_frames;
    s["replay"] = "anv1 flappy play --genome " + (folder.dir / "champion.genome").string() + " --seed " +
                  std::to_string(o.seed) + " --generation " + std::to_string(ev.champion_generation());
  };
  nlohmann::json summary = run_in_folder(ev, folder, resumed.has_value(), report);
  if (!o.quiet)
    std::printf("%s\n", summary.dump().c_str());
  return summary;
}

// --- play -------------------------------------------------------------------------------------------

using PlayOptions = FlappyPlayOptions;

nlohmann::json run_flappy_play(const PlayOptions& o) {
  if (o.max_frames < 1 || o.max_frames > 100000000)
    throw UsageError("--max-frames must be in 1..100000000, got " + std::to_string(o.max_frames));
  if (o.generation < 0) throw UsageError("--generation must be >= 0");
  if (o.scale < 1 || o.scale > 8) throw UsageError("--scale must be in 1..8");
  if (!o.video.empty() && !o.frames.empty()) throw UsageError("give --video FILE or --frames DIR, not both");
  GenomeFile g;
  try {
    g = load_genome(o.genome);
  } catch (const std::exception& e) {
    throw UsageError(e.what());  // a missing, corrupted or foreign file is bad input
  }
  if (g.shape.inputs() != 3 || g.shape.outputs() != 1)
    throw UsageError("genome '" + o.genome + "' is a " + g.shape.describe() +
                     " net; a Flappy policy has 3 inputs and 1 output");
  if (!o.video.empty() && fs::exists(o.video))
    throw UsageError("'" + o.video + "' already exists; choose another --video");
  if (!o.frames.empty() && fs::exists(fs::path(o.frames) / "frame_000000.png"))
    throw UsageError("'" + o.frames + "' already holds frames; choose another --frames");
  const FlappyConfig game = game_config(o.max_frames);

  std::unique_ptr<FlappyRecorder> rec;
  if (!o.video.empty()) rec = std::make_unique<FlappyRecorder>(o.video, FlappyRecorder::Kind::Video);
  if (!o.frames.empty()) rec = std::make_unique<FlappyRecorder>(o.frames, FlappyRecorder::Kind::Frames);
  FlappyOverlay overlay{o.generation, "seed " + std::to_string(o.seed) + "  " + g.shape.describe()};
  const std::uint64_t pipe_seed = FlappyTask::pipe_seed(o.seed, o.generation);
  FlappyOutcome out = play_flappy(game, g.shape, {g.genome.data()}, pipe_seed, [&](const FlappyGame& gm) {
    if (rec) rec->write(render_flappy(gm, overlay, o.scale));
  });
  if (rec) rec->close();
  nlohmann::json j = {{"genome", o.genome},
                      {"network", g.shape.describe()},
                      {"seed", o.seed},
                      {"generation", o.generation},
                      {"pipes", out.pipes[0]},
                      {"frames", out.frames[0]},
                      {"fitness", out.fitness[0]},
                      {"death", flappy_death_name(out.deaths[0])},
                      {"frame_cap_reached", out.deaths[0] == FlappyDeath::None}};
  if (rec) j["rendered_frames"] = rec->frames();
  if (!o.video.empty()) j["video"] = o.video;
  if (!o.frames.empty()) j["frames_dir"] = o.frames;
  if (!o.quiet) std::printf("%s\n", j.dump().c_str());
  return j;
}

// --- compare ----------------------------------------------------------------------------------------

using CompareOptions = FlappyCompareOptions;


nlohmann::json run_flappy_compare(const CompareOptions& o) {
  if (o.seeds < 1 || o.seeds > 1000) throw UsageError("--seeds must be in 1..1000, got " + std::to_string(o.seeds));
  if (o.generations < 1 || o.generations > 100000)
    throw UsageError("--generations must be in 1..100000, got " + std::to_string(o.generations));
  if (o.pop < 2 || o.pop > 100000) throw UsageError("--pop must be in 2..100000, got " + std::to_string(o.pop));
  if (o.max_frames < 1 || o.max_frames > 100000000)
    throw UsageError("--max-frames must be in 1..100000000, got " + std::to_string(o.max_frames));
  if (o.baseline_crossover != "intended" && o.baseline_crossover != "aliased")
    throw UsageError("--baseline-crossover must be intended or aliased, got '" + o.baseline_crossover + "'");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  const FlappyConfig game = game_config(o.max_frames);
  const std::vector<std::string> algos = {"anv1", "batchu"};
  // Every run's settings, validated before anything is written.
  std::vector<TrainOptions> runs;
  for (int s = 0; s < o.seeds; ++s)
    for (const std::string& a : algos) {
      TrainOptions t;
      t.algo = a;
      t.pop = o.pop;
      t.hidden = paper_hidden(a);
      t.generations = o.generations;
      t.seed = o.first_seed + static_cast<std::uint64_t>(s);
      t.max_frames = o.max_frames;
      t.mutation_magnitude = o.anv1_mutation_magnitude;
      t.init_scale = o.anv1_init_scale;
      t.resistance_floor = o.anv1_resistance_floor;
      t.crossover = o.baseline_crossover;
      validate(t);
      runs.push_back(t);
    }
  const int threads = resolve_threads(o.threads);
  const RunFolder folder = RunFolder::create(
      o.out, {{"command", "flappy compare"}, {"seeds", o.seeds}, {"first_seed", o.first_seed},
              {"generations", o.generations}, {"pop", o.pop}, {"max_frames", o.max_frames},
              {"anv1_hidden", paper_hidden("anv1")}, {"batchu_hidden", paper_hidden("batchu")},
              {"anv1_mutation_magnitude", o.anv1_mutation_magnitude}, {"anv1_init_scale", o.anv1_init_scale},
              {"anv1_resistance_floor", o.anv1_resistance_floor}, {"baseline_crossover", o.baseline_crossover}});
  const fs::path& dir = folder.dir;

  // One run per work item, each on one thread (runs are independent; results do not depend on it).
  std::vector<std::vector<GenerationRecord>> histories(runs.size());
  std::atomic<long> finished{0};
  std::mutex progress_mutex;
  Progress progress("flappy compare", static_cast<long>(runs.size()));
  ThreadPool pool(std::min<int>(threads, static_cast<int>(runs.size())));
  pool.parallel_for(static_cast<int>(runs.size()), [&](int i) {
    const TrainOptions& t = runs[static_cast<std::size_t>(i)];
    std::unique_ptr<Strategy> strategy = make_strategy(t);
    FlappyTask task(game, strategy->shape());
    EvolutionConfig ec;
    ec.seed = t.seed;
    ec.threads = 1;
    ec.max_generations = t.generations;
    Evolution ev(*strategy, task, ec);
    ev.run();
    write_generations_csv(dir / (t.algo + "_seed" + std::to_string(t.seed) + ".csv"), ev.history());
    histories[static_cast<std::size_t>(i)] = ev.history();
    std::lock_guard<std::mutex> lk(progress_mutex);
    progress.update(++finished, t.algo + " seed " + std::to_string(t.seed) + " done");
  });
  progress.finish();

  // Normalized score (mean fitness) per generation: median and inter-quartile band across seeds.
  plot::LineChart chart;
  chart.title = "Flappy Bird: normalized score, median and 25-75% over " + std::to_string(o.seeds) + " seeds";
  chart.xlabel = "generation";
  chart.ylabel = "normalized score (mean fitness)";
  chart.log_y = true;
  nlohmann::json per_seed = nlohmann::json::array();
  std::vector<double> ratios, finals[2];
  // Context for a noisy statistic (the final generation is one game on one pipe sequence per run):
  // the ratio of each seed's normalized scores averaged over all generations.
  std::vector<double> ratios_all_generations;
  for (std::size_t a = 0; a < algos.size(); ++a) {
    plot::Series s;
    s.label = algos[a] == "anv1" ? "ANv1 3-50-1" : "Batchu 3-7-1";
    s.color = plot::palette(static_cast<int>(a));
    for (int g = 0; g < o.generations; ++g) {
      std::vector<double> v;
      for (std::size_t i = a; i < runs.size(); i += algos.size()) v.push_back(histories[i][static_cast<std::size_t>(g)].mean);
      s.x.push_back(g);
      s.y.push_back(quantile(v, 0.5));
      s.lo.push_back(quantile(v, 0.25));
      s.hi.push_back(quantile(v, 0.75));
    }
    chart.series.push_back(s);
  }
  plot::save(chart, (dir / "compare.png").string());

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
    per_seed.push_back({{"seed", runs[static_cast<std::size_t>(2 * s)].seed},
                        {"anv1_final_normalized_score", fa},
                        {"batchu_final_normalized_score", fb},
                        {"ratio", r},
                        {"anv1_final_best_pipes", metric(h_anv1[last], "best_pipes")},
                        {"batchu_final_best_pipes", metric(h_base[last], "best_pipes")},
                        {"anv1_mean_over_generations", mean_a},
                        {"batchu_mean_over_generations", mean_b}});
  }
  double seconds = 0;
  for (const auto& h : histories)
    for (const auto& r : h) seconds += r.seconds;
  const double ratio = quantile(ratios, 0.5);
  const std::pair<double, double> boot = bootstrap_median_interval(ratios, 0.05, 0.95, 10000, 0xb007);
  const double seeds_anv1_ahead =
      static_cast<double>(std::count_if(ratios.begin(), ratios.end(), [](double r) { return r > 1.0; })) / ratios.size();
  nlohmann::json summary = {
      {"ratio", ratio},
      {"ratio_definition", "median over seeds of (ANv1 / baseline) normalized score (mean fitness) at the final generation"},
      {"paper_claim", "ratio >= 1.7 (the paper reports 1.7x to 7.1x)"},
      {"claim_met", ratio >= 1.7},
      {"ratio_min", *std::min_element(ratios.begin(), ratios.end())},
      {"ratio_max", *std::max_element(ratios.begin(), ratios.end())},
      {"ratio_over_all_generations",
       quantile(ratios_all_generations, 0.5)},
      {"ratio_over_all_generations_definition",
       "median over seeds of (ANv1 / baseline) normalized score averaged over all generations"},
      {"fraction_of_seeds_anv1_ahead", seeds_anv1_ahead},
      {"ratio_bootstrap_5_95", {boot.first, boot.second}},
      {"ratio_bootstrap_definition",
       "5th and 95th percentiles of the median ratio over 10000 resamples (with replacement) of the per-seed "
       "ratios: how far the statistic could move with another draw of as many seeds"},
      {"anv1_final_normalized_score_median", quantile(finals[0], 0.5)},
      {"batchu_final_normalized_score_median", quantile(finals[1], 0.5)},
      {"per_seed", per_seed},
      {"generations", o.generations},
      {"seeds", o.seeds},
      {"pop", o.pop},
      {"max_frames", o.max_frames},
      {"baseline_crossover", o.baseline_crossover},
      {"evaluation_cpu_seconds", seconds},
      {"threads", pool.size()},
      {"version", version()}};
  write_json(dir / "summary.json", summary);
  if (!o.quiet)
    std::printf("%s\n", nlohmann::json{{"ratio", ratio},
                                     {"claim_met", ratio >= 1.7},
                                     {"anv1_final_median", quantile(finals[0], 0.5)},
                                     {"batchu_final_median", quantile(finals[1], 0.5)},
                                     {"out", dir.string()}}
                          .dump()
                          .c_str());
  return summary;
}

void setup_flappy(CLI::App& root) {
  CLI::App* f = root.add_subcommand("flappy", "Flappy Bird on Box2D: train, replay, and the paper's ANv1-vs-baseline comparison");
  f->require_subcommand(1);

  auto t = std::make_shared<TrainOptions>();
  CLI::App* train = f->add_subcommand(
      "train",
      "Evolve a Flappy policy into --out DIR (config.json, generations.csv, checkpoint.bin, champion.genome, "
      "summary.json, learning_curve.png). ANv1's mutation magnitude (default 3) and initial weights "
      "(default U(-30,30)) are not fixed by the paper; see --mutation-magnitude and --init-scale.");
  train->add_option("--algo", t->algo, "anv1 or batchu (the Batchu 2017 baseline)")
      ->check(CLI::IsMember({"anv1", "batchu"}))
      ->capture_default_str();
  train->add_option("--pop", t->pop, "Population size")->check(CLI::Range(2, 100000))->capture_default_str();
  train->add_option("--hidden", t->hidden, "Hidden neurons (default: the paper's, 50 for anv1, 7 for batchu)")
      ->check(CLI::Range(1, 4096));
  train->add_option("--generations", t->generations, "Generations to run (may be raised on --resume)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  add_seed(*train, t->seed);
  add_threads(*train, t->threads);
  train->add_option("--max-frames", t->max_frames, "Frame cap per game (ends games good birds would play forever)")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  train->add_option("--mutation-magnitude", t->mutation_magnitude, "anv1: a mutated weight gets U(-m, m)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  train->add_option("--init-scale", t->init_scale, "anv1: initial weights and biases ~ U(-s, s)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  train->add_option("--resistance-floor", t->resistance_floor, "anv1: lowest mutation resistance (paper: 0)")
      ->check(CLI::Range(0.0, 0.95))
      ->capture_default_str();
  train->add_option("--crossover", t->crossover, "batchu: aliased (the original code as written, the baseline the paper ran: child 2 = a copy of "
                    "parent 2) or intended (swap W0 both ways)")
      ->check(CLI::IsMember({"intended", "aliased"}))
      ->capture_default_str();
  add_out(*train, t->out, false, "Run folder (must not hold a run yet)");
  train->add_option("--resume", t->resume, "Continue the run in this folder from its checkpoint");
  train->add_flag("--quiet", t->quiet, "Do not print the summary");
  train->callback([t] { run_flappy_train(*t); });

  auto p = std::make_shared<PlayOptions>();
  CLI::App* play = f->add_subcommand(
      "play", "Replay a genome on the pipes of generation G of a run with seed S; prints its score as JSON");
  play->add_option("--genome", p->genome, "Genome file (e.g. DIR/champion.genome)")->required();
  add_seed(*play, p->seed);
  play->add_option("--generation", p->generation, "Which generation's pipes (with --seed)")->capture_default_str();
  play->add_option("--max-frames", p->max_frames, "Frame cap")->check(CLI::Range(1, 100000000))->capture_default_str();
  auto* video = play->add_option("--video", p->video, "Write an MJPG .avi video of the game");
  auto* frames = play->add_option("--frames", p->frames, "Write PNG frames into this folder");
  video->excludes(frames);
  play->add_option("--scale", p->scale, "Enlarge the 288x512 screen")->check(CLI::Range(1, 8))->capture_default_str();
  play->callback([p] { run_flappy_play(*p); });

  auto c = std::make_shared<CompareOptions>();
  CLI::App* cmp = f->add_subcommand(
      "compare",
      "The paper's first experiment: ANv1 (3-50-1) and the baseline (3-7-1), pop 50, over several seeds. "
      "Writes per-run CSVs, compare.png and summary.json (ratio = median over seeds of ANv1/baseline "
      "normalized score at the final generation)");
  cmp->add_option("--seeds", c->seeds, "Seeds (runs per algorithm)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmp->add_option("--first-seed", c->first_seed, "Seeds are first-seed, first-seed + 1, ...")->capture_default_str();
  cmp->add_option("--generations", c->generations, "Generations per run")->check(CLI::Range(1, 100000))->capture_default_str();
  cmp->add_option("--pop", c->pop, "Population size")->check(CLI::Range(2, 100000))->capture_default_str();
  cmp->add_option("--max-frames", c->max_frames, "Frame cap per game")->check(CLI::Range(1, 100000000))->capture_default_str();
  cmp->add_option("--anv1-mutation-magnitude", c->anv1_mutation_magnitude, "ANv1: a mutated weight gets U(-m, m)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmp->add_option("--anv1-init-scale", c->anv1_init_scale, "ANv1: initial weights and biases ~ U(-s, s)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmp->add_option("--anv1-resistance-floor", c->anv1_resistance_floor, "ANv1: lowest mutation resistance (paper: 0)")
      ->check(CLI::Range(0.0, 0.95))
      ->capture_default_str();
  cmp->add_option("--baseline-crossover", c->baseline_crossover,
                  "Baseline crossover: aliased (the original code as written: child 2 = a copy of parent 2; the baseline "
                  "the paper ran) or intended (swap W0 both ways)")
      ->check(CLI::IsMember({"intended", "aliased"}))
      ->capture_default_str();
  add_threads(*cmp, c->threads);
  add_out(*cmp, c->out, true, "Output folder (must not hold a comparison yet)");
  cmp->callback([c] { run_flappy_compare(*c); });
}

}  // namespace anv1::cli
