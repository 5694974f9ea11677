// `anv1 center`: evolve a head controller that centres an object, on the simulated head or a NAO.
#include "center.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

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

nlohmann::json to_json(const CenterOptions& o) {
  return {{"command", "center"},     {"robot", o.robot},
          {"start", o.start},        {"seed", o.seed},
          {"pop", o.pop},            {"hidden", o.hidden},
          {"episodes", o.episodes},  {"max_generations", o.max_generations},
          {"converge_count", o.converge_count}, {"increment_deg", o.increment_deg},
          {"perception", o.perception}, {"judge", o.judge},
          {"reward", o.reward},      {"model", o.model},
          {"image_size", o.image_size}};
}

CenterOptions from_json(const nlohmann::json& j, CenterOptions o) {
  try {
    if (j.at("command").get<std::string>() != "center") throw UsageError("the run to resume is not a center run");
    o.robot = j.at("robot").get<std::string>();
    o.start = j.at("start").get<std::string>();
    o.seed = j.at("seed").get<std::uint64_t>();
    o.pop = j.at("pop").get<int>();
    o.hidden = j.at("hidden").get<int>();
    o.episodes = j.at("episodes").get<int>();
    o.max_generations = j.at("max_generations").get<int>();
    o.converge_count = j.at("converge_count").get<int>();
    o.increment_deg = j.at("increment_deg").get<double>();
    o.perception = j.at("perception").get<std::string>();
    o.judge = j.at("judge").get<std::string>();
    o.reward = j.at("reward").get<std::string>();
    o.model = j.at("model").get<std::string>();
    o.image_size = j.at("image_size").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(std::string("config.json of the run to resume is incomplete: ") + e.what());
  }
  return o;
}

bool is_sim(const CenterOptions& o) { return o.robot == "sim"; }

void validate(const CenterOptions& o) {
  if (!is_sim(o) && o.robot.rfind("tcp://", 0) != 0)
    throw UsageError("--robot must be sim or tcp://host:port, got '" + o.robot + "'");
  parse_start_side(o.start);
  if (o.pop < 2 || o.pop > 10000) throw UsageError("--pop must be in 2..10000, got " + std::to_string(o.pop));
  if (o.converge_count < 1 || o.converge_count > o.pop)
    throw UsageError("--converge-count must be in 1..pop, got " + std::to_string(o.converge_count));
  if (o.max_generations < 1) throw UsageError("--max-generations must be >= 1");
  if (!(o.increment_deg > 0.0 && o.increment_deg <= 45.0))
    throw UsageError("--increment must be in (0, 45] degrees, got " + std::to_string(o.increment_deg));
  if (o.image_size < 8 || o.image_size > 640) throw UsageError("--image-size must be in 8..640");
  parse_perception(o.perception);
  parse_judge(o.judge);
}

CenterConfig task_config(const CenterOptions& o) {
  CenterConfig c;
  c.start = parse_start_side(o.start);
  c.episodes = o.episodes;
  c.hidden = o.hidden;
  c.perception = parse_perception(o.perception);
  c.judge = parse_judge(o.judge);
  c.reward = o.reward;
  c.validate();
  return c;
}

// Builds the workers: one simulated head (+ LocNet clone) per thread, or the one robot.
struct Workers {
  CenterTask::WorkerFactory factory;
  int max_workers = 1;
  std::string model_card;
};

Workers make_workers(const CenterOptions& o, int threads) {
  Workers w;
  const Perception perception = parse_perception(o.perception);
  std::shared_ptr<locnet::LocNet> base;
  if (perception == Perception::LocNet) {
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
    HeadWorldConfig hc;
    hc.width = hc.height = o.image_size;
    hc.yaw_increment = increment;
    validate(hc);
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

nlohmann::json run_center(const CenterOptions& given) {
  CenterOptions o = given;
  const std::optional<RunFolder> resumed = resume_folder(o.out, o.resume);
  if (resumed) {
    o = from_json(resumed->config, o);
    o.out = o.resume;
  }
  if (o.out.empty()) throw UsageError("--out DIR is required");
  validate(o);
  const CenterConfig tc = task_config(o);
  const int threads = is_sim(o) ? resolve_threads(o.threads) : 1;

  Anv1Config ac;
  ac.population = o.pop;
  ac.royal_family = std::min(4, o.pop - 1);
  ac.validate();
  Workers workers = make_workers(o, threads);  // loads the model: a bad one fails before any write

  CenterTask task(tc, workers.factory, workers.max_workers);
  // Connect to the robot and load the models now: a bad URL or model fails before anything is written.
  const bool has_truth = task.prepare(threads);
  if (!has_truth && (tc.perception == Perception::Oracle || tc.judge == Judge::Truth))
    throw UsageError("--perception oracle and --judge truth need a robot with ground truth (--robot sim, or "
                     "`anv1 nao sim`); " + o.robot + " has none");
  const RunFolder folder = resumed ? *resumed : RunFolder::create(o.out, to_json(o));
  Anv1Strategy strategy(ac, tc.shape(), o.seed);
  EvolutionConfig ec;
  ec.seed = o.seed;
  ec.threads = threads;
  ec.max_generations = o.max_generations;
  ec.stop_when = stop_when_count_at_least(tc.max_fitness(), o.converge_count);
  ec.stop_when_description =
      std::to_string(o.converge_count) + " of " + std::to_string(o.pop) + " at the maximum";
  Evolution ev(strategy, task, ec);

  RunReport report;
  report.title = "center (" + o.start + " start, " + o.perception + ")";
  report.fitness_label = "reward (max " + std::to_string(static_cast<int>(tc.max_fitness())) + ")";
  report.extend_summary = [&](nlohmann::json& s) {
    s["start"] = o.start;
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

void setup_center(CLI::App& root) {
  auto o = std::make_shared<CenterOptions>();
  CLI::App* c = root.add_subcommand("center", "Evolve a head controller that centres an object (sim or NAO)");
  c->add_option("--robot", o->robot, "sim, or tcp://host:port of a NAO (or of `anv1 nao sim`)")->capture_default_str();
  c->add_option("--start", o->start, "Where the object starts: left, center or right")
      ->check(CLI::IsMember({"left", "center", "right"}))
      ->capture_default_str();
  add_seed(*c, o->seed);
  c->add_option("--pop", o->pop, "Population size")->capture_default_str();
  c->add_option("--hidden", o->hidden, "Control net hidden units (10 -> hidden -> 3)")->capture_default_str();
  c->add_option("--episodes", o->episodes, "Perceive-act steps per individual")->capture_default_str();
  c->add_option("--max-generations", o->max_generations, "Give up after this many generations")->capture_default_str();
  c->add_option("--converge-count", o->converge_count, "Converged when this many score the maximum")
      ->capture_default_str();
  c->add_option("--increment", o->increment_deg, "HeadYaw change per move, degrees")->capture_default_str();
  c->add_option("--perception", o->perception, "locnet (the camera through LocNet) or oracle (sim ground truth)")
      ->check(CLI::IsMember({"locnet", "oracle"}))
      ->capture_default_str();
  c->add_option("--judge", o->judge,
                "Reward judged on: auto (ground truth in the sim, perception on a robot), perceived, truth")
      ->check(CLI::IsMember({"auto", "perceived", "truth"}))
      ->capture_default_str();
  c->add_option("--reward", o->reward, "center (the paper) or left-third (another behaviour)")
      ->check(CLI::IsMember({"center", "left-third"}))
      ->capture_default_str();
  c->add_option("--model", o->model, "LocNet model card (default: the shipped models/locnet.json)");
  c->add_option("--image-size", o->image_size, "Simulated camera image side, pixels")->capture_default_str();
  add_threads(*c, o->threads);
  add_out(*c, o->out, false, "Run folder (config.json, generations.csv, champion, summary.json, PNG)");
  c->add_option("--resume", o->resume, "Continue the run in this folder from its checkpoint");
  c->callback([o] { run_center(*o); });
}

}  // namespace anv1::cli
