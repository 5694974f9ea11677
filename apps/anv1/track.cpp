// `anv1 track`: evolve a head controller that keeps a moving object centred, on the simulated head or
// over the qi protocol against `anv1 nao sim`, and compare it with a hand-written rule and chance.
#include "track.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>

#include "anv1/core/angles.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"
#include "commands.hpp"
#include "mpi_run.hpp"
#include "worker_locnet.hpp"

namespace anv1::cli {

namespace {

constexpr int kMaxCheckEpisodes = 10000;

TrackConfig task_config(const TrackOptions& o) {
  TrackConfig c;
  c.motion.motion = o.motion;
  c.motion.speed = o.speed;
  c.motion.increment = o.increment_deg * kPi / 180.0;
  c.steps = o.steps;
  c.trials = o.trials;
  c.hidden = o.hidden;
  c.memory = policy_memory(o);
  c.perception = o.perception;
  c.validate();
  return c;
}

EvolutionConfig evolution_config(const TrackOptions& o, int threads) {
  return head_evolution(o, threads, stop_when_at_goal(o.converge_count), "centred in >= 90% of their steps");
}

using Workers = HeadWorkers<TrackWorker>;

Workers make_workers(const TrackOptions& o, int threads, const std::atomic<bool>* cancel) {
  Workers w;
  const WorkerLocNet locnet = load_worker_locnet(o.perception, o.model);
  w.model_card = locnet.card;
  auto classifier = [locnet] { return locnet.classifier(); };
  if (is_sim(o)) {
    const HeadWorldConfig hc = head_world_config(o, false);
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
    return w;
  }
  const nao::NaoHeadConfig nc = robot_config(o, false, cancel);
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
  return w;
}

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

// ANv1's settings (ANv2's base) of a tracking run: the head commands' with the control net's init.
Anv1Config strategy_base(const TrackOptions& o) {
  Anv1Config c = head_strategy(o.pop);
  c.init = policy_init(c.init, o);
  return c;
}

// The probes ANv2 compares trackers on: each cell LocNet can report (one-hot) with each previous action.
Eigen::MatrixXf track_probes() {
  const int actions = kTrackInputs - kNumCells;
  Eigen::MatrixXf p = Eigen::MatrixXf::Zero(kTrackInputs, kNumCells * actions);
  for (int c = 0; c < kNumCells; ++c)
    for (int a = 0; a < actions; ++a) {
      p(c, c * actions + a) = 1;
      p(kNumCells + a, c * actions + a) = 1;
    }
  return p;
}

}  // namespace

const OptionTable<TrackOptions>& track_table() {
  using O = TrackOptions;
  static const OptionTable<O> table(
      {head_option<O>("--robot", "sim, or tcp://host:port of `anv1 nao sim` (it moves the object)"),
       option<O>("--motion", "motion", &O::motion,
                 "How the object moves on its arc (within +-60 deg of its start): sine (back and forth), walk "
                 "(seeded random walk), sweep (constant speed, reflecting at the ends)"),
       option<O>("--speed", "speed", &O::speed, "Object bearing speed in head increments per perceive-act step")
           .field("MotionConfig.speed"),
       head_option<O>("--algo"), head_option<O>("--seed"), sweep_option<O>("--seeds"),
       sweep_option<O>("--first-seed"), head_option<O>("--pop"),
       head_option<O>("--hidden", "Control net hidden units (13 -> hidden -> 3)").field("TrackConfig.hidden"),
       policy_option<O>("--policy"), policy_option<O>("--history"), policy_option<O>("--memory-init"),
       option<O>("--steps", "steps", &O::steps, "Perceive-act steps per episode").field("TrackConfig.steps"),
       option<O>("--trials", "trials", &O::trials,
                 "Episodes per individual, each its own start and path (fitness: centred steps summed)")
           .field("TrackConfig.trials"),
       head_option<O>("--generations"),
       head_option<O>("--converge-count", "Converged when this many end centred in >= 90% of the steps"),
       option<O>("--check-episodes", "check_episodes", &O::check_episodes,
                 "Fresh episodes for summary.json's centred fractions (champion, rule, random)"),
       head_option<O>("--increment", "HeadYaw change per move, degrees (the unit of --speed)"),
       head_option<O>("--perception"), head_option<O>("--model"), head_option<O>("--image-size"),
       head_option<O>("--anv2-without"), head_option<O>("--anv2-elite"), head_option<O>("--anv2-immigrants"),
       head_option<O>("--anv2-change-immigrants"), head_option<O>("--anv2-stagnation"), head_option<O>("--threads"),
       head_option<O>("--out", "Run folder (config.json, generations.csv, checkpoint, champion, summary.json, PNG)"),
       head_option<O>("--resume", "Continue the run in this folder from its checkpoint"),
       head_option<O>("--auth-user"), head_option<O>("--auth-token"), head_option<O>("--ca"), head_option<O>("--quiet"),
       head_option<O>("--mpi")},
      check_track);
  return table;
}

void to_json(nlohmann::json& j, const TrackOptions& o) { track_table().write(j, o); }
void from_json(const nlohmann::json& j, TrackOptions& o) { track_table().read(j, o); }

void check_track(const TrackOptions& o) {
  check_head_values(o);  // --increment first: the motion's increment is in radians, the flag in degrees
  (void)task_config(o);
  strategy_base(o).validate();
  require_in("--check-episodes", o.check_episodes, 1, kMaxCheckEpisodes);
  (void)evolution_config(o, head_threads(o));
  if (is_sim(o)) (void)head_world_config(o, false);
}

std::unique_ptr<TrackTask> make_track_task(const TrackOptions& o, int threads) {
  check_track(o);
  const int t = std::min(threads, std::max(o.pop, 1));
  Workers workers = make_workers(o, t, nullptr);
  return std::make_unique<TrackTask>(task_config(o), workers.factory, workers.max_workers);
}

nlohmann::json run_track(const TrackOptions& given) {
  const OpenedRun<TrackOptions> opened =
      open_run(track_table(), "track", given, {{"anv2_without", "anv2_elite", "anv2_immigrants", "anv2_change_immigrants",
                "anv2_stagnation", "seeds", "first_seed"}, {{"max_generations", "generations"}},
                {{"algo", "anv1"}, {"policy", "feedforward"}, {"history", 0}, {"memory_init", 0.0}}});
  const TrackOptions& o = opened.options;
  check_track(o);
  check_sweep(o, o.given);
  if (o.mpi && !mpi_lead(o.threads)) return nullptr;  // a worker rank: served rank 0, done
  if (o.seeds > 0)
    return run_sweep<TrackOptions>(opened, "track", "track-run", run_track, head_threads(o), [](const nlohmann::json& s) {
      return nlohmann::json{{"champion_fitness", s.at("champion_fitness")},
                            {"champion_centred_fraction", s.at("centred_fraction")},
                            {"rule_centred_fraction", s.at("reference_centred_fraction").at("rule")},
                            {"random_centred_fraction", s.at("reference_centred_fraction").at("random")}};
    });
  const TrackConfig tc = task_config(o);
  const int threads = head_threads(o);
  const EvolutionConfig ec = evolution_config(o, threads);
  HeadRun head("track", o);
  Workers workers = make_workers(o, threads, head.cancel());
  TrackTask task(tc, workers.factory, workers.max_workers);
  head.connect([&] { task.prepare(threads); });  // a bad URL or model fails before anything is written
  nlohmann::json config = o;
  config["command"] = "track";
  const RunFolder folder = RunFolder::for_run(opened.resumed, o.out, config);
  const std::unique_ptr<Strategy> strategy = make_head_strategy(o, strategy_base(o), tc.shape(), track_probes(), o.seed);
  CommandTask evaluator(o.mpi, task, "track", nlohmann::json(o));
  if (o.mpi) mpi_note_run_folder(folder.dir.string());
  Evolution ev(*strategy, evaluator.task(), ec);

  RunReport report;
  report.mpi_summary = [&] { return evaluator.summary(); };
  report.title = "track (" + name_of(o.motion) + ", speed " + format_number(o.speed) + ", " + name_of(o.perception) + ")";
  report.fitness_label = "steps centred (of " + std::to_string(tc.steps * tc.trials) + ")";
  report.extend_summary = [&](nlohmann::json& s) {
    s["algo"] = o.algo;
    s["motion"] = o.motion;
    s["speed"] = o.speed;
    s["steps"] = tc.steps;
    s["trials"] = tc.trials;
    s["goal_steps"] = tc.goal_steps();
    s["perception"] = o.perception;
    s["robot"] = o.robot;
    s["at_goal_final"] = metric(ev.history().back(), "at_goal");
    s["policy"] = o.policy;
    s["history"] = o.history;
    s["control_net_inputs"] = "LocNet's 10 probabilities + the previous action one-hot (3)";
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
  const nlohmann::json summary = head.run(ev, folder, opened.resumed.has_value(), report);
  if (!runs_silenced())
    std::fprintf(stderr, "%s after %d generation(s) (%s); centred fraction: champion %.3f, rule %.3f, random %.3f; %s\n",
                 summary["converged"].get<bool>() ? "converged" : "did not converge", summary["generations"].get<int>(),
                 ev.stop_reason().c_str(), summary["centred_fraction"].get<double>(),
                 summary["reference_centred_fraction"]["rule"].get<double>(),
                 summary["reference_centred_fraction"]["random"].get<double>(), folder.dir.string().c_str());
  print_result(o.quiet, summary);
  return summary;
}

void setup_track(CLI::App& root) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* c = root.add_subcommand("track", "Evolve a head controller that keeps a moving object centred (sim or nao sim)");
  track_table().add_to(*c, *o);
  c->callback([o, c] {
    o->given = track_table().given(*c);
    run_head_command(track_table().flag_names(), [&] { run_track(*o); });
  });
}

}  // namespace anv1::cli
