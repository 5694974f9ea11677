// `anv1 lifelong`: one population through a schedule of changed worlds, against learning each
// phase from scratch. Every run unit (a seed's phase, carried or from scratch) checkpoints every
// generation in the run folder, so that --resume continues where the run stopped.
#include "lifelong.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/changed_head.hpp"
#include "commands.hpp"
#include "lifelong_report.hpp"
#include "lifelong_schedule.hpp"
#include "mpi_run.hpp"
#include "summary.hpp"
#include "worker_locnet.hpp"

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

HeadWorldConfig world_config(const LifelongOptions& o, const LifelongPhase& p) {
  HeadWorldConfig hc = head_world_config(o, true);
  hc.object = p.object;
  hc.validate();
  return hc;
}

// Every phase that gives its object is built and the object placed at each of the phase's starts
// before anything is written: an object that fits nowhere (too big for the view) is the schedule's
// fault, exit 2, found before phase 1 runs rather than when its phase comes.
void check_placements(const LifelongOptions& o, const std::vector<LifelongPhase>& phases, const std::string& where,
                      const std::shared_ptr<const HeadModel>& head_model) {
  for (std::size_t k = 0; k < phases.size(); ++k) {
    if (!phases[k].object) continue;  // drawn per episode by the world's own draws, which fit
    HeadWorld world(world_config(o, phases[k]), head_model);
    for (StartSide start : phases[k].starts) {
      try {
        world.reset(start, 0);
      } catch (const std::exception& e) {
        throw UsageError("schedule '" + where + "': phases[" + std::to_string(k) + "].object cannot be placed for the " +
                         start_side_name(start) + " start: " + e.what());
      }
    }
  }
}

void check_lifelong(const LifelongOptions& o) {
  require_in("--seeds", o.seeds, 1, kMaxSeeds);
  check_head_values(o);
  (void)phase_task_config(o, LifelongPhase{});
  (void)world_config(o, LifelongPhase{});
  (void)head_threads(o);
  require_seed_range(o.first_seed, o.seeds);
}

double mean_metric(const std::vector<GenerationRecord>& h, const std::string& name) {
  double sum = 0;
  int n = 0;
  for (const GenerationRecord& r : h)
    for (const auto& m : r.metrics)
      if (m.first == name) sum += m.second, ++n;
  return n ? sum / n : -1.0;
}

// One run unit: a seed's phase, continuing the carried population or from scratch, in
// <stem>.csv and <stem>.checkpoint.bin. `strategy` is where the phase starts: a fresh one, or the
// carried population restored from the previous phase's last checkpoint. Returns its history.
std::vector<GenerationRecord> run_phase(Strategy& strategy, CenterTask& task, const UnitFiles& files, std::uint64_t seed,
                                        int cap, int converge_count, int threads, PhaseOutcome& outcome, bool scratch) {
  EvolutionConfig ec;
  ec.seed = seed;
  ec.threads = threads;
  ec.max_generations = strategy.generation() + cap;  // the cap counts this phase's generations only
  ec.stop_when = stop_when_at_max(converge_count);
  ec.stop_when_description = std::to_string(converge_count) + " at the maximum";
  Evolution ev(strategy, task, ec);
  run_unit(ev, files);
  outcome.add(scratch, static_cast<int>(ev.history().size()), ev.converged(), cap,
              mean_metric(ev.history(), "perception_accuracy"));
  return ev.history();
}

std::string unit_stem(std::uint64_t seed, std::size_t phase, bool scratch, const std::string& name) {
  return "seed" + std::to_string(seed) + "_" + (scratch ? "scratch" : "carried") + "_" + std::to_string(phase + 1) +
         "-" + name;
}

std::string unit_status(std::uint64_t seed, const LifelongPhase& p, bool scratch, const PhaseOutcome& outcome) {
  const std::optional<int>& r = (scratch ? outcome.scratch : outcome.carried).back();
  return "seed " + std::to_string(seed) + " " + p.name + (scratch ? " from scratch: " : ": ") +
         (r ? std::to_string(*r) + " generations" : "not learnt");
}

}  // namespace

const OptionTable<LifelongOptions>& lifelong_table() {
  using O = LifelongOptions;
  static const OptionTable<O> table(
      {option<O>("--schedule", "schedule", &O::schedule,
                 "Schedule file (JSON, format 'anv1 lifelong schedule'); default: the built-in six phases, "
                 "written to DIR/schedule.json either way"),
       option<O>("--seeds", "seeds", &O::seeds, "Runs, one per seed"),
       option<O>("--first-seed", "first_seed", &O::first_seed, "Seed of the first run (the others follow it)"),
       head_option<O>("--algo"), head_option<O>("--pop"),
       head_option<O>("--hidden", "Control net hidden units (10 -> hidden -> 3)").field("CenterConfig.hidden"),
       option<O>("--episodes", "episodes", &O::episodes, "Perceive-act steps from each of a phase's starts")
           .field("CenterConfig.episodes"),
       head_option<O>("--converge-count", "A phase is learnt when this many score the maximum"),
       head_option<O>("--increment", "HeadYaw change per move, degrees"),
       head_option<O>("--perception"), head_option<O>("--model"), head_option<O>("--image-size"),
       negative_flag<O>("--no-scratch", "scratch", &O::scratch, "Skip the from-scratch runs (the carried population only)"),
       head_option<O>("--anv2-without"), head_option<O>("--anv2-elite"), head_option<O>("--anv2-immigrants"),
       head_option<O>("--anv2-change-immigrants"), head_option<O>("--anv2-stagnation"), head_option<O>("--threads"),
       head_option<O>("--out", "Run folder (config.json, schedule.json, per-unit CSVs and checkpoints, summary.json, "
                               "report.md, lifelong_fitness.png)"),
       head_option<O>("--resume", "Continue the run in this folder from its checkpoints"), head_option<O>("--quiet"),
       head_option<O>("--mpi")},
      check_lifelong);
  return table;
}

void to_json(json& j, const LifelongOptions& o) { lifelong_table().write(j, o); }
void from_json(const json& j, LifelongOptions& o) { lifelong_table().read(j, o); }

namespace {

// What every seed of a lifelong run shares: the phases, and one task per phase shared by the carried and
// the scratch runs (a task keeps only its workers: a simulated head, changed as the phase says, and a
// LocNet each).
struct LifelongWorlds {
  std::vector<LifelongPhase> phases;
  std::vector<std::unique_ptr<CenterTask>> tasks;
  WorkerLocNet locnet;
  Anv1Config strategy;
  MlpShape shape;
  int threads = 1;
};

// The models load and every phase's object is placed before anything is written: a bad --model or an
// object that fits nowhere fails here.
LifelongWorlds make_worlds(const LifelongOptions& o, std::vector<LifelongPhase> phases, const std::string& where) {
  LifelongWorlds w;
  w.phases = std::move(phases);
  std::vector<CenterConfig> task_configs;
  for (const LifelongPhase& p : w.phases) {
    task_configs.push_back(phase_task_config(o, p));
    (void)world_config(o, p);
  }
  w.threads = head_threads(o);
  w.locnet = load_worker_locnet(o.perception, o.model);
  auto head_model = HeadModel::load("");
  check_placements(o, w.phases, where, head_model);
  for (std::size_t k = 0; k < w.phases.size(); ++k) {
    const HeadWorldConfig hc = world_config(o, w.phases[k]);
    const WorldChange change = w.phases[k].change;
    auto factory = [hc, change, head_model, locnet = w.locnet]() {
      CenterWorker worker;
      worker.robot = std::make_unique<ChangedHead>(std::make_unique<HeadWorld>(hc, head_model), change);
      worker.classify = locnet.classifier();
      return worker;
    };
    w.tasks.push_back(std::make_unique<CenterTask>(task_configs[k], factory, w.threads));
  }
  w.strategy = head_strategy(o.pop);
  w.strategy.validate();
  w.shape = task_configs.front().shape();
  return w;
}

// Every unit of one seed in `dir`: each phase carried on, and (but the first) from scratch. Adds the
// seed's results to `outcome` and its evaluation seconds to `seconds`; `on_unit(status)` after each unit.
// Returns the carried run's history, phase after phase, with a marker at each phase's start.
std::vector<GenerationRecord> run_seed(const LifelongOptions& o, const LifelongWorlds& w, std::uint64_t seed,
                                       const fs::path& dir, std::vector<PhaseOutcome>& outcome, double& seconds,
                                       std::vector<CurveMarker>& markers,
                                       const std::function<void(const std::string&)>& on_unit) {
  const std::unique_ptr<Strategy> carried_strategy =
      make_head_strategy(o, w.strategy, w.shape, one_hot_probes(kNumCells), seed);
  Strategy& carried = *carried_strategy;
  std::vector<GenerationRecord> history;
  fs::path previous;
  for (std::size_t k = 0; k < w.phases.size(); ++k) {
    const LifelongPhase& phase = w.phases[k];
    const int cap = phase.max_generations;
    // The population the last phase left: its last checkpoint holds the strategy after its last tell.
    if (!previous.empty()) carried.restore(read_strategy_state(previous), "'" + previous.string() + "'");
    const UnitFiles unit = UnitFiles::named(dir, unit_stem(seed, k, false, phase.name));
    const auto h = run_phase(carried, *w.tasks[k], unit, seed, cap, o.converge_count, w.threads, outcome[k], false);
    seconds += evaluation_seconds(h);
    if (!h.empty()) markers.push_back({static_cast<double>(h.front().generation), phase.name});
    history.insert(history.end(), h.begin(), h.end());
    previous = unit.checkpoint;
    on_unit(unit_status(seed, phase, false, outcome[k]));
    if (!o.scratch) continue;
    // Phase 1 from scratch is the carried run itself (same seed, same world).
    if (k == 0) {
      outcome[k].add(true, outcome[k].carried_used.back(), outcome[k].carried.back().has_value(), cap,
                     outcome[k].carried_perception.back());
      continue;
    }
    const std::unique_ptr<Strategy> fresh = make_head_strategy(o, w.strategy, w.shape, one_hot_probes(kNumCells), seed);
    const UnitFiles scratch_unit = UnitFiles::named(dir, unit_stem(seed, k, true, phase.name));
    seconds += evaluation_seconds(
        run_phase(*fresh, *w.tasks[k], scratch_unit, seed, cap, o.converge_count, w.threads, outcome[k], true));
    on_unit(unit_status(seed, phase, true, outcome[k]));
  }
  return history;
}

// Whether a seed's run has ended: the units run in order, so its last one's checkpoint has stopped.
bool seed_finished(const fs::path& dir, std::uint64_t seed, const std::vector<LifelongPhase>& phases, bool scratch) {
  const std::size_t k = phases.size() - 1;
  const UnitFiles last = UnitFiles::named(dir, unit_stem(seed, k, scratch && k > 0, phases[k].name));
  return fs::exists(last.checkpoint) && !read_checkpoint(last.checkpoint).stop_reason.empty();
}

}  // namespace

void run_lifelong_seed(const json& spec, const fs::path& dir) {
  LifelongOptions o = spec.at("options").get<LifelongOptions>();
  o.threads = spec.value("threads", 0);  // not recorded in the options: the rank's --threads
  LifelongWorlds w = make_worlds(o, parse_schedule(spec.at("schedule").dump(), "rank 0's schedule"), "");
  std::vector<PhaseOutcome> outcome(w.phases.size());
  double seconds = 0;
  std::vector<CurveMarker> markers;
  (void)run_seed(o, w, spec.at("seed").get<std::uint64_t>(), dir, outcome, seconds, markers, [](const std::string&) {});
}

json run_lifelong(const LifelongOptions& given) {
  const OpenedRun<LifelongOptions> opened = open_run(lifelong_table(), "lifelong", given, {{"anv2_without", "anv2_elite", "anv2_immigrants", "anv2_change_immigrants",
                "anv2_stagnation"}, {}, {{"algo", "anv1"}}});
  const LifelongOptions& o = opened.options;
  const std::optional<RunFolder>& resumed = opened.resumed;
  check_lifelong(o);
  // The schedule: a resumed run reads the copy it kept, so that editing the user's file cannot change it.
  const std::string where = resumed ? (resumed->dir / "schedule.json").string() : o.schedule;
  LifelongWorlds w = make_worlds(o, where.empty() ? default_schedule() : read_schedule(where), where);
  if (o.mpi && !mpi_lead(o.threads)) return nullptr;  // a worker rank: served rank 0, done
  const std::vector<LifelongPhase>& phases = w.phases;

  json config = o;
  config["command"] = "lifelong";
  const RunFolder folder = RunFolder::for_run(resumed, o.out, config);
  const fs::path& dir = folder.dir;
  if (!resumed) write_json(dir / "schedule.json", schedule_json(phases));
  if (o.mpi) mpi_note_run_folder(dir.string());

  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < o.seeds; ++i) seeds.push_back(o.first_seed + static_cast<std::uint64_t>(i));
  const long units_per_seed = static_cast<long>(phases.size()) * (o.scratch ? 2 : 1) - (o.scratch ? 1 : 0);
  // --mpi: a seed's units follow one another (each phase carries the last one's population), so a seed is
  // a whole run for a rank; with fewer seeds than ranks they still go whole (a phase's generation of 15
  // is too small to spread). Rank 0 then reads every unit back below.
  json mpi = nullptr;
  if (o.mpi) {
    // The seeds still to run (a resumed run's finished ones are only read back below).
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < seeds.size(); ++i)
      if (!seed_finished(dir, seeds[i], phases, o.scratch)) todo.push_back(i);
    std::vector<WholeRun> runs;
    for (std::size_t i : todo) {
      const std::uint64_t seed = seeds[i];
      WholeRun r{"lifelong-seed",
                 {{"options", o}, {"seed", seed}, {"schedule", schedule_json(phases)}, {"threads", o.threads}},
                 {}};
      for (std::size_t k = 0; k < phases.size(); ++k)
        for (bool scratch : {false, true}) {
          const std::string stem = unit_stem(seed, k, scratch, phases[k].name);
          r.inputs.push_back(stem + ".csv");
          r.inputs.push_back(stem + ".checkpoint.bin");
        }
      runs.push_back(std::move(r));
    }
    Progress progress("lifelong", static_cast<long>(todo.size()));
    long finished = 0;
    mpi = run_whole_runs(runs, dir, w.threads, w.threads, [&](std::size_t k) {
      progress.update(++finished, "seed " + std::to_string(seeds[todo[k]]) + " done");
    });
    progress.finish();
    per_command_run(mpi, todo, seeds.size());  // per seed
  }
  std::vector<PhaseOutcome> outcome(phases.size());
  std::vector<GenerationRecord> first_seed_history;  // the first seed's carried run, phase after phase
  std::vector<CurveMarker> markers;
  double seconds = 0;
  Progress progress(o.mpi ? "lifelong (reading back)" : "lifelong", units_per_seed * o.seeds);
  long done = 0;
  for (std::uint64_t seed : seeds) {
    std::vector<CurveMarker> seed_markers;
    std::vector<GenerationRecord> h = run_seed(o, w, seed, dir, outcome, seconds, seed_markers,
                                               [&](const std::string& status) { progress.update(++done, status); });
    if (seed == seeds.front()) {
      first_seed_history = std::move(h);
      markers = std::move(seed_markers);
    }
  }
  progress.finish();

  json summary = summary_header({"lifelong", seeds, o.pop, w.threads, mpi});
  summary.update({{"algo", o.algo},
                  {"anv2_without", o.anv2_without},
                  {"network", w.shape.describe()},
                  {"max_fitness_per_start", o.episodes * kFullStepReward},
                  {"perception", o.perception},
                  {"judge", "effect"},
                  {"phases", phase_entries(phases, outcome, o.scratch, static_cast<long long>(o.pop) * o.episodes)},
                  {"medians_count_unconverged_at_cap", true},
                  {"evaluation_seconds", seconds}});
  if (!w.locnet.card.empty()) summary["model"] = w.locnet.card;
  write_json(dir / "summary.json", summary);
  write_report(dir / "report.md", o, phases, outcome, seeds);
  save_learning_curve(first_seed_history,
                      "anv1 lifelong, seed " + std::to_string(seeds.front()) + ": one population through " +
                          std::to_string(phases.size()) + " worlds (max " +
                          format_number(o.episodes * kFullStepReward) + " per start)",
                      "reward", dir / "lifelong_fitness.png", markers);
  print_phases(phases, outcome, seeds.size(), o.scratch);
  print_result(o.quiet, summary);
  return summary;
}

void setup_lifelong(CLI::App& root) {
  auto o = std::make_shared<LifelongOptions>();
  CLI::App* c = root.add_subcommand(
      "lifelong", "One population through a schedule of changed worlds (mirrored camera, new goal, new object), "
                  "against learning each from scratch");
  lifelong_table().add_to(*c, *o);
  c->callback([o, c] {
    o->given = lifelong_table().given(*c);
    lifelong_table().naming([&] { run_lifelong(*o); });
  });
}

}  // namespace anv1::cli
