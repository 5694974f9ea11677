#include "anv1/tasks/center_task.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"

namespace anv1 {

Perception parse_perception(const std::string& s) {
  if (s == "locnet") return Perception::LocNet;
  if (s == "oracle") return Perception::Oracle;
  throw std::invalid_argument("perception must be locnet or oracle, got '" + s + "'");
}
const char* perception_name(Perception p) { return p == Perception::LocNet ? "locnet" : "oracle"; }

Judge parse_judge(const std::string& s) {
  if (s == "auto") return Judge::Auto;
  if (s == "perceived") return Judge::Perceived;
  if (s == "truth") return Judge::Truth;
  if (s == "effect") return Judge::Effect;
  throw std::invalid_argument("judge must be auto, perceived, truth or effect, got '" + s + "'");
}
const char* judge_name(Judge j) {
  switch (j) {
    case Judge::Auto: return "auto";
    case Judge::Perceived: return "perceived";
    case Judge::Truth: return "truth";
    case Judge::Effect: return "effect";
  }
  return "?";
}

double reward_center(Cell cell, HeadCommand action) {
  auto col = cell_column(cell);
  if (!col) return 0.0;
  static constexpr HeadCommand kCorrect[3] = {HeadCommand::MoveLeft, HeadCommand::NoMovement, HeadCommand::MoveRight};
  return action == kCorrect[*col] ? kFullStepReward : 0.0;
}

double reward_center_2dof(Cell cell, HeadCommand action) {
  auto col = cell_column(cell);
  auto row = cell_row(cell);
  if (!col || !row) return 0.0;
  if (*col == 1 && *row == 1) return action == HeadCommand::NoMovement ? kFullStepReward : 0.0;
  // Toward the centre: a left-column object needs the head turned left, a top-row one the camera up.
  const bool correct = (*col == 0 && action == HeadCommand::MoveLeft) || (*col == 2 && action == HeadCommand::MoveRight) ||
                       (*row == 0 && action == HeadCommand::MoveUp) || (*row == 2 && action == HeadCommand::MoveDown);
  return correct ? kFullStepReward : 0.0;
}

double reward_left_third(Cell cell, HeadCommand action) {
  auto col = cell_column(cell);
  if (!col) return 0.0;
  HeadCommand correct = *col == 0 ? HeadCommand::NoMovement : HeadCommand::MoveRight;
  return action == correct ? kFullStepReward : 0.0;
}


RewardFn reward_function(Reward r) {
  switch (r) {
    case Reward::Center: return reward_center;
    case Reward::LeftThird: return reward_left_third;
  }
  throw std::invalid_argument("reward_function: no reward " + std::to_string(static_cast<int>(r)));
}

GoalRegion goal_region(Reward goal, int dof) {
  constexpr double kThird = 1.0 / 3.0;
  if (goal == Reward::LeftThird) return {0.0, kThird, kThird, 2 * kThird, dof == 2};
  return {kThird, 2 * kThird, kThird, 2 * kThird, dof == 2};
}

double goal_distance(const GoalRegion& region, const GroundTruth& where) {
  auto off = [](double x, double lo, double hi) { return std::max({lo - x, 0.0, x - hi}); };
  const double du = off(where.u, region.u_lo, region.u_hi);
  const double dv = region.use_v ? off(where.v, region.v_lo, region.v_hi) : 0.0;
  return std::hypot(du, dv);
}

double reward_by_effect(const GoalRegion& region, const GroundTruth& before, const GroundTruth& after) {
  if (before.cell == Cell::None || after.cell == Cell::None) return 0.0;
  const double d0 = goal_distance(region, before), d1 = goal_distance(region, after);
  const bool held = d0 == 0.0 && d1 == 0.0;
  return held || d1 <= d0 - kEffectProgress ? kFullStepReward : 0.0;
}

HeadCommand best_action(const RewardFn& reward, Cell cell) {
  HeadCommand best = HeadCommand::NoMovement;
  double best_r = reward(cell, best);
  for (HeadCommand a : {HeadCommand::MoveLeft, HeadCommand::MoveRight, HeadCommand::MoveUp, HeadCommand::MoveDown})
    if (reward(cell, a) > best_r) best = a, best_r = reward(cell, a);
  return best;
}

void perceive(CenterWorker& w, Perception perception, const std::optional<GroundTruth>& truth, float* out) {
  if (perception == Perception::Oracle) {
    if (!truth) throw std::runtime_error("oracle perception needs a simulator's ground truth; this robot has none");
    std::fill(out, out + kNumCells, 0.0f);
    out[static_cast<int>(truth->cell)] = 1.0f;
  } else {
    const auto probs = w.classify(w.robot->observe());
    std::copy(probs.begin(), probs.end(), out);
  }
}

void CenterConfig::validate() const {
  require_in("CenterConfig.episodes", episodes, 1, 1000);
  require_in("CenterConfig.hidden", hidden, 1, 1024);
  require_above("CenterConfig.step_reward", step_reward, 0.0);
  require(reward == Reward::Center || reward == Reward::LeftThird, "CenterConfig.reward", "center or left-third",
          std::to_string(static_cast<int>(reward)));
  require_in("CenterConfig.dof", dof, 1, 2);
  require(judge == Judge::Auto || judge == Judge::Perceived || judge == Judge::Truth || judge == Judge::Effect,
          "CenterConfig.judge", "auto, perceived, truth or effect", std::to_string(static_cast<int>(judge)));
  require(starts.size() <= static_cast<std::size_t>(kNumStartSides), "CenterConfig.starts",
          "at most " + std::to_string(kNumStartSides) + " starts", std::to_string(starts.size()));
  for (StartSide s : start_list()) {
    const std::string field = starts.empty() ? "CenterConfig.start" : "CenterConfig.starts";
    require(is_start_side(s), field, "one of the 9 starts", std::to_string(static_cast<int>(s)));
    if (dof == 1)
      require(is_middle_row(s), field, "left, center or right with dof 1 (the others need dof 2)",
              std::string("'") + start_side_name(s) + "'");
  }
  if (dof == 2) require(reward == Reward::Center, "CenterConfig.reward", "center with dof 2", reward_name(reward));
}

MlpShape CenterConfig::shape() const {
  return MlpShape({kNumCells, hidden, head_command_count(dof)}, hidden_activation, Activation::Linear);
}

CenterTask::CenterTask(CenterConfig config, WorkerFactory make_worker, int max_workers)
    : config_(std::move(config)),
      workers_(std::move(make_worker), max_workers,
               [perception = config_.perception](const CenterWorker& w) {
                 if (!w.robot) throw std::runtime_error("CenterTask: the worker factory returned no robot");
                 if (perception == Perception::LocNet && !w.classify)
                   throw std::runtime_error("CenterTask: LocNet perception needs a classifier in every worker");
               },
               "CenterTask") {
  config_.validate();
  reward_ = config_.dof == 2 ? RewardFn(reward_center_2dof) : reward_function(config_.reward);
  starts_ = config_.start_list();
  scale_ = config_.step_reward / kFullStepReward;
}

CenterTask::~CenterTask() = default;

EpisodeTrace CenterTask::run(CenterWorker& w, const Genome& genome, StartSide start, int steps,
                             std::uint64_t seed) const {
  const MlpShape shape = config_.shape();
  if (genome.size() != shape.num_params())
    throw std::invalid_argument("center: genome has " + std::to_string(genome.size()) + " parameters, the " +
                                shape.describe() + " control net needs " + std::to_string(shape.num_params()));
  Mlp net(shape);
  EpisodeTrace t;
  w.robot->reset(start, seed);
  Eigen::VectorXf input(kNumCells), out(head_command_count(config_.dof));
  const GoalRegion goal = goal_region(config_.reward, config_.dof);
  std::optional<GroundTruth> truth = w.robot->ground_truth();  // before each step: the last one's after
  for (int s = 0; s < steps; ++s) {
    perceive(w, config_.perception, truth, input.data());
    const Cell perceived = static_cast<Cell>(argmax(input));
    net.forward(genome, input, out);
    const auto action = static_cast<HeadCommand>(argmax(out));
    Cell judged = perceived;
    if ((config_.judge == Judge::Truth || config_.judge == Judge::Effect) && !truth)
      throw std::runtime_error(std::string("judging by ") +
                               (config_.judge == Judge::Truth ? "ground truth" : "effect") +
                               " needs a simulator; this robot has none");
    if (config_.judge != Judge::Perceived && truth) judged = truth->cell;
    t.perceived.push_back(perceived);
    t.truth.push_back(truth ? truth->cell : Cell::None);
    t.actions.push_back(action);
    w.robot->apply(action);
    std::optional<GroundTruth> after = w.robot->ground_truth();
    if (config_.judge == Judge::Effect && !after)
      throw std::runtime_error("judging by effect needs a simulator; this robot has none");
    const double paid = config_.judge == Judge::Effect ? reward_by_effect(goal, *truth, *after) : reward_(judged, action);
    t.fitness += scale_ * paid;
    t.correct += paid == kFullStepReward;
    truth = after;
  }
  t.has_truth = truth.has_value();
  t.final_truth = truth ? truth->cell : Cell::None;
  t.final_yaw = w.robot->yaw();
  if (config_.dof == 2) t.final_pitch = w.robot->pitch();  // 1-DOF: no extra call on a robot's wire
  return t;
}

void CenterTask::evaluate_subset(const Population& genomes, const std::vector<int>& individuals,
                                 const EvalContext& ctx, double* records) {
  const int n = static_cast<int>(genomes.cols());
  if (static_cast<int>(individuals.size()) != n)
    throw std::invalid_argument("CenterTask: " + std::to_string(individuals.size()) + " indices for " +
                                std::to_string(n) + " genomes");
  workers_.run(n, ctx.pool, [&](int k, CenterWorker& worker) {
    const int i = individuals[static_cast<std::size_t>(k)];
    const std::uint64_t seed =
        derive_seed(ctx.seed, {static_cast<std::uint64_t>(ctx.generation), static_cast<std::uint64_t>(i)});
    double fitness = 0;
    bool at_max = true;
    int seen = 0, right = 0;
    for (StartSide start : starts_) {
      const EpisodeTrace t = run(worker, genomes.col(k), start, config_.episodes, seed);
      fitness += t.fitness;
      at_max = at_max && t.at_max();
      if (t.has_truth)  // a robot has nothing to score perception against
        for (std::size_t s = 0; s < t.perceived.size(); ++s) {
          ++seen;
          right += t.perceived[s] == t.truth[s];
        }
    }
    double* r = records + static_cast<std::size_t>(k) * 4;
    r[0] = fitness;
    r[1] = at_max ? 1 : 0;
    r[2] = seen;
    r[3] = right;
  });
}

Evaluation CenterTask::combine(const std::vector<double>& records, int n) const {
  if (n < 0 || records.size() != static_cast<std::size_t>(n) * 4)
    throw std::invalid_argument("CenterTask::combine: " + std::to_string(records.size()) + " values for " +
                                std::to_string(n) + " records of 4");
  Evaluation e;
  long long at_max = 0, seen = 0, right = 0;  // counts: exact whatever the order
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    const double* r = &records[i * 4];
    e.fitness.push_back(r[0]);
    at_max += static_cast<long long>(r[1]);
    seen += static_cast<long long>(r[2]);
    right += static_cast<long long>(r[3]);
  }
  e.metrics.emplace_back("at_max", static_cast<double>(at_max));
  if (seen) e.metrics.emplace_back("perception_accuracy", static_cast<double>(right) / static_cast<double>(seen));
  return e;
}

std::function<bool(const Evaluation&)> stop_when_at_max(int count) {
  return [count](const Evaluation& e) {
    for (const auto& m : e.metrics)
      if (m.first == "at_max") return m.second >= count;
    throw std::logic_error("stop_when_at_max: the evaluation has no at_max metric (not a CenterTask's)");
  };
}

bool CenterTask::prepare(int count) {
  workers_.make(count);
  return workers_.get(0).robot->ground_truth().has_value();
}

EpisodeTrace CenterTask::run_episode(const Genome& genome, StartSide start, int steps, std::uint64_t seed) {
  return run(workers_.get(0), genome, start, steps, seed);
}

}  // namespace anv1
