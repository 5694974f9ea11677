// Tracking a moving object (anv1/tasks/track_task.hpp).
#include "anv1/tasks/track_task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/evolve/recurrent.hpp"

namespace anv1 {

void TrackConfig::validate() const {
  motion.validate();
  require_in("TrackConfig.steps", steps, 1, 1000);
  require_in("TrackConfig.hidden", hidden, 1, 1024);
  require_in("TrackConfig.trials", trials, 1, 100);
  require_in("TrackConfig.memory.history", memory.history, 0, kMaxMlpHistory);
  require(perception == Perception::LocNet || perception == Perception::Oracle, "TrackConfig.perception",
          "locnet or oracle", std::to_string(static_cast<int>(perception)));
  require(goal_fraction > 0.0 && goal_fraction <= 1.0, "TrackConfig.goal_fraction", "in (0, 1]",
          format_number(goal_fraction));
}

MlpShape TrackConfig::shape() const {
  return MlpShape({kTrackInputs, hidden, 3}, hidden_activation, Activation::Linear, memory);
}

int TrackConfig::goal_steps() const {
  // A tiny margin so that 0.9 * 30 (27.000000000000004 in doubles) asks for 27, not 28.
  return static_cast<int>(std::ceil(goal_fraction * steps * trials - 1e-9));
}

HeadCommand track_rule(Cell perceived) {
  const auto col = cell_column(perceived);
  if (!col) return HeadCommand::NoMovement;
  static constexpr HeadCommand kByColumn[3] = {HeadCommand::MoveLeft, HeadCommand::NoMovement, HeadCommand::MoveRight};
  return kByColumn[*col];
}

TrackPolicy rule_policy() {
  return {[](const Eigen::VectorXf& p, HeadCommand) { return track_rule(static_cast<Cell>(argmax(p))); }};
}

TrackPolicy random_policy(std::uint64_t seed) {
  auto rng = std::make_shared<Rng>(seed);
  return {[rng](const Eigen::VectorXf&, HeadCommand) { return static_cast<HeadCommand>(rng->next() % 3); }};
}

std::function<bool(const Evaluation&)> stop_when_at_goal(int count) {
  return [count](const Evaluation& e) {
    for (const auto& m : e.metrics)
      if (m.first == "at_goal") return m.second >= count;
    throw std::logic_error("stop_when_at_goal: the evaluation has no at_goal metric (not a TrackTask's)");
  };
}

TrackTask::TrackTask(TrackConfig config, WorkerFactory make_worker, int max_workers)
    : config_(std::move(config)),
      workers_(std::move(make_worker), max_workers,
               [perception = config_.perception](const TrackWorker& w) {
                 if (!w.head.robot) throw std::runtime_error("TrackTask: the worker factory returned no robot");
                 if (!w.mover.azimuth || !w.mover.set_azimuth)
                   throw std::runtime_error("TrackTask: the worker factory returned no object mover");
                 if (perception == Perception::LocNet && !w.head.classify)
                   throw std::runtime_error("TrackTask: LocNet perception needs a classifier in every worker");
               },
               "TrackTask") {
  config_.validate();
}

TrackTask::~TrackTask() = default;

TrackPolicy TrackTask::genome_policy(const Genome& genome) const {
  const MlpShape shape = config_.shape();
  if (genome.size() != shape.num_params())
    throw std::invalid_argument("track: genome has " + std::to_string(genome.size()) + " parameters, the " +
                                shape.describe() + " control net needs " + std::to_string(shape.num_params()));
  struct State {
    RecurrentMlp net;
    Genome genome;
    Eigen::VectorXf input = Eigen::VectorXf(kTrackInputs), out = Eigen::VectorXf(3);
  };
  auto st = std::make_shared<State>(State{RecurrentMlp(shape), genome});
  TrackPolicy policy;
  policy.act = [st](const Eigen::VectorXf& p, HeadCommand previous) {
    st->input.head(kNumCells) = p;
    st->input.tail(3).setZero();
    st->input[kNumCells + static_cast<int>(previous)] = 1.0f;
    st->net.step_unchecked(0, st->genome.data(), st->input.data(), st->out.data());
    return static_cast<HeadCommand>(argmax(st->out));
  };
  policy.reset = [st] { st->net.reset(); };
  return policy;
}

TrackTrace TrackTask::run(TrackWorker& w, const TrackPolicy& policy, std::uint64_t seed) const {
  HeadRobot& robot = *w.head.robot;
  robot.reset(StartSide::Center, derive_seed(seed, {1}));
  const double start = w.mover.azimuth();
  TrackTrace t;
  t.offsets = object_path(config_.motion, config_.steps, derive_seed(seed, {2}));
  Eigen::VectorXf perception(kNumCells);
  HeadCommand previous = HeadCommand::NoMovement;
  policy.reset();
  for (int k = 0; k < config_.steps; ++k) {
    const auto truth = robot.ground_truth();
    if (!truth) throw std::runtime_error("tracking needs a simulator's ground truth; this robot has none");
    perceive(w.head, config_.perception, truth, perception.data());
    const HeadCommand action = policy.act(perception, previous);
    if (static_cast<int>(action) < 0 || static_cast<int>(action) > 2)
      throw std::logic_error("track: a policy returned a command outside the three yaw actions");
    robot.apply(action);
    w.mover.set_azimuth(start + t.offsets[static_cast<std::size_t>(k)]);
    const auto end = robot.ground_truth();
    if (!end) throw std::runtime_error("tracking needs a simulator's ground truth; this robot has none");
    t.perceived.push_back(static_cast<Cell>(argmax(perception)));
    t.seen_truth.push_back(truth->cell);
    t.actions.push_back(action);
    t.end_truth.push_back(end->cell);
    t.centred += end->cell == Cell::Center;
    previous = action;
  }
  return t;
}

void TrackTask::evaluate_subset(const Population& genomes, const std::vector<int>& individuals,
                                const EvalContext& ctx, double* records) {
  const int n = static_cast<int>(genomes.cols());
  if (static_cast<int>(individuals.size()) != n)
    throw std::invalid_argument("TrackTask: " + std::to_string(individuals.size()) + " indices for " +
                                std::to_string(n) + " genomes");
  const int goal = config_.goal_steps();
  workers_.run(n, ctx.pool, [&](int k, TrackWorker& worker) {
    const int i = individuals[static_cast<std::size_t>(k)];
    const auto g = static_cast<std::uint64_t>(ctx.generation), ind = static_cast<std::uint64_t>(i);
    const TrackPolicy policy = genome_policy(genomes.col(k));
    int centred = 0, seen = 0, right = 0;
    for (int trial = 0; trial < config_.trials; ++trial) {
      // The first trial's seed is the one-trial task's, so trials 1 gives the runs it always gave.
      const std::uint64_t seed = trial == 0 ? derive_seed(ctx.seed, {g, ind})
                                            : derive_seed(ctx.seed, {g, ind, static_cast<std::uint64_t>(trial)});
      const TrackTrace t = run(worker, policy, seed);
      centred += t.centred;
      seen += static_cast<int>(t.perceived.size());
      for (std::size_t s = 0; s < t.perceived.size(); ++s) right += t.perceived[s] == t.seen_truth[s];
    }
    double* r = records + static_cast<std::size_t>(k) * 4;
    r[0] = centred;
    r[1] = centred >= goal ? 1 : 0;
    r[2] = seen;
    r[3] = right;
  });
}

Evaluation TrackTask::combine(const std::vector<double>& records, int n) const {
  if (n < 0 || records.size() != static_cast<std::size_t>(n) * 4)
    throw std::invalid_argument("TrackTask::combine: " + std::to_string(records.size()) + " values for " +
                                std::to_string(n) + " records of 4");
  Evaluation e;
  long long at_goal = 0, seen = 0, right = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const double* r = &records[i * 4];
    e.fitness.push_back(r[0]);
    at_goal += static_cast<long long>(r[1]);
    seen += static_cast<long long>(r[2]);
    right += static_cast<long long>(r[3]);
  }
  e.metrics.emplace_back("at_goal", static_cast<double>(at_goal));
  if (seen) e.metrics.emplace_back("perception_accuracy", static_cast<double>(right) / static_cast<double>(seen));
  return e;
}

void TrackTask::prepare(int count) {
  workers_.make(count);
  if (!workers_.get(0).head.robot->ground_truth())
    throw std::runtime_error("tracking needs a simulator's ground truth; this robot has none");
}

TrackTrace TrackTask::run_episode(const TrackPolicy& policy, std::uint64_t seed) {
  return run(workers_.get(0), policy, seed);
}

}  // namespace anv1
