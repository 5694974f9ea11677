// `anv1 center`: evolve a head controller that centres an object, on the simulated head or a NAO.
#include "center.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include "anv1/core/angles.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/nao/errors.hpp"
#include "commands.hpp"
#include "magnitude_column.hpp"
#include "mpi_run.hpp"
#include "worker_locnet.hpp"

namespace anv1::cli {

namespace {

CenterConfig task_config(const CenterOptions& o) {
  CenterConfig c;
  c.start = o.start;
  c.dof = o.dof;
  c.episodes = o.episodes;
  c.hidden = o.hidden;
  c.perception = o.perception;
  c.judge = o.judge;
  c.reward = o.reward;
  c.validate();
  return c;
}

Anv1Config strategy_config(const CenterOptions& o) {
  Anv1Config c = head_strategy(o.pop);
  c.magnitude.adaptation = o.adaptive_magnitude ? MagnitudeAdaptation::OneFifth : MagnitudeAdaptation::Off;
  c.magnitude.min = o.magnitude_min;
  c.magnitude.max = o.magnitude_max;
  if (o.adaptive_magnitude) {  // the range must hold the magnitude it starts from, which has no flag here
    require(o.magnitude_min <= c.mutation_magnitude, "--magnitude-min",
            "<= " + format_number(c.mutation_magnitude) + " (the starting magnitude)", format_number(o.magnitude_min));
    require(o.magnitude_max >= c.mutation_magnitude, "--magnitude-max",
            ">= " + format_number(c.mutation_magnitude) + " (the starting magnitude)", format_number(o.magnitude_max));
  }
  c.validate();
  return c;
}

// The stop rule counts correct steps, not rounded sums.
EvolutionConfig evolution_config(const CenterOptions& o, int threads) {
  return head_evolution(o, threads, stop_when_at_max(o.converge_count), "at the maximum");
}

// Builds the workers: one simulated head (+ LocNet clone) per thread, or the one robot. `cancel`: the
// robot run's interrupt (null for the simulated head).
using Workers = HeadWorkers<CenterWorker>;

Workers make_workers(const CenterOptions& o, int threads, const std::atomic<bool>* cancel) {
  Workers w;
  const WorkerLocNet locnet = load_worker_locnet(o.perception, o.model);
  w.model_card = locnet.card;
  auto classifier = [locnet] { return locnet.classifier(); };
  if (is_sim(o)) {
    const HeadWorldConfig hc = head_world_config(o, true);
    auto model = HeadModel::load("");
    w.factory = [hc, model, classifier]() {
      CenterWorker cw;
      cw.robot = std::make_unique<HeadWorld>(hc, model);
      cw.classify = classifier();
      return cw;
    };
    w.max_workers = threads;
    return w;
  }
  const nao::NaoHeadConfig nc = robot_config(o, o.dof == 2, cancel);
  const std::string url = o.robot;
  const bool ask_person = isatty(STDIN_FILENO) == 1;
  if (!ask_person) std::fprintf(stderr, "anv1: stdin is not a terminal: not asking to place the object before each start\n");
  w.factory = [url, nc, classifier, ask_person, cancel]() {
    CenterWorker cw;
    nao::PlaceObject place;
    if (ask_person)
      place = [cancel](StartSide s) {
        std::fprintf(stderr, "place the object to the %s of the robot's view and press Enter\n", start_side_name(s));
        std::string line;
        std::getline(std::cin, line);  // a signal ends the read (no SA_RESTART)
        if (cancel && cancel->load()) throw nao::InterruptedError("waiting for the object to be placed interrupted");
      };
    cw.robot = nao::make_nao_head(url, nc, place);
    cw.classify = classifier();
    return cw;
  };
  return w;
}

// Closing check: the champion from every start (1-DOF: the paper's three; 2-DOF: all nine cells),
// judged by the simulator's ground truth.
void closing_check(CenterTask& task, const CenterOptions& o, const CenterConfig& tc, const Genome& champion,
                   nlohmann::json& s) {
  nlohmann::json check;
  bool all = true;
  std::vector<StartSide> sides = {StartSide::Left, StartSide::Center, StartSide::Right};
  if (o.dof == 2)
    sides.insert(sides.end(), {StartSide::TopLeft, StartSide::Top, StartSide::TopRight, StartSide::BottomLeft,
                               StartSide::Bottom, StartSide::BottomRight});
  for (StartSide side : sides) {
    EpisodeTrace t =
        task.run_episode(champion, side, tc.episodes, derive_seed(o.seed, {0xc105e, static_cast<std::uint64_t>(side)}));
    nlohmann::json actions = nlohmann::json::array();
    for (HeadCommand a : t.actions) actions.push_back(head_command_name(a));
    const bool centred = t.final_truth == Cell::Center;
    all = all && centred;
    check[start_side_name(side)] = {{"final_cell", cell_name(static_cast<int>(t.final_truth))},
                                    {"centered", centred},
                                    {"final_yaw_deg", t.final_yaw * 180.0 / kPi},
                                    {"reward", t.fitness},
                                    {"actions", actions}};
    if (o.dof == 2) check[start_side_name(side)]["final_pitch_deg"] = t.final_pitch * 180.0 / kPi;
  }
  s["closing_check"] = check;
  s["closing_check_all_centered"] = all;
}

}  // namespace

const OptionTable<CenterOptions>& center_table() {
  using O = CenterOptions;
  static const OptionTable<O> table(
      {head_option<O>("--robot", "sim, or tcp://host:port of a NAO (or of `anv1 nao sim`)"),
       option<O>("--start", "start", &O::start,
                 "Where the object starts: left, center or right; with --dof 2 any of the 9 cells")
           .field("CenterConfig.start"),
       option<O>("--dof", "dof", &O::dof,
                 "Degrees of freedom: 1 HeadYaw (the paper, 10 -> hidden -> 3), 2 HeadYaw and HeadPitch "
                 "(10 -> hidden -> 5: left, no movement, right, up, down)")
           .field("CenterConfig.dof"),
       head_option<O>("--algo"), head_option<O>("--seed"), sweep_option<O>("--seeds"),
       sweep_option<O>("--first-seed"), head_option<O>("--pop"),
       head_option<O>("--hidden", "Control net hidden units (10 -> hidden -> 3, or 5 with --dof 2)").field("CenterConfig.hidden"),
       option<O>("--episodes", "episodes", &O::episodes, "Perceive-act steps per individual").field("CenterConfig.episodes"),
       head_option<O>("--generations"),
       head_option<O>("--converge-count", "Converged when this many score the maximum"),
       head_option<O>("--increment", "HeadYaw (and with --dof 2 HeadPitch) change per move"),
       head_option<O>("--perception"),
       option<O>("--judge", "judge", &O::judge,
                 "Reward judged on: auto (ground truth in the sim, perception on a robot), perceived, truth, or effect "
                 "(the action's effect on the object's place in the image; needs ground truth)"),
       option<O>("--reward", "reward", &O::reward, "center (the paper) or left-third (another behaviour)")
           .field("CenterConfig.reward"),
       head_option<O>("--model"), head_option<O>("--image-size"),
       option<O>("--adaptive-magnitude", "adaptive_magnitude", &O::adaptive_magnitude,
                 "Adapt ANv1's mutation magnitude by Rechenberg's 1/5th success rule on the Winner (not the paper's; "
                 "starts at 0.5; adds a mutation_magnitude column to generations.csv)"),
       option<O>("--magnitude-min", "magnitude_min", &O::magnitude_min, "With --adaptive-magnitude: lowest magnitude")
           .field("Anv1Config.magnitude.min")
           .probe([](O& x) { x.adaptive_magnitude = true, x.magnitude_min = -1; }),
       option<O>("--magnitude-max", "magnitude_max", &O::magnitude_max, "With --adaptive-magnitude: highest magnitude")
           .field("Anv1Config.magnitude.max")
           .probe([](O& x) { x.adaptive_magnitude = true, x.magnitude_max = 1e9; }),
       head_option<O>("--anv2-without"), head_option<O>("--anv2-elite"), head_option<O>("--anv2-immigrants"),
       head_option<O>("--anv2-change-immigrants"), head_option<O>("--anv2-stagnation"), head_option<O>("--threads"),
       head_option<O>("--out", "Run folder (config.json, generations.csv, champion, summary.json, PNG)"),
       head_option<O>("--resume", "Continue the run in this folder from its checkpoint"),
       head_option<O>("--auth-user"), head_option<O>("--auth-token"), head_option<O>("--ca"), head_option<O>("--quiet"),
       head_option<O>("--mpi")},
      check_center);
  return table;
}

void to_json(nlohmann::json& j, const CenterOptions& o) { center_table().write(j, o); }
void from_json(const nlohmann::json& j, CenterOptions& o) { center_table().read(j, o); }

void check_center(const CenterOptions& o) {
  (void)task_config(o);
  (void)strategy_config(o);
  check_head_values(o);  // after --pop, whose range --converge-count's depends on
  (void)evolution_config(o, head_threads(o));
  if (is_sim(o)) (void)head_world_config(o, true);
}

std::unique_ptr<CenterTask> make_center_task(const CenterOptions& o, int threads) {
  check_center(o);
  const int t = std::min(threads, std::max(o.pop, 1));
  Workers workers = make_workers(o, t, nullptr);
  return std::make_unique<CenterTask>(task_config(o), workers.factory, workers.max_workers);
}

nlohmann::json run_center(const CenterOptions& given) {
  // A run folder from before --dof (or the adaptive magnitude) is a 1-DOF run with the paper's
  // constant magnitude; one from before --generations records max_generations.
  const OpenedRun<CenterOptions> opened =
      open_run(center_table(), "center", given,
               {{"dof", "adaptive_magnitude", "magnitude_min", "magnitude_max", "algo", "anv2_without", "anv2_elite", "anv2_immigrants", "anv2_change_immigrants",
                "anv2_stagnation", "seeds", "first_seed"},
                {{"max_generations", "generations"}}, {}});
  const CenterOptions& o = opened.options;
  check_center(o);
  check_sweep(o, o.given);
  if (o.mpi && !mpi_lead(o.threads)) return nullptr;  // a worker rank: served rank 0, done
  if (o.seeds > 0)
    return run_sweep<CenterOptions>(opened, "center", "center-run", run_center, head_threads(o), [](const nlohmann::json& s) {
      return nlohmann::json{{"champion_fitness", s.at("champion_fitness")},
                            {"closing_check_all_centered", s.value("closing_check_all_centered", false)}};
    });
  const CenterConfig tc = task_config(o);
  const int threads = head_threads(o);
  const EvolutionConfig ec = evolution_config(o, threads);
  HeadRun head("center", o);
  // Loads the model and connects to the robot now: a bad model or URL fails before anything is written.
  Workers workers = make_workers(o, threads, head.cancel());
  CenterTask task(tc, workers.factory, workers.max_workers);
  const bool has_truth = head.connect([&] { return task.prepare(threads); });
  if (!has_truth && (tc.perception == Perception::Oracle || tc.judge == Judge::Truth || tc.judge == Judge::Effect))
    throw UsageError("--perception oracle and --judge truth or effect need a robot with ground truth (--robot sim, or "
                     "`anv1 nao sim`); " + o.robot + " has none");
  nlohmann::json config = o;
  config["command"] = "center";
  const RunFolder folder = RunFolder::for_run(opened.resumed, o.out, config);
  // The probes ANv2 compares behaviours on: the one-hot of each cell, LocNet when it is sure.
  const std::unique_ptr<Strategy> strategy = make_head_strategy(o, strategy_config(o), tc.shape(), one_hot_probes(kNumCells), o.seed);
  CommandTask evaluator(o.mpi, task, "center", nlohmann::json(o));
  if (o.mpi) mpi_note_run_folder(folder.dir.string());
  std::unique_ptr<Task> column;
  Evolution ev(*strategy, with_magnitude_column(evaluator.task(), *strategy, column), ec);

  RunReport report;
  report.mpi_summary = [&] { return evaluator.summary(); };
  report.title = "center (" + name_of(o.start) + " start, " + (o.dof == 2 ? "2-DOF, " : "") + name_of(o.perception) + ")";
  report.fitness_label = "reward (max " + std::to_string(static_cast<int>(tc.max_fitness())) + ")";
  report.extend_summary = [&](nlohmann::json& s) {
    s["algo"] = o.algo;
    s["start"] = o.start;  // by name, as in config.json
    s["dof"] = o.dof;
    s["perception"] = o.perception;
    s["judge"] = o.judge;
    s["reward"] = o.reward;
    s["robot"] = o.robot;
    s["max_fitness"] = tc.max_fitness();
    s["at_max_final"] = metric(ev.history().back(), "at_max");
    if (!workers.model_card.empty()) s["model"] = workers.model_card;
    if (has_truth) closing_check(task, o, tc, ev.champion(), s);
  };
  const nlohmann::json summary = head.run(ev, folder, opened.resumed.has_value(), report);
  if (!runs_silenced())
    std::fprintf(stderr, "%s after %d generation(s) (%s); champion reward %.0f of %.0f; %s\n",
                 summary["converged"].get<bool>() ? "converged" : "did not converge", summary["generations"].get<int>(),
                 ev.stop_reason().c_str(), ev.champion_fitness(), tc.max_fitness(), folder.dir.string().c_str());
  print_result(o.quiet, summary);
  return summary;
}

void setup_center(CLI::App& root) {
  auto o = std::make_shared<CenterOptions>();
  CLI::App* c = root.add_subcommand("center", "Evolve a head controller that centres an object (sim or NAO)");
  center_table().add_to(*c, *o);
  c->callback([o, c] {
    o->given = center_table().given(*c);
    run_head_command(center_table().flag_names(), [&] { run_center(*o); });
  });
}

}  // namespace anv1::cli
