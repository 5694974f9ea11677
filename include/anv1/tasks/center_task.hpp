#pragma once
/// \file The object-centering experiment (Aly & Dugan): LocNet's 10-vector feeds an evolved control net
/// (10 -> hidden -> 3) whose argmax moves the head: Move Left, No Movement, Move Right. With two
/// degrees of freedom (CenterConfig::dof 2) the net is 10 -> hidden -> 5, its outputs in HeadCommand
/// order (Move Left, No Movement, Move Right, Move Up, Move Down), the head moves HeadYaw and HeadPitch,
/// the object starts in any of the 9 cells and reward_center_2dof judges each action.
///
/// One individual = `episodes` perceive-act steps on a robot reset to the experiment's start:
/// observe -> perception (LocNet, or the simulator's ground truth) -> control net -> apply. Each step
/// earns the reward of the (cell, action) pair; the paper's reward gives +100 for the action that
/// centres the object: a left-column cell -> Move Left, a centre-column cell -> No Movement, a
/// right-column cell -> Move Right. A step whose object is out of view ("none") earns 0 whatever the
/// action: the paper defines no correct action there, and a one-step controller cannot search.
/// The cell a step is judged on is, by default (Judge::Auto), the ground truth where the robot knows
/// it (the simulator: the reward then says where the object really was) and the perceived one on a
/// robot, which has nothing else. Judge::Perceived and Judge::Truth force either.
///
/// Runs through HeadRobot only, so the same task drives the MuJoCo head or a NAO.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "anv1/core/cell.hpp"
#include "anv1/core/head_robot.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/partitioned_task.hpp"
#include "anv1/tasks/worker_set.hpp"

namespace anv1 {

/// Where the control net's input comes from.
enum class Perception {
  LocNet,  ///< LocNet's probabilities for the camera frame (the paper, the robot)
  Oracle   ///< one-hot of the simulator's ground-truth cell (fast tests; needs a simulator)
};
/// "locnet" | "oracle".
Perception parse_perception(const std::string& s);
const char* perception_name(Perception p);

/// What a step's reward is judged on.
enum class Judge {
  Auto,       ///< Truth where the robot has ground truth, else Perceived
  Perceived,  ///< the perceived class (argmax of the input vector), as on a robot
  Truth,      ///< the simulator's ground-truth cell
  /// The action's effect in the world, never its name (reward_by_effect on the ground truth before
  /// and after it): what a world whose camera or motor changed still judges correctly. Needs a
  /// simulator.
  Effect
};
/// "auto" | "perceived" | "truth" | "effect".
Judge parse_judge(const std::string& s);
const char* judge_name(Judge j);

/// Reward of taking `action` when the object is in `cell`.
using RewardFn = std::function<double(Cell cell, HeadCommand action)>;

/// What a reward function pays for a correct action (before CenterConfig::step_reward scales it).
inline constexpr double kFullStepReward = 100.0;

/// The paper's reward: +100 for the action that moves the object toward the centre column.
double reward_center(Cell cell, HeadCommand action);
/// The 2-DOF reward: +100 when the action moves the object toward the centre cell along an axis on
/// which it is off-centre (left column: Move Left; right column: Move Right; top row: Move Up, which
/// tilts the camera up so the object moves down in view; bottom row: Move Down; a corner cell: either
/// of its two), or is No Movement in the centre cell; 0 otherwise and for None.
double reward_center_2dof(Cell cell, HeadCommand action);
/// Another behaviour from another reward (the paper's point): keep the object in the left third.
/// left column -> No Movement, centre or right column -> Move Right (the object drifts left in view).
double reward_left_third(Cell cell, HeadCommand action);

/// How much nearer the goal region (fraction of the image side) the object must end for an action to
/// count as moving it toward the goal: a tenth of a 10 deg head step, so that a No Movement whose
/// servo settles a little never pays as a move.
inline constexpr double kEffectProgress = 0.02;

/// Which behaviour the reward asks for.
enum class Reward {
  Center,    ///< reward_center (the paper)
  LeftThird  ///< reward_left_third
};
/// "center" | "left-third"; throws std::invalid_argument otherwise.
Reward parse_reward(const std::string& s);
const char* reward_name(Reward r);
/// The reward function of `r`; throws std::invalid_argument for a value outside the enum.
RewardFn reward_function(Reward r);
/// The goal region of `goal` in normalised image coordinates: u (and with dof 2, v) in [lo, hi].
/// Center: the middle third (the centre column; with dof 2 the centre cell); LeftThird: u in [0, 1/3].
struct GoalRegion {
  double u_lo, u_hi, v_lo, v_hi;
  bool use_v;
};
GoalRegion goal_region(Reward goal, int dof);
/// Distance of the object's projected centre from the region (0 inside), in image fractions.
double goal_distance(const GoalRegion& region, const GroundTruth& where);
/// Judge::Effect's reward for one action: kFullStepReward when the object is in view before and after
/// it and either ends at least kEffectProgress nearer the goal region, or was inside it and stays
/// inside; 0 otherwise.
double reward_by_effect(const GoalRegion& region, const GroundTruth& before, const GroundTruth& after);
/// The action a reward pays most for in `cell` (NoMovement when all pay the same, e.g. for None).
HeadCommand best_action(const RewardFn& reward, Cell cell);

/// What each worker uses: a robot and, for LocNet perception, a classifier of its frames.
struct CenterWorker {
  std::unique_ptr<HeadRobot> robot;
  /// Camera frame -> 10 probabilities in Cell order. Empty with Perception::Oracle.
  std::function<std::array<float, kNumCells>(const Image&)> classify;
};

/// The control net's perception of the robot's view now, kNumCells values in Cell order written to
/// `out`: LocNet's probabilities of a camera frame (Perception::LocNet, w.classify), or the one-hot of
/// `truth`'s cell (Perception::Oracle; std::runtime_error without truth). Shared by the head tasks.
void perceive(CenterWorker& w, Perception perception, const std::optional<GroundTruth>& truth, float* out);

/// Settings of the centering task; validated by the constructor.
struct CenterConfig {
  /// Where the object starts: a middle-row start (left, center, right) with dof 1, any of the 9 with dof 2.
  StartSide start = StartSide::Left;
  /// When not empty, each individual runs one episode from each of these starts (replacing `start`),
  /// with the same reset seed; its fitness is their sum, and it is at the maximum when every step of
  /// every episode is correct. The same rule as `start` for each.
  std::vector<StartSide> starts;
  /// Controlled joints, 1..2: 1 HeadYaw (the paper: 3 actions, reward), 2 HeadYaw and HeadPitch (5
  /// actions, reward_center_2dof; needs Reward::Center).
  int dof = 1;
  int episodes = 5;                        ///< perceive-act steps per individual, 1..1000
  int hidden = 10;                         ///< control net hidden units, 1..1024
  Activation hidden_activation = Activation::Tanh;
  Perception perception = Perception::LocNet;
  Judge judge = Judge::Auto;
  Reward reward = Reward::Center;
  double step_reward = 100.0;              ///< what reward_center pays; max fitness = episodes * this

  void validate() const;
  /// The control net's shape: 10 -> hidden -> 3 (dof 1) or 5 (dof 2), linear outputs (argmax).
  MlpShape shape() const;
  /// Highest fitness an individual can score (episodes x step_reward). A sum of scaled rewards may
  /// round below it (5 x 13.7 < 68.5): count EpisodeTrace::correct to know who reached it.
  double max_fitness() const { return episodes * step_reward * static_cast<double>(start_list().size()); }
  /// `starts`, or {start} when it is empty.
  std::vector<StartSide> start_list() const { return starts.empty() ? std::vector<StartSide>{start} : starts; }
};

/// What one individual did, step by step.
struct EpisodeTrace {
  std::vector<Cell> perceived;    ///< argmax of the control net's input, per step
  std::vector<Cell> truth;        ///< ground truth before the step (None where unknown)
  std::vector<HeadCommand> actions;
  bool has_truth = false;         ///< whether the robot knows the truth (a simulator)
  Cell final_truth = Cell::None;  ///< ground truth after the last step (None where unknown)
  double final_yaw = 0;
  double final_pitch = 0;         ///< HeadPitch after the last step (read with dof 2 only, else 0)
  double fitness = 0;
  int correct = 0;                ///< steps whose action earned the full reward (kFullStepReward)
  /// Whether every step was correct: the maximum, counted rather than compared as a float sum.
  bool at_max() const { return correct == static_cast<int>(actions.size()) && !actions.empty(); }
};

/// The centering stop rule: at least `count` individuals at the maximum, read from the task's
/// "at_max" metric (correct actions counted), never from a comparison of fitness sums.
std::function<bool(const Evaluation&)> stop_when_at_max(int count);

/// The task. Workers are made on first use by `make_worker`, at most one per pool thread and at most
/// `max_workers` (1 for a physical robot: individuals then run one after another on it).
class CenterTask : public PartitionedTask {
 public:
  using WorkerFactory = std::function<CenterWorker()>;
  CenterTask(CenterConfig config, WorkerFactory make_worker, int max_workers);
  ~CenterTask() override;

  /// evaluate() (PartitionedTask): fitness of every individual; reset seeds derive from (run seed,
  /// generation, individual). Metrics: "at_max" (individuals with every step correct),
  /// "perception_accuracy" where ground truth exists. Records: {fitness, at max (0/1), steps with ground
  /// truth, of them perceived right}.
  int record_width() const override { return 4; }
  void evaluate_subset(const Population& genomes, const std::vector<int>& individuals, const EvalContext& ctx,
                       double* records) override;
  Evaluation combine(const std::vector<double>& records, int n) const override;

  /// Makes the first `count` workers now (connects to a robot, loads models), so that a bad robot URL
  /// or model fails before a run writes anything. Returns whether worker 0's robot has ground truth.
  bool prepare(int count);

  /// Runs one genome from `start` for `steps` steps (the closing check, replays), on worker 0.
  EpisodeTrace run_episode(const Genome& genome, StartSide start, int steps, std::uint64_t seed);

  const CenterConfig& config() const { return config_; }

 private:
  EpisodeTrace run(CenterWorker& w, const Genome& genome, StartSide start, int steps, std::uint64_t seed) const;

  CenterConfig config_;
  RewardFn reward_;  // unscaled: kFullStepReward for a correct action
  double scale_ = 1;  // step_reward / kFullStepReward
  std::vector<StartSide> starts_;  // config_.start_list()
  WorkerSet<CenterWorker> workers_;
};

}  // namespace anv1
