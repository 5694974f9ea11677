// `anv1 center`: evolve a head controller that centres an object, on the simulated head or a NAO.
#include "center.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "anv1/core/angles.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/scoped_interrupt.hpp"
#include "anv1/tasks/center_task.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "magnitude_column.hpp"
#include "models.hpp"
#include "mpi_run.hpp"
#include "run_folder.hpp"
#include "worker_locnet.hpp"

namespace anv1::cli {

Anv1Config head_strategy(int pop) {
  Anv1Config c;
  c.population = pop;
  c.royal_family = std::min(4, std::max(pop, 1) - 1);  // max: no overflow for a bad --pop, which validate refuses
  return c;
}

namespace {


bool is_sim(const CenterOptions& o) { return o.robot == "sim"; }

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

EvolutionConfig evolution_config(const CenterOptions& o, const CenterConfig& /*tc: the rule reads its at_max*/, int threads) {
  EvolutionConfig ec;
  ec.seed = o.seed;
  ec.threads = threads;
  ec.max_generations = o.max_generations;
  ec.stop_when = stop_when_at_max(o.converge_count);  // counts correct steps, not rounded sums
  ec.stop_when_description = std::to_string(o.converge_count) + " of " + std::to_string(o.pop) + " at the maximum";
  ec.validate();
  return ec;
}

// The simulated head's settings (validated: HeadWorldConfig.width and .height are --image-size).
HeadWorldConfig head_world_config(const CenterOptions& o) {
  HeadWorldConfig hc;
  hc.width = hc.height = o.image_size;
  hc.yaw_increment = o.increment_deg * kPi / 180.0;
  hc.pitch_increment = hc.yaw_increment;  // square images: a row spans the angle of a column
  hc.validate();
  return hc;
}

// The values only the command takes, in the library's words.
void check_cli_values(const CenterOptions& o) {
  require(is_sim(o) || o.robot.rfind("tcp://", 0) == 0, "--robot", "sim or tcp://host:port", "'" + o.robot + "'");
  if (!is_sim(o)) check_robot_url("--robot", o.robot);
  require_in("--converge-count", o.converge_count, 1, std::max(o.pop, 1));
  // Degrees here, radians in the robots' configs (which allow up to 1 rad): the one check of the flag.
  require(o.increment_deg > 0.0 && o.increment_deg <= kCenterMaxIncrementDeg, "--increment",
          "in (0, " + format_number(kCenterMaxIncrementDeg) + "] degrees", format_number(o.increment_deg));
}

// Builds the workers: one simulated head (+ LocNet clone) per thread, or the one robot.
struct Workers {
  CenterTask::WorkerFactory factory;
  int max_workers = 1;
  std::string model_card;
};

// `cancel`: raised by Ctrl-C / SIGTERM while a robot run is under way (null for the simulated head).
Workers make_workers(const CenterOptions& o, int threads, const std::atomic<bool>* cancel) {
  Workers w;
  const WorkerLocNet locnet = load_worker_locnet(o.perception, o.model);
  w.model_card = locnet.card;
  auto classifier = [locnet] { return locnet.classifier(); };
  const double increment = o.increment_deg * kPi / 180.0;
  if (is_sim(o)) {
    const HeadWorldConfig hc = head_world_config(o);
    auto model = HeadModel::load("");
    w.factory = [hc, model, classifier]() {
      CenterWorker cw;
      cw.robot = std::make_unique<HeadWorld>(hc, model);
      cw.classify = classifier();
      return cw;
    };
    w.max_workers = threads;
  } else {
    nao::NaoHeadConfig nc;
    nc.yaw_increment = increment;
    nc.control_pitch = o.dof == 2;
    nc.pitch_increment = increment;
    nc.session.auth_user = o.user;
    nc.session.auth_token = o.token;
    nc.session.cancel = cancel;
    nc.validate();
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
    w.max_workers = 1;
  }
  return w;
}

/// Ctrl-C or SIGTERM stopped a robot run; what() is the one line for the user. Thrown out of
/// run_center, so the robot's camera is released while it unwinds.
struct CenterInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the head is left doing, for the interrupted line: NaoHead's destructor unsubscribes the camera
// and leaves the stiffness on, so the head does not drop.
constexpr const char* kHeadLeft = "the camera is released; HeadYaw stays stiff at its last commanded angle";

// The interrupted line for a run stopped in `ev`; also readies the folder for the next command: a
// new run with no generation saved loses its config.json (this command wrote it), so that the same
// command starts it again. `login`: the robot wanted credentials, which are not stored.
std::string interrupted_run(const Evolution& ev, const RunFolder& folder, bool resumed, bool login) {
  const int saved = static_cast<int>(ev.history().size());
  const std::string resume =
      "resume with: anv1 center --resume " + folder.dir.string() + (login ? " (and --user/--token)" : "");
  if (ev.done())
    return "interrupted in the closing check after generation " + std::to_string(saved) + "; " + resume + "; " +
           kHeadLeft;
  if (saved == 0 && !resumed) {
    std::error_code ec;
    std::filesystem::remove(folder.dir / "config.json", ec);
    return "interrupted at generation 1, before any was saved; run the same command to start again; " +
           std::string(kHeadLeft);
  }
  return "interrupted at generation " + std::to_string(saved + 1) + " (" + std::to_string(saved) +
         " saved); " + resume + "; " + kHeadLeft;
}

}  // namespace

void check_center(const CenterOptions& o) {
  const CenterConfig tc = task_config(o);
  (void)strategy_config(o);
  check_cli_values(o);  // after --pop, whose range --converge-count's depends on
  (void)evolution_config(o, tc, is_sim(o) ? resolve_threads(o.threads) : 1);
  if (is_sim(o)) (void)head_world_config(o);
}

std::unique_ptr<CenterTask> make_center_task(const CenterOptions& o, int threads) {
  check_center(o);
  const int t = std::min(threads, std::max(o.pop, 1));
  Workers workers = make_workers(o, t, nullptr);
  return std::make_unique<CenterTask>(task_config(o), workers.factory, workers.max_workers);
}

nlohmann::json run_center(const CenterOptions& given) {
  if (given.mpi && !is_sim(given))
    throw UsageError("--mpi with --robot " + given.robot + ": one robot cannot be shared by ranks; run it without --mpi");
  if (given.mpi && !mpi_lead(given.threads)) return nullptr;  // a worker rank: served rank 0, done
  CenterOptions o = given;
  const std::optional<RunFolder> resumed = resume_folder(o.out, o.resume);
  std::optional<RunFolder> folder_to_resume = resumed;
  if (resumed) {
    // A setting given with --resume that the run was not started with is refused, not ignored.
    // A run folder from before --dof (or the adaptive magnitude) existed is a 1-DOF run with the
    // paper's constant magnitude.
    if (!folder_to_resume->config.contains("dof")) folder_to_resume->config["dof"] = 1;
    folder_to_resume = with_settings_added_later<CenterOptions>(
        *folder_to_resume, {"adaptive_magnitude", "magnitude_min", "magnitude_max"});
    refuse_conflicts(*folder_to_resume, given, given.given,
                     {{"--robot", "robot"}, {"--start", "start"}, {"--dof", "dof"}, {"--seed", "seed"}, {"--pop", "pop"},
                      {"--hidden", "hidden"}, {"--episodes", "episodes"}, {"--converge-count", "converge_count"},
                      {"--increment", "increment_deg"}, {"--perception", "perception"}, {"--judge", "judge"},
                      {"--reward", "reward"}, {"--model", "model"}, {"--image-size", "image_size"},
                      {"--adaptive-magnitude", "adaptive_magnitude"}, {"--magnitude-min", "magnitude_min"},
                      {"--magnitude-max", "magnitude_max"}});
    o = resumed_options(*folder_to_resume, "center", o);
    // The run continues as configured; an explicit --max-generations sets the new limit.
    if (given.given.count("--max-generations")) {
      o.max_generations = given.max_generations;
      folder_to_resume->config["max_generations"] = o.max_generations;
    }
    o.out = o.resume;
  }
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (o.mpi && !is_sim(o))  // a resumed robot run
    throw UsageError("--mpi with --robot " + o.robot + ": one robot cannot be shared by ranks; run it without --mpi");
  const CenterConfig tc = task_config(o);
  const Anv1Config ac = strategy_config(o);
  check_cli_values(o);  // after --pop, whose range --converge-count's depends on
  const int resolved_threads = resolve_threads(o.threads);
  // Workers: one per individual at most (more would only cost a MuJoCo world and a LocNet each); one
  // robot: one individual at a time.
  const int threads = is_sim(o) ? std::min(resolved_threads, std::max(o.pop, 1)) : 1;
  if (is_sim(o)) (void)evolution_config(o, tc, resolved_threads);  // --threads' range holds as given
  const EvolutionConfig ec = evolution_config(o, tc, threads);
  // On a robot, Ctrl-C and SIGTERM end waits (InterruptedError) instead of the process, so that the
  // camera subscription is released as this unwinds; the sim has nothing to release.
  std::optional<nao::ScopedInterrupt> ctrl_c;
  if (!is_sim(o)) ctrl_c.emplace();
  // Loads the model: a bad one fails before any write.
  Workers workers = make_workers(o, threads, ctrl_c ? &ctrl_c->flag() : nullptr);

  CenterTask task(tc, workers.factory, workers.max_workers);
  // Connect to the robot and load the models now: a bad URL or model fails before anything is written.
  bool has_truth = false;
  try {
    has_truth = task.prepare(threads);
  } catch (const nao::InterruptedError&) {
    throw CenterInterrupted("interrupted while connecting to " + o.robot + "; nothing was written");
  }
  if (!has_truth && (tc.perception == Perception::Oracle || tc.judge == Judge::Truth || tc.judge == Judge::Effect))
    throw UsageError("--perception oracle and --judge truth or effect need a robot with ground truth (--robot sim, or "
                     "`anv1 nao sim`); " + o.robot + " has none");
  nlohmann::json config = o;
  config["command"] = "center";
  const RunFolder folder = resumed ? *folder_to_resume : RunFolder::create(o.out, config);
  Anv1Strategy strategy(ac, tc.shape(), o.seed);
  nlohmann::json spec = o;
  CommandTask evaluator(o.mpi, task, "center", spec);
  if (o.mpi) mpi_note_run_folder(folder.dir.string());
  std::unique_ptr<Task> column;
  Evolution ev(strategy, with_magnitude_column(evaluator.task(), strategy, column), ec);

  RunReport report;
  report.generations_flag = "--max-generations";
  report.title = "center (" + name_of(o.start) + " start, " + (o.dof == 2 ? "2-DOF, " : "") + name_of(o.perception) + ")";
  report.fitness_label = "reward (max " + std::to_string(static_cast<int>(tc.max_fitness())) + ")";
  report.extend_summary = [&](nlohmann::json& s) {
    s["start"] = o.start;  // by name, as in config.json
    s["dof"] = o.dof;
    s["perception"] = o.perception;
    s["judge"] = o.judge;
    s["reward"] = o.reward;
    s["robot"] = o.robot;
    s["max_fitness"] = tc.max_fitness();
    s["workers"] = threads;
    s["at_max_final"] = metric(ev.history().back(), "at_max");
    if (o.mpi) s["mpi"] = evaluator.summary();
    if (!workers.model_card.empty()) s["model"] = workers.model_card;
    // Closing check: the champion from every start, judged by the simulator's ground truth.
    if (has_truth) {
      nlohmann::json check;
      bool all = true;
      // 1-DOF: the paper's three starts; 2-DOF: all nine cells.
      std::vector<StartSide> sides = {StartSide::Left, StartSide::Center, StartSide::Right};
      if (o.dof == 2)
        sides.insert(sides.end(), {StartSide::TopLeft, StartSide::Top, StartSide::TopRight, StartSide::BottomLeft,
                                   StartSide::Bottom, StartSide::BottomRight});
      for (StartSide side : sides) {
        EpisodeTrace t = task.run_episode(ev.champion(), side, tc.episodes,
                                          derive_seed(o.seed, {0xc105e, static_cast<std::uint64_t>(side)}));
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
  };
  nlohmann::json summary;
  try {
    summary = run_in_folder(ev, folder, resumed.has_value(), report);
  } catch (const nao::InterruptedError&) {
    throw CenterInterrupted(interrupted_run(ev, folder, resumed.has_value(), !o.user.empty() || !o.token.empty()));
  }
  if (!o.quiet) {
    std::printf("%s after %d generation(s) (%s); champion reward %.0f of %.0f; %s\n",
                summary["converged"].get<bool>() ? "converged" : "did not converge",
                summary["generations"].get<int>(), ev.stop_reason().c_str(), ev.champion_fitness(), tc.max_fitness(),
                folder.dir.string().c_str());
  }
  return summary;
}

namespace {

// Library field -> flag.
const FlagNames kCenterFlags = {
    {"Anv1Config.population", "--pop"},
    {"CenterConfig.hidden", "--hidden"},
    {"CenterConfig.dof", "--dof"},
    {"CenterConfig.start", "--start"},
    {"CenterConfig.reward", "--reward"},
    {"CenterConfig.episodes", "--episodes"},
    {"EvolutionConfig.max_generations", "--max-generations"},
    {"EvolutionConfig.threads", "--threads"},
    {"ThreadPool.threads", "--threads"},
    {"HeadWorldConfig.width", "--image-size"},
    {"HeadWorldConfig.height", "--image-size"},
    {"Anv1Config.magnitude.min", "--magnitude-min"},
    {"Anv1Config.magnitude.max", "--magnitude-max"},
};

// `help` with what check_center requires of `flag` (set to a bad value by `spoil`).
std::string center_help(const std::string& flag, const std::string& help,
                        const std::function<void(CenterOptions&)>& spoil) {
  return with_requirement(help, requirement_of(kCenterFlags, flag, [&] {
                            CenterOptions o;
                            spoil(o);
                            check_center(o);
                          }));
}

}  // namespace

void setup_center(CLI::App& root) {
  constexpr int kBadInt = std::numeric_limits<int>::min();
  auto o = std::make_shared<CenterOptions>();
  CLI::App* c = root.add_subcommand("center", "Evolve a head controller that centres an object (sim or NAO)");
  c->add_option("--robot", o->robot, "sim, or tcp://host:port of a NAO (or of `anv1 nao sim`)")->capture_default_str();
  add_enum_option(*c, "--start", o->start,
                  "Where the object starts: left, center or right; with --dof 2 any of the 9 cells");
  c->add_option("--dof", o->dof,
                center_help("--dof",
                            "Degrees of freedom: 1 HeadYaw (the paper, 10 -> hidden -> 3), 2 HeadYaw and HeadPitch "
                            "(10 -> hidden -> 5: left, no movement, right, up, down)",
                            [](auto& x) { x.dof = kBadInt; }))
      ->capture_default_str();
  add_seed(*c, o->seed);
  c->add_option("--pop", o->pop, center_help("--pop", "Population size", [](auto& x) { x.pop = kBadInt; }))
      ->capture_default_str();
  c->add_option("--hidden", o->hidden,
                center_help("--hidden", "Control net hidden units (10 -> hidden -> 3, or 5 with --dof 2)", [](auto& x) { x.hidden = kBadInt; }))
      ->capture_default_str();
  c->add_option("--episodes", o->episodes,
                center_help("--episodes", "Perceive-act steps per individual", [](auto& x) { x.episodes = kBadInt; }))
      ->capture_default_str();
  c->add_option("--max-generations", o->max_generations,
                center_help("--max-generations",
                            "Give up after this many generations (with --resume: the new limit)",
                            [](auto& x) { x.max_generations = kBadInt; }))
      ->capture_default_str();
  c->add_option("--converge-count", o->converge_count,
                "Converged when this many score the maximum; must be in 1..pop")
      ->capture_default_str();
  c->add_option("--increment", o->increment_deg,
                center_help("--increment", "HeadYaw (and with --dof 2 HeadPitch) change per move",
                            [](auto& x) { x.increment_deg = std::numeric_limits<double>::quiet_NaN(); }))
      ->capture_default_str();
  add_enum_option(*c, "--perception", o->perception, "locnet (the camera through LocNet) or oracle (sim ground truth)");
  add_enum_option(*c, "--judge", o->judge,
                  "Reward judged on: auto (ground truth in the sim, perception on a robot), perceived, truth, or effect "
                  "(the action's effect on the object's place in the image; needs ground truth)");
  add_enum_option(*c, "--reward", o->reward, "center (the paper) or left-third (another behaviour)");
  c->add_option("--model", o->model, "LocNet model card (default: the shipped models/locnet.json)");
  c->add_option("--image-size", o->image_size,
                center_help("--image-size", "Simulated camera image side, pixels", [](auto& x) { x.image_size = kBadInt; }))
      ->capture_default_str();
  c->add_flag("--adaptive-magnitude", o->adaptive_magnitude,
              "Adapt ANv1's mutation magnitude by Rechenberg's 1/5th success rule on the Winner (not the paper's; "
              "starts at 0.5; adds a mutation_magnitude column to generations.csv)");
  c->add_option("--magnitude-min", o->magnitude_min,
                center_help("--magnitude-min", "With --adaptive-magnitude: lowest magnitude",
                            [](auto& x) { x.adaptive_magnitude = true, x.magnitude_min = -1; }))
      ->capture_default_str();
  c->add_option("--magnitude-max", o->magnitude_max,
                center_help("--magnitude-max", "With --adaptive-magnitude: highest magnitude",
                            [](auto& x) { x.adaptive_magnitude = true, x.magnitude_max = 1e9; }))
      ->capture_default_str();
  add_threads(*c, o->threads);
  add_out(*c, o->out, false, "Run folder (config.json, generations.csv, champion, summary.json, PNG)");
  c->add_option("--resume", o->resume, "Continue the run in this folder from its checkpoint");
  c->add_option("--user", o->user, "auth_user for --robot tcp://... (NAOqi 2.9 / Pepper, `anv1 nao sim --auth-user`)");
  c->add_option("--token", o->token, "auth_token for --robot tcp://... (not stored in config.json)");
  add_mpi_flag(*c, o->mpi);
  c->callback([o, c] {
    o->given = given_flags(*c);
    try {
      naming_flags(kCenterFlags, [&] { run_center(*o); });
    } catch (const CenterInterrupted& e) {
      // run_center has unwound, so the robot is released. 130 is the shell's code for Ctrl-C, which
      // main's mapping of exceptions (to 1 and 2) lacks; nothing of main's is left to do.
      std::fprintf(stderr, "anv1: %s\n", e.what());
      std::fflush(stderr);
      std::exit(130);
    }
  });
}

}  // namespace anv1::cli
