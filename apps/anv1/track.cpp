// `anv1 track`: evolve a head controller that keeps a moving object centred, on the simulated head or
// over the qi protocol against `anv1 nao sim`, and compare it with a hand-written rule and chance.
#include "track.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

#include "anv1/core/angles.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/scoped_interrupt.hpp"
#include "center.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "models.hpp"
#include "mpi_run.hpp"
#include "run_folder.hpp"
#include "worker_locnet.hpp"

namespace anv1::cli {

namespace {

constexpr int kMaxCheckEpisodes = 10000;

bool is_sim(const TrackOptions& o) { return o.robot == "sim"; }

TrackConfig task_config(const TrackOptions& o) {
  // Degrees here, radians in MotionConfig: checked as the flag first, so the message is in the user's unit.
  require(o.increment_deg > 0.0 && o.increment_deg <= kCenterMaxIncrementDeg, "--increment",
          "in (0, " + format_number(kCenterMaxIncrementDeg) + "] degrees", format_number(o.increment_deg));
  TrackConfig c;
  c.motion.motion = o.motion;
  c.motion.speed = o.speed;
  c.motion.increment = o.increment_deg * kPi / 180.0;
  c.steps = o.steps;
  c.trials = o.trials;
  c.hidden = o.hidden;
  c.perception = o.perception;
  c.validate();
  return c;
}

Anv1Config strategy_config(const TrackOptions& o) {
  Anv1Config c = head_strategy(o.pop);
  c.validate();
  return c;
}

EvolutionConfig evolution_config(const TrackOptions& o, int threads) {
  EvolutionConfig ec;
  ec.seed = o.seed;
  ec.threads = threads;
  ec.max_generations = o.max_generations;
  ec.stop_when = stop_when_at_goal(o.converge_count);
  ec.stop_when_description =
      std::to_string(o.converge_count) + " of " + std::to_string(o.pop) + " centred in >= 90% of their steps";
  ec.validate();
  return ec;
}

HeadWorldConfig head_world_config(const TrackOptions& o) {
  HeadWorldConfig hc;
  hc.width = hc.height = o.image_size;
  hc.yaw_increment = o.increment_deg * kPi / 180.0;
  hc.validate();
  return hc;
}

void check_cli_values(const TrackOptions& o) {
  require(is_sim(o) || o.robot.rfind("tcp://", 0) == 0, "--robot", "sim or tcp://host:port", "'" + o.robot + "'");
  if (!is_sim(o)) check_robot_url("--robot", o.robot);
  require_in("--converge-count", o.converge_count, 1, std::max(o.pop, 1));
  require_in("--check-episodes", o.check_episodes, 1, kMaxCheckEpisodes);
}

struct Workers {
  TrackTask::WorkerFactory factory;
  int max_workers = 1;
  std::string model_card;
};

Workers make_workers(const TrackOptions& o, int threads, const std::atomic<bool>* cancel) {
  Workers w;
  const WorkerLocNet locnet = load_worker_locnet(o.perception, o.model);
  w.model_card = locnet.card;
  auto classifier = [locnet] { return locnet.classifier(); };
  if (is_sim(o)) {
    const HeadWorldConfig hc = head_world_config(o);
    auto model = HeadModel::load("");
    w.factory = [hc, model, classifier]() {
      TrackWorker tw;
      auto world = std::make_unique<HeadWorld>(hc, model);
      HeadWorld* h = world.get();
      tw.mover.azimuth = [h] { return h->object_azimuth(); };
      tw.mover.set_azimuth = [h](double rad) { h->set_object_azimuth(rad); };
      tw.head.robot = std::move(world);
      tw.head.classify = classifier();
      return tw;
    };
    w.max_workers = threads;
  } else {
    nao::NaoHeadConfig nc;
    nc.yaw_increment = o.increment_deg * kPi / 180.0;
    nc.session.auth_user = o.user;
    nc.session.auth_token = o.token;
    nc.session.cancel = cancel;
    nc.validate();
    const std::string url = o.robot;
    w.factory = [url, nc, classifier]() {
      TrackWorker tw;
      auto head = std::make_unique<nao::NaoHead>(url, nc);
      // A person cannot move an object along a seeded path at the robot's pace: only the simulator can.
      if (!head->simulated())
        throw UsageError("--robot " + url + " has no ANV1Simulation service: tracking moves the object along a "
                         "seeded path, which needs `anv1 nao sim`");
      nao::NaoHead* h = head.get();
      tw.mover.azimuth = [h] { return h->object_azimuth(); };
      tw.mover.set_azimuth = [h](double rad) { h->set_object_azimuth(rad); };
      tw.head.robot = std::move(head);
      tw.head.classify = classifier();
      return tw;
    };
    w.max_workers = 1;
  }
  return w;
}

struct TrackInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Centred steps over all steps of `episodes` fresh episodes of the policies `make(e)` gives, on the
// episode seeds every controller shares.
double centred_fraction(TrackTask& task, const std::function<TrackPolicy(std::uint64_t)>& make, std::uint64_t seed,
                        int episodes) {
  long long centred = 0;
  for (int e = 0; e < episodes; ++e) {
    const std::uint64_t s = derive_seed(seed, {0x7e57, static_cast<std::uint64_t>(e)});
    centred += task.run_episode(make(s), s).centred;
  }
  return static_cast<double>(centred) / (static_cast<double>(episodes) * task.config().steps);
}

}  // namespace

void check_track(const TrackOptions& o) {
  (void)task_config(o);
  (void)strategy_config(o);
  check_cli_values(o);
  (void)evolution_config(o, is_sim(o) ? resolve_threads(o.threads) : 1);
  if (is_sim(o)) (void)head_world_config(o);
}

std::unique_ptr<TrackTask> make_track_task(const TrackOptions& o, int threads) {
  check_track(o);
  const int t = std::min(threads, std::max(o.pop, 1));
  Workers workers = make_workers(o, t, nullptr);
  return std::make_unique<TrackTask>(task_config(o), workers.factory, workers.max_workers);
}

nlohmann::json run_track(const TrackOptions& given) {
  if (given.mpi && !is_sim(given))
    throw UsageError("--mpi with --robot " + given.robot + ": one robot cannot be shared by ranks; run it without --mpi");
  if (given.mpi && !mpi_lead(given.threads)) return nullptr;
  TrackOptions o = given;
  const std::optional<RunFolder> resumed = resume_folder(o.out, o.resume);
  std::optional<RunFolder> folder_to_resume = resumed;
  if (resumed) {
    refuse_conflicts(*folder_to_resume, given, given.given,
                     {{"--robot", "robot"}, {"--motion", "motion"}, {"--speed", "speed"}, {"--seed", "seed"},
                      {"--pop", "pop"}, {"--hidden", "hidden"}, {"--steps", "steps"}, {"--trials", "trials"},
                      {"--converge-count", "converge_count"}, {"--check-episodes", "check_episodes"},
                      {"--increment", "increment_deg"}, {"--perception", "perception"}, {"--model", "model"},
                      {"--image-size", "image_size"}});
    o = resumed_options(*folder_to_resume, "track", o);
    if (given.given.count("--generations")) {
      o.max_generations = given.max_generations;
      folder_to_resume->config["max_generations"] = o.max_generations;
    }
    o.out = o.resume;
  }
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (o.mpi && !is_sim(o))
    throw UsageError("--mpi with --robot " + o.robot + ": one robot cannot be shared by ranks; run it without --mpi");
  const TrackConfig tc = task_config(o);
  const Anv1Config ac = strategy_config(o);
  check_cli_values(o);
  const int resolved_threads = resolve_threads(o.threads);
  const int threads = is_sim(o) ? std::min(resolved_threads, std::max(o.pop, 1)) : 1;
  if (is_sim(o)) (void)evolution_config(o, resolved_threads);  // --threads' range holds as given
  const EvolutionConfig ec = evolution_config(o, threads);
  std::optional<nao::ScopedInterrupt> ctrl_c;
  if (!is_sim(o)) ctrl_c.emplace();
  Workers workers = make_workers(o, threads, ctrl_c ? &ctrl_c->flag() : nullptr);
  TrackTask task(tc, workers.factory, workers.max_workers);
  try {
    task.prepare(threads);  // a bad URL or model fails before anything is written
  } catch (const nao::InterruptedError&) {
    throw TrackInterrupted("interrupted while connecting to " + o.robot + "; nothing was written");
  }
  nlohmann::json config = o;
  config["command"] = "track";
  const RunFolder folder = resumed ? *folder_to_resume : RunFolder::create(o.out, config);
  Anv1Strategy strategy(ac, tc.shape(), o.seed);
  nlohmann::json spec = o;
  CommandTask evaluator(o.mpi, task, "track", spec);
  if (o.mpi) mpi_note_run_folder(folder.dir.string());
  Evolution ev(strategy, evaluator.task(), ec);

  RunReport report;
  report.generations_flag = "--generations";
  report.title = "track (" + name_of(o.motion) + ", speed " + format_number(o.speed) + ", " + name_of(o.perception) + ")";
  report.fitness_label = "steps centred (of " + std::to_string(tc.steps * tc.trials) + ")";
  report.extend_summary = [&](nlohmann::json& s) {
    s["motion"] = o.motion;
    s["speed"] = o.speed;
    s["steps"] = tc.steps;
    s["trials"] = tc.trials;
    s["goal_steps"] = tc.goal_steps();
    s["perception"] = o.perception;
    s["robot"] = o.robot;
    s["workers"] = threads;
    s["at_goal_final"] = metric(ev.history().back(), "at_goal");
    s["control_net_inputs"] = "LocNet's 10 probabilities + the previous action one-hot (3)";
    if (o.mpi) s["mpi"] = evaluator.summary();
    if (!workers.model_card.empty()) s["model"] = workers.model_card;
    // The champion, the rule and chance on the same fresh episodes (seeds no generation used).
    const Genome champion = ev.champion();
    s["check_episodes"] = o.check_episodes;
    s["centred_fraction"] =
        centred_fraction(task, [&](std::uint64_t) { return task.genome_policy(champion); }, o.seed, o.check_episodes);
    s["reference_centred_fraction"] = {
        {"rule", centred_fraction(task, [](std::uint64_t) { return rule_policy(); }, o.seed, o.check_episodes)},
        {"random", centred_fraction(task, [](std::uint64_t e) { return random_policy(derive_seed(e, {0x4a4d})); },
                                    o.seed, o.check_episodes)}};
  };
  nlohmann::json summary;
  try {
    summary = run_in_folder(ev, folder, resumed.has_value(), report);
  } catch (const nao::InterruptedError&) {
    throw TrackInterrupted("interrupted after " + std::to_string(ev.history().size()) +
                           " saved generation(s); resume with: anv1 track --resume " + folder.dir.string());
  }
  std::printf("%s after %d generation(s) (%s); centred fraction: champion %.3f, rule %.3f, random %.3f; %s\n",
              summary["converged"].get<bool>() ? "converged" : "did not converge", summary["generations"].get<int>(),
              ev.stop_reason().c_str(), summary["centred_fraction"].get<double>(),
              summary["reference_centred_fraction"]["rule"].get<double>(),
              summary["reference_centred_fraction"]["random"].get<double>(), folder.dir.string().c_str());
  return summary;
}

namespace {

const FlagNames kTrackFlags = {
    {"Anv1Config.population", "--pop"},
    {"TrackConfig.hidden", "--hidden"},
    {"TrackConfig.steps", "--steps"},
    {"TrackConfig.trials", "--trials"},
    {"MotionConfig.speed", "--speed"},
    {"EvolutionConfig.max_generations", "--generations"},
    {"EvolutionConfig.threads", "--threads"},
    {"ThreadPool.threads", "--threads"},
    {"HeadWorldConfig.width", "--image-size"},
    {"HeadWorldConfig.height", "--image-size"},
};

std::string track_help(const std::string& flag, const std::string& help, const std::function<void(TrackOptions&)>& spoil) {
  return with_requirement(help, requirement_of(kTrackFlags, flag, [&] {
                            TrackOptions o;
                            spoil(o);
                            check_track(o);
                          }));
}

}  // namespace

void setup_track(CLI::App& root) {
  constexpr int kBadInt = std::numeric_limits<int>::min();
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto o = std::make_shared<TrackOptions>();
  CLI::App* c = root.add_subcommand("track", "Evolve a head controller that keeps a moving object centred (sim or nao sim)");
  c->add_option("--robot", o->robot, "sim, or tcp://host:port of `anv1 nao sim` (it moves the object)")->capture_default_str();
  add_enum_option(*c, "--motion", o->motion,
                  "How the object moves on its arc (within +-60 deg of its start): sine (back and forth), walk "
                  "(seeded random walk), sweep (constant speed, reflecting at the ends)");
  c->add_option("--speed", o->speed,
                track_help("--speed", "Object bearing speed in head increments per perceive-act step",
                           [kNaN](auto& x) { x.speed = kNaN; }))
      ->capture_default_str();
  add_seed(*c, o->seed);
  c->add_option("--pop", o->pop, track_help("--pop", "Population size", [](auto& x) { x.pop = kBadInt; }))
      ->capture_default_str();
  c->add_option("--hidden", o->hidden,
                track_help("--hidden", "Control net hidden units (13 -> hidden -> 3)", [](auto& x) { x.hidden = kBadInt; }))
      ->capture_default_str();
  c->add_option("--steps", o->steps,
                track_help("--steps", "Perceive-act steps per episode", [](auto& x) { x.steps = kBadInt; }))
      ->capture_default_str();
  c->add_option("--trials", o->trials,
                track_help("--trials", "Episodes per individual, each its own start and path (fitness: centred steps summed)",
                           [](auto& x) { x.trials = kBadInt; }))
      ->capture_default_str();
  c->add_option("--generations", o->max_generations,
                track_help("--generations", "Give up after this many generations (with --resume: the new limit)",
                           [](auto& x) { x.max_generations = kBadInt; }))
      ->capture_default_str();
  c->add_option("--converge-count", o->converge_count,
                "Converged when this many end centred in >= 90% of the steps; must be in 1..pop")
      ->capture_default_str();
  c->add_option("--check-episodes", o->check_episodes,
                "Fresh episodes for summary.json's centred fractions (champion, rule, random); must be in 1..10000")
      ->capture_default_str();
  c->add_option("--increment", o->increment_deg,
                track_help("--increment", "HeadYaw change per move, degrees (the unit of --speed)",
                           [kNaN](auto& x) { x.increment_deg = kNaN; }))
      ->capture_default_str();
  add_enum_option(*c, "--perception", o->perception, "locnet (the camera through LocNet) or oracle (sim ground truth)");
  c->add_option("--model", o->model, "LocNet model card (default: the shipped models/locnet.json)");
  c->add_option("--image-size", o->image_size,
                track_help("--image-size", "Simulated camera image side, pixels", [](auto& x) { x.image_size = kBadInt; }))
      ->capture_default_str();
  add_threads(*c, o->threads);
  add_out(*c, o->out, false, "Run folder (config.json, generations.csv, checkpoint, champion, summary.json, PNG)");
  c->add_option("--resume", o->resume, "Continue the run in this folder from its checkpoint");
  c->add_option("--user", o->user, "auth_user for --robot tcp://... (`anv1 nao sim --auth-user`)");
  c->add_option("--token", o->token, "auth_token for --robot tcp://... (not stored in config.json)");
  add_mpi_flag(*c, o->mpi);
  c->callback([o, c] {
    o->given = given_flags(*c);
    try {
      naming_flags(kTrackFlags, [&] { run_track(*o); });
    } catch (const TrackInterrupted& e) {
      std::fprintf(stderr, "anv1: %s\n", e.what());
      std::fflush(stderr);
      std::exit(130);
    }
  });
}

}  // namespace anv1::cli
