// `anv1 lifelong`: one population through a schedule of changed worlds, against learning each
// phase from scratch. Every unit of work (a seed's phase, carried or from scratch) checkpoints every
// generation in the run folder, so that --resume continues where the run stopped.
#include "lifelong.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "anv1/core/angles.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/plot.hpp"
#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/changed_head.hpp"
#include "center.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "lifelong_schedule.hpp"
#include "models.hpp"
#include "run_folder.hpp"
#include "worker_locnet.hpp"
#include "statistics.hpp"

namespace anv1::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr int kMaxSeeds = 1000;

CenterConfig phase_task_config(const LifelongOptions& o, const LifelongPhase& p) {
  CenterConfig c;
  c.starts = p.starts;
  c.episodes = o.episodes;
  c.hidden = o.hidden;
  c.perception = o.perception;
  c.judge = Judge::Effect;  // the world changes: an action is right by what it does, not by its name
  c.reward = p.goal;
  c.validate();
  return c;
}

Anv1Config strategy_config(const LifelongOptions& o) {
  Anv1Config c = head_strategy(o.pop);
  c.validate();
  return c;
}

HeadWorldConfig world_config(const LifelongOptions& o, const LifelongPhase& p) {
  HeadWorldConfig hc;
  hc.width = hc.height = o.image_size;
  hc.yaw_increment = hc.pitch_increment = o.increment_deg * kPi / 180.0;
  hc.object = p.object;
  hc.validate();
  return hc;
}

void check_options(const LifelongOptions& o) {
  require_in("--seeds", o.seeds, 1, kMaxSeeds);
  (void)strategy_config(o);
  require_in("--converge-count", o.converge_count, 1, o.pop);
  require(o.increment_deg > 0.0 && o.increment_deg <= 45.0, "--increment", "in (0, 45] degrees",
          format_number(o.increment_deg));
  (void)phase_task_config(o, LifelongPhase{});
  (void)world_config(o, LifelongPhase{});
  (void)resolve_threads(o.threads);
}

const FlagNames kLifelongFlags = {
    {"Anv1Config.population", "--pop"},           {"CenterConfig.hidden", "--hidden"},
    {"CenterConfig.episodes", "--episodes"},      {"EvolutionConfig.threads", "--threads"},
    {"ThreadPool.threads", "--threads"},          {"HeadWorldConfig.width", "--image-size"},
    {"HeadWorldConfig.height", "--image-size"},
};

// One unit of work: a seed's phase, continuing the carried population or from scratch; its files are
// <stem>.checkpoint.bin and <stem>.csv.
struct Unit {
  std::uint64_t seed = 0;
  std::string stem;
};

Unit make_unit(std::uint64_t seed, int phase, bool scratch, const std::string& name) {
  return {seed, "seed" + std::to_string(seed) + "_" + (scratch ? "scratch" : "carried") + "_" +
                    std::to_string(phase + 1) + "-" + name};
}

struct UnitResult {
  std::vector<GenerationRecord> history;
  bool converged = false;
  double perception_accuracy = -1;  // mean over the phase's generations; -1 when not measured
};

double mean_metric(const std::vector<GenerationRecord>& h, const std::string& name) {
  double sum = 0;
  int n = 0;
  for (const GenerationRecord& r : h)
    for (const auto& m : r.metrics)
      if (m.first == name) sum += m.second, ++n;
  return n ? sum / n : -1.0;
}

// Runs (or finishes, or just reads back) one unit. `strategy` is where the phase starts: a fresh one,
// or the carried population restored from the previous phase's last checkpoint.
UnitResult run_unit(Strategy& strategy, CenterTask& task, const Unit& u, int cap, int converge_count, int threads,
                    const fs::path& dir) {
  EvolutionConfig ec;
  ec.seed = u.seed;
  ec.threads = threads;
  ec.max_generations = strategy.generation() + cap;  // the cap counts this phase's generations only
  ec.stop_when = stop_when_at_max(converge_count);
  ec.stop_when_description = std::to_string(converge_count) + " at the maximum";
  Evolution ev(strategy, task, ec);
  const fs::path checkpoint = dir / (u.stem + ".checkpoint.bin"), csv = dir / (u.stem + ".csv");
  if (fs::exists(checkpoint)) ev.load_checkpoint(checkpoint);
  ev.add_observer([&](const Evolution& e, const GenerationRecord&) {
    write_generations_csv(csv, e.history());
    e.save_checkpoint(checkpoint);
  });
  ev.run();
  write_generations_csv(csv, ev.history());  // a unit read back from a finished checkpoint, too
  return {ev.history(), ev.converged(), mean_metric(ev.history(), "perception_accuracy")};
}

// The numbers of one phase over the seeds.
struct PhaseOutcome {
  std::vector<std::optional<int>> carried, scratch;  // generations to the stop rule; nullopt: not within the cap
  std::vector<int> carried_used, scratch_used;       // generations run (the cap when not converged)
  std::vector<double> carried_perception, scratch_perception;
};

json optional_list(const std::vector<std::optional<int>>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(x ? json(*x) : json(nullptr));
  return a;
}

json converged_list(const std::vector<std::optional<int>>& v) {
  json a = json::array();
  for (const auto& x : v) a.push_back(x.has_value());
  return a;
}

int count_converged(const std::vector<std::optional<int>>& v) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [](const auto& x) { return x.has_value(); }));
}

double median_of(const std::vector<int>& v) {
  return quantile(std::vector<double>(v.begin(), v.end()), 0.5);
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (x >= 0) s += x, ++n;
  return n ? s / n : -1.0;
}

// mean_of for summary.json: null when nothing was measured.
json mean_or_null(const std::vector<double>& v) {
  const double m = mean_of(v);
  return m >= 0 ? json(m) : json(nullptr);
}

// Phase 1 has nothing to carry over; elsewhere the medians (unconverged runs counted at their cap) decide.
std::string finding(int phase, const PhaseOutcome& p, bool scratch) {
  if (phase == 0) return "the starting world (its scratch run is this run)";
  if (!scratch) return "not measured (--no-scratch)";
  const double c = median_of(p.carried_used), s = median_of(p.scratch_used);
  const int cc = count_converged(p.carried), sc = count_converged(p.scratch);
  if (c < s || (c == s && cc > sc)) return "carrying the population over helped";
  if (c > s || (c == s && cc < sc)) return "carrying the population over hurt";
  return "no difference";
}

std::string change_words(const LifelongPhase& p) {
  std::string w = p.change.mirror ? "camera mirrored" : "camera as mounted";
  if (p.change.reverse_yaw) w += ", yaw motor reversed";
  w += std::string(", goal ") + (p.goal == Reward::Center ? "centre" : "left third");
  w += p.object ? std::string(", ") + object_shape_name(p.object->shape) : ", objects drawn per episode";
  w += ", start";
  for (StartSide s : p.starts) w += std::string(" ") + start_side_name(s);
  return w;
}

std::string number_or_dash(double x) {
  if (x < 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

std::string optional_word(const std::optional<int>& x) { return x ? std::to_string(*x) : "-"; }

void write_report(const fs::path& path, const LifelongOptions& o, const std::vector<LifelongPhase>& phases,
                  const std::vector<PhaseOutcome>& out, const std::vector<std::uint64_t>& seeds) {
  std::ostringstream r;
  r << "# anv1 lifelong\n\n"
    << "One population of " << o.pop << " lives through " << phases.size() << " worlds without restarting; each phase "
    << "runs until " << o.converge_count << " of " << o.pop << " score the maximum (every step of " << o.episodes
    << " from each of the phase's starts moves the object toward the goal or holds it there, judged "
       "by its effect in the image) or its generation cap. Perception: "
    << perception_name(o.perception) << ". Seeds " << seeds.front() << ".." << seeds.back() << ".\n\n"
    << "Generations: those a phase took to reach the stop rule, counting the first generation of the phase (1: "
       "the carried population already met it); medians count a run that did not converge at its cap.\n\n"
    << "| phase | world | measures | carried: converged | carried: median generations | scratch: converged | "
       "scratch: median generations | perception accuracy (carried) | finding |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const PhaseOutcome& p = out[k];
    const int n = static_cast<int>(seeds.size());
    r << "| " << k + 1 << ". " << phases[k].name << " | " << change_words(phases[k]) << " | "
      << phase_measure_name(phases[k].measures) << " | " << count_converged(p.carried) << "/" << n << " | "
      << number_or_dash(median_of(p.carried_used)) << " | ";
    if (o.scratch) r << count_converged(p.scratch) << "/" << n << " | " << number_or_dash(median_of(p.scratch_used));
    else r << "- | -";
    r << " | " << number_or_dash(mean_of(p.carried_perception)) << " | " << finding(static_cast<int>(k), p, o.scratch)
      << " |\n";
  }
  r << "\nPer seed (carried / scratch generations, '-' = not within the cap):\n\n| phase |";
  for (std::uint64_t s : seeds) r << " seed " << s << " |";
  r << "\n|---|";
  for (std::size_t i = 0; i < seeds.size(); ++i) r << "---|";
  r << "\n";
  for (std::size_t k = 0; k < phases.size(); ++k) {
    r << "| " << phases[k].name << " |";
    for (std::size_t i = 0; i < seeds.size(); ++i)
      r << " " << optional_word(out[k].carried[i]) << " / " << (o.scratch ? optional_word(out[k].scratch[i]) : "-")
        << " |";
    r << "\n";
  }
  r << "\nlifelong_fitness.png: the first seed's carried run, best and normalized score per generation, the phase "
       "changes marked.\n";
  atomic_write_file(path, r.str());
}

void save_fitness_chart(const fs::path& png, const std::vector<LifelongPhase>& phases,
                        const std::vector<std::vector<GenerationRecord>>& histories, std::uint64_t seed,
                        double max_fitness) {
  plot::Series best{"best", {}, {}, {}, {}, plot::palette(1)};
  plot::Series mean{"normalized score", {}, {}, {}, {}, plot::palette(0)};
  plot::LineChart chart;
  for (std::size_t k = 0; k < histories.size(); ++k) {
    if (histories[k].empty()) continue;
    chart.markers.push_back({static_cast<double>(histories[k].front().generation), phases[k].name});
    for (const GenerationRecord& r : histories[k]) {
      best.x.push_back(r.generation);
      best.y.push_back(r.best);
      mean.x.push_back(r.generation);
      mean.y.push_back(r.mean);
    }
  }
  chart.title = "anv1 lifelong, seed " + std::to_string(seed) + ": one population through " +
                std::to_string(phases.size()) + " worlds (max " + format_number(max_fitness) + " per start)";
  chart.xlabel = "generation";
  chart.ylabel = "reward";
  chart.series = {mean, best};
  plot::save(chart, png.string());
}

}  // namespace

nlohmann::json run_lifelong(const LifelongOptions& given) {
  LifelongOptions o = given;
  const std::optional<RunFolder> resumed = resume_folder(o.out, o.resume);
  if (resumed) {
    refuse_conflicts(*resumed, given, given.given,
                     {{"--schedule", "schedule"}, {"--seeds", "seeds"}, {"--first-seed", "first_seed"},
                      {"--pop", "pop"}, {"--hidden", "hidden"}, {"--episodes", "episodes"},
                      {"--converge-count", "converge_count"}, {"--increment", "increment_deg"},
                      {"--perception", "perception"}, {"--model", "model"}, {"--image-size", "image_size"},
                      {"--no-scratch", "scratch"}});
    o = resumed_options(*resumed, "lifelong", o);
    o.out = o.resume;
  }
  if (o.out.empty()) throw UsageError("--out DIR is required (or --resume DIR)");
  check_options(o);
  if (static_cast<double>(o.first_seed) + o.seeds - 1 > static_cast<double>(std::numeric_limits<std::uint64_t>::max()))
    throw UsageError("--first-seed " + std::to_string(o.first_seed) + " with --seeds " + std::to_string(o.seeds) +
                     " runs past the largest seed");
  // The schedule: a resumed run reads the copy it kept, so that editing the user's file cannot change it.
  const std::vector<LifelongPhase> phases =
      resumed ? read_schedule(resumed->dir / "schedule.json")
              : (o.schedule.empty() ? default_schedule() : read_schedule(o.schedule));
  std::vector<CenterConfig> task_configs;
  for (const LifelongPhase& p : phases) {
    task_configs.push_back(phase_task_config(o, p));
    (void)world_config(o, p);
  }
  const int threads = std::min(resolve_threads(o.threads), o.pop);

  // The models load before anything is written: a bad --model fails here.
  const WorkerLocNet locnet = load_worker_locnet(o.perception, o.model);
  const std::string& model_card = locnet.card;
  auto head_model = HeadModel::load("");
  // One task per phase, shared by every seed and by the carried and scratch runs: a task keeps only
  // its workers (a simulated head, changed as the phase says, and a LocNet each).
  std::vector<std::unique_ptr<CenterTask>> tasks;
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const HeadWorldConfig hc = world_config(o, phases[k]);
    const WorldChange change = phases[k].change;
    auto factory = [hc, change, head_model, locnet]() {
      CenterWorker w;
      w.robot = std::make_unique<ChangedHead>(std::make_unique<HeadWorld>(hc, head_model), change);
      w.classify = locnet.classifier();
      return w;
    };
    tasks.push_back(std::make_unique<CenterTask>(task_configs[k], factory, threads));
  }

  json config = o;
  config["command"] = "lifelong";
  const RunFolder folder = resumed ? *resumed : RunFolder::create(o.out, config);
  const fs::path& dir = folder.dir;
  if (!resumed) write_json(dir / "schedule.json", schedule_json(phases));

  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < o.seeds; ++i) seeds.push_back(o.first_seed + static_cast<std::uint64_t>(i));
  const Anv1Config ac = strategy_config(o);
  const MlpShape shape = task_configs.front().shape();
  std::vector<PhaseOutcome> outcome(phases.size());
  std::vector<std::vector<GenerationRecord>> first_seed_histories(phases.size());
  double seconds = 0;
  const long units_per_seed = static_cast<long>(phases.size()) * (o.scratch ? 2 : 1) - (o.scratch ? 1 : 0);
  Progress progress("lifelong", units_per_seed * o.seeds);
  long done = 0;
  auto record = [&](PhaseOutcome& p, const UnitResult& r, bool scratch, int cap) {
    const int used = static_cast<int>(r.history.size());
    (scratch ? p.scratch : p.carried).push_back(r.converged ? std::optional<int>(used) : std::nullopt);
    (scratch ? p.scratch_used : p.carried_used).push_back(r.converged ? used : cap);
    (scratch ? p.scratch_perception : p.carried_perception).push_back(r.perception_accuracy);
  };
  auto add_seconds = [&](const UnitResult& r) {
    for (const GenerationRecord& g : r.history) seconds += g.seconds;
  };
  for (std::uint64_t seed : seeds) {
    Anv1Strategy carried(ac, shape, seed);
    fs::path previous;
    for (std::size_t k = 0; k < phases.size(); ++k) {
      const int cap = phases[k].max_generations;
      // The population the last phase left: its last checkpoint holds the strategy after its last tell.
      if (!previous.empty()) carried.restore(read_strategy_state(previous), "'" + previous.string() + "'");
      const Unit u = make_unit(seed, static_cast<int>(k), false, phases[k].name);
      const UnitResult r = run_unit(carried, *tasks[k], u, cap, o.converge_count, threads, dir);
      record(outcome[k], r, false, cap);
      add_seconds(r);
      if (seed == seeds.front()) first_seed_histories[k] = r.history;
      previous = dir / (u.stem + ".checkpoint.bin");
      progress.update(++done, "seed " + std::to_string(seed) + " " + phases[k].name + ": " +
                                  (r.converged ? std::to_string(r.history.size()) + " generations" : "not learnt"));
      if (!o.scratch) continue;
      if (k == 0) {  // from scratch in the first world is the carried run itself (same seed, same world)
        record(outcome[k], r, true, cap);
        continue;
      }
      Anv1Strategy fresh(ac, shape, seed);
      const Unit su = make_unit(seed, static_cast<int>(k), true, phases[k].name);
      const UnitResult sr = run_unit(fresh, *tasks[k], su, cap, o.converge_count, threads, dir);
      record(outcome[k], sr, true, cap);
      add_seconds(sr);
      progress.update(++done, "seed " + std::to_string(seed) + " " + phases[k].name + " from scratch: " +
                                  (sr.converged ? std::to_string(sr.history.size()) + " generations" : "not learnt"));
    }
  }
  progress.finish();

  json list = json::array();
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const PhaseOutcome& p = outcome[k];
    json e = schedule_json({phases[k]})["phases"][0];
    e["generations_to_recover"] = optional_list(p.carried);
    e["converged"] = converged_list(p.carried);
    e["converged_count"] = count_converged(p.carried);
    e["median_generations_to_recover"] = median_of(p.carried_used);
    e["perception_accuracy"] = mean_or_null(p.carried_perception);
    if (o.scratch) {
      e["scratch_generations"] = optional_list(p.scratch);
      e["scratch_converged"] = converged_list(p.scratch);
      e["scratch_converged_count"] = count_converged(p.scratch);
      e["median_scratch_generations"] = median_of(p.scratch_used);
      e["scratch_perception_accuracy"] = mean_or_null(p.scratch_perception);
    } else {
      e["scratch_generations"] = nullptr;
      e["scratch_converged"] = nullptr;
    }
    e["finding"] = finding(static_cast<int>(k), p, o.scratch);
    list.push_back(e);
  }
  json summary = {{"command", "lifelong"},
                  {"seeds", seeds},
                  {"population", o.pop},
                  {"network", shape.describe()},
                  {"max_fitness_per_start", o.episodes * kFullStepReward},

                  {"perception", o.perception},
                  {"judge", "effect"},
                  {"phases", list},
                  {"medians_count_unconverged_at_cap", true},
                  {"evaluation_seconds", seconds},
                  {"version", version()}};
  if (!model_card.empty()) summary["model"] = model_card;
  write_json(dir / "summary.json", summary);
  write_report(dir / "report.md", o, phases, outcome, seeds);
  save_fitness_chart(dir / "lifelong_fitness.png", phases, first_seed_histories, seeds.front(),
                     o.episodes * kFullStepReward);
  if (!o.quiet) {
    for (std::size_t k = 0; k < phases.size(); ++k)
      std::printf("%d. %-22s carried %d/%zu, median %s generations; %s\n", static_cast<int>(k + 1), phases[k].name.c_str(),
                  count_converged(outcome[k].carried), seeds.size(), number_or_dash(median_of(outcome[k].carried_used)).c_str(),
                  finding(static_cast<int>(k), outcome[k], o.scratch).c_str());
    std::printf("%s\n", dir.string().c_str());
  }
  return summary;
}

void setup_lifelong(CLI::App& root) {
  auto o = std::make_shared<LifelongOptions>();
  CLI::App* c = root.add_subcommand(
      "lifelong", "One population through a schedule of changed worlds (mirrored camera, new goal, new object), "
                  "against learning each from scratch");
  c->add_option("--schedule", o->schedule,
                "Schedule file (JSON, format 'anv1 lifelong schedule'); default: the built-in six phases, "
                "written to DIR/schedule.json either way");
  c->add_option("--seeds", o->seeds, "Runs, one per seed; must be in 1.." + std::to_string(kMaxSeeds))->capture_default_str();
  add_u64_option(*c, "--first-seed", o->first_seed, "Seed of the first run (the others follow it)");
  c->add_option("--pop", o->pop, "Population size")->capture_default_str();
  c->add_option("--hidden", o->hidden, "Control net hidden units (10 -> hidden -> 3)")->capture_default_str();
  c->add_option("--episodes", o->episodes, "Perceive-act steps from each of a phase's starts")->capture_default_str();
  c->add_option("--converge-count", o->converge_count, "A phase is learnt when this many score the maximum; must be in 1..pop")
      ->capture_default_str();
  c->add_option("--increment", o->increment_deg, "HeadYaw change per move, degrees; must be in (0, 45]")->capture_default_str();
  add_enum_option(*c, "--perception", o->perception, "locnet (the camera through LocNet) or oracle (sim ground truth)");
  c->add_option("--model", o->model, "LocNet model card (default: the shipped models/locnet.json)");
  c->add_option("--image-size", o->image_size, "Simulated camera image side, pixels")->capture_default_str();
  c->add_flag("--no-scratch{false}", o->scratch, "Skip the from-scratch runs (the carried population only)");
  add_threads(*c, o->threads);
  add_out(*c, o->out, false, "Run folder (config.json, schedule.json, per-unit CSVs and checkpoints, summary.json, "
                             "report.md, lifelong_fitness.png)");
  c->add_option("--resume", o->resume, "Continue the run in this folder from its checkpoints");
  c->add_flag("--quiet", o->quiet, "No summary lines on stdout");
  c->callback([o, c] {
    o->given = given_flags(*c);
    naming_flags(kLifelongFlags, [&] { run_lifelong(*o); });
  });
}

}  // namespace anv1::cli
