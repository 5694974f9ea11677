// `anv1 center`: evolve a head controller that centres an object, on the simulated head or a NAO.
#include "center.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/genome_io.hpp"
#include "anv1/locnet/locnet.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/tasks/center_task.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "models.hpp"
#include "run_folder.hpp"

namespace anv1::cli {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool is_sim(const CenterOptions& o) { return o.robot == "sim"; }

CenterConfig task_config(const CenterOptions& o) {
  CenterConfig c;
  c.start = o.start;
  c.episodes = o.episodes;
  c.hidden = o.hidden;
  c.perception = o.perception;
  c.judge = o.judge;
  c.reward = o.reward;
  c.validate();
  return c;
}

Anv1Config strategy_config(const CenterOptions& o) {
  Anv1Config c;
  c.population = o.pop;
  c.royal_family = std::min(4, std::max(o.pop, 1) - 1);  // max: no overflow for a bad --pop, refused below
  c.validate();
  return c;
}

EvolutionConfig evolution_config(const CenterOptions& o, const CenterConfig& tc, int threads) {
  EvolutionConfig ec;
  ec.seed = o.seed;
  ec.threads = threads;
  ec.max_generations = o.max_generations;
  ec.stop_when = stop_when_count_at_least(tc.max_fitness(), o.converge_count);
  ec.stop_when_description = std::to_string(o.converge_count) + " of " + std::to_string(o.pop) + " at the maximum";
  ec.validate();
  return ec;
}

// The simulated head's settings (validated: HeadWorldConfig.width and .height are --image-size).
HeadWorldConfig head_world_config(const CenterOptions& o) {
  HeadWorldConfig hc;
  hc.width = hc.height = o.image_size;
  hc.yaw_increment = o.increment_deg * kPi / 180.0;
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

Workers make_workers(const CenterOptions& o, int threads) {
  Workers w;
  std::shared_ptr<locnet::LocNet> base;
  if (o.perception == Perception::LocNet) {
    w.model_card = o.model.empty() ? default_model_file("locnet.json").string() : o.model;
    locnet::LocNetConfig lc;
    lc.card = w.model_card;
    lc.threads = 1;  // parallelism comes from the workers, one LocNet each
    base = std::make_shared<locnet::LocNet>(lc);
  }
  auto classifier = [base]() -> std::function<std::array<float, kNumCells>(const Image&)> {
    if (!base) return {};
    auto net = std::make_shared<locnet::LocNet>(base->clone());
    return [net](const Image& img) { return net->classify(img).probs; };
  };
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
    nc.validate();
    const std::string url = o.robot;
    const bool ask_person = isatty(STDIN_FILENO) == 1;
    if (!ask_person) std::fprintf(stderr, "anv1: stdin is not a terminal: not asking to place the object before each start\n");
    w.factory = [url, nc, classifier, ask_person]() {
      CenterWorker cw;
      nao::PlaceObject place;
      if (ask_person)
        place = [](StartSide s) {
          std::fprintf(stderr, "place the object to the %s of the robot's view and press Enter\n", start_side_name(s));
          std::string line;
          std::getline(std::cin, line);
        };
      cw.robot = nao::make_nao_head(url, nc, place);
      cw.classify = classifier();
      return cw;
    };
    w.max_workers = 1;
  }
  return w;
}

}  // namespace

void check_center(const CenterOptions& o) {
  const CenterConfig tc = task_config(o);
  (void)strategy_config(o);
  check_cli_values(o);  // after --pop, whose range --converge-count's depends on
  (void)evolution_config(o, tc, is_sim(o) ? resolve_threads(o.threads) : 1);
  if (is_sim(o)) (void)head_world_config(o);
}

nlohmann::json run_center(const CenterOptions& given) {
  CenterOptions o = given;
  const std::optional<RunFolder> resumed = resume_folder(o.out, o.resume);
  if (resumed) {
    o = resumed_options(*resumed, "center", o);
    o.out = o.resume;
  }
  if (o.out.empty()) throw UsageError("--out DIR is required");
  const CenterConfig tc = task_config(o);
  const Anv1Config ac = strategy_config(o);
  check_cli_values(o);  // after --pop, whose range --converge-count's depends on
  const int resolved_threads = resolve_threads(o.threads);
  const int threads = is_sim(o) ? resolved_threads : 1;  // one robot: one individual at a time
  const EvolutionConfig ec = evolution_config(o, tc, threads);
  Workers workers = make_workers(o, threads);  // loads the model: a bad one fails before any write

  CenterTask task(tc, workers.factory, workers.max_workers);
  // Connect to the robot and load the models now: a bad URL or model fails before anything is written.
  const bool has_truth = task.prepare(threads);
  if (!has_truth && (tc.perception == Perception::Oracle || tc.judge == Judge::Truth))
    throw UsageError("--perception oracle and --judge truth need a robot with ground truth (--robot sim, or "
                     "`anv1 nao sim`); " + o.robot + " has none");
  nlohmann::json config = o;
  config["command"] = "center";
  const RunFolder folder = resumed ? *resumed : RunFolder::create(o.out, config);
  Anv1Strategy strategy(ac, tc.shape(), o.seed);
  Evolution ev(strategy, task, ec);

  RunReport report;
  report.title = "center (" + name_of(o.start) + " start, " + name_of(o.perception) + ")";
  report.fitness_label = "reward (max " + std::to_string(static_cast<int>(tc.max_fitness())) + ")";
  report.extend_summary = [&](nlohmann::json& s) {
    s["start"] = o.start;  // by name, as in config.json
    s["perception"] = o.perception;
    s["judge"] = o.judge;
    s["reward"] = o.reward;
    s["robot"] = o.robot;
    s["max_fitness"] = tc.max_fitness();
    s["at_max_final"] = metric(ev.history().back(), "at_max");
    if (!workers.model_card.empty()) s["model"] = workers.model_card;
    // Closing check: the champion from every start, judged by the simulator's ground truth.
    if (has_truth) {
      nlohmann::json check;
      bool all = true;
      for (StartSide side : {StartSide::Left, StartSide::Center, StartSide::Right}) {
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
      }
      s["closing_check"] = check;
      s["closing_check_all_centered"] = all;
    }
  };
  nlohmann::json summary = run_in_folder(ev, folder, resumed.has_value(), report);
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
    {"CenterConfig.episodes", "--episodes"},
    {"EvolutionConfig.max_generations", "--max-generations"},
    {"EvolutionConfig.threads", "--threads"},
    {"ThreadPool.threads", "--threads"},
    {"HeadWorldConfig.width", "--image-size"},
    {"HeadWorldConfig.height", "--image-size"},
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
  add_enum_option(*c, "--start", o->start, "Where the object starts: left, center or right");
  add_seed(*c, o->seed);
  c->add_option("--pop", o->pop, center_help("--pop", "Population size", [](auto& x) { x.pop = kBadInt; }))
      ->capture_default_str();
  c->add_option("--hidden", o->hidden,
                center_help("--hidden", "Control net hidden units (10 -> hidden -> 3)", [](auto& x) { x.hidden = kBadInt; }))
      ->capture_default_str();
  c->add_option("--episodes", o->episodes,
                center_help("--episodes", "Perceive-act steps per individual", [](auto& x) { x.episodes = kBadInt; }))
      ->capture_default_str();
  c->add_option("--max-generations", o->max_generations,
                center_help("--max-generations", "Give up after this many generations",
                            [](auto& x) { x.max_generations = kBadInt; }))
      ->capture_default_str();
  c->add_option("--converge-count", o->converge_count,
                "Converged when this many score the maximum; must be in 1..pop")
      ->capture_default_str();
  c->add_option("--increment", o->increment_deg,
                center_help("--increment", "HeadYaw change per move",
                            [](auto& x) { x.increment_deg = std::numeric_limits<double>::quiet_NaN(); }))
      ->capture_default_str();
  add_enum_option(*c, "--perception", o->perception, "locnet (the camera through LocNet) or oracle (sim ground truth)");
  add_enum_option(*c, "--judge", o->judge,
                  "Reward judged on: auto (ground truth in the sim, perception on a robot), perceived, truth");
  add_enum_option(*c, "--reward", o->reward, "center (the paper) or left-third (another behaviour)");
  c->add_option("--model", o->model, "LocNet model card (default: the shipped models/locnet.json)");
  c->add_option("--image-size", o->image_size,
                center_help("--image-size", "Simulated camera image side, pixels", [](auto& x) { x.image_size = kBadInt; }))
      ->capture_default_str();
  add_threads(*c, o->threads);
  add_out(*c, o->out, false, "Run folder (config.json, generations.csv, champion, summary.json, PNG)");
  c->add_option("--resume", o->resume, "Continue the run in this folder from its checkpoint");
  c->callback([o] { naming_flags(kCenterFlags, [&] { run_center(*o); }); });
}

}  // namespace anv1::cli
