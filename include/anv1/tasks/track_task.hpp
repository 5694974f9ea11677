#pragma once
/// \file Tracking a moving object (issue 15, part 2): the head starts pointed at the object, which then
/// moves on an arc around the head (object_motion.hpp); an evolved control net keeps it in view.
///
/// One individual = `steps` perceive-act steps from a fresh start (the object in the centre cell):
/// perceive (LocNet, or the simulator's ground truth) -> control net -> apply the action -> the object
/// moves one step of its path -> judge. Fitness = the number of steps that end with the object's true
/// cell the centre cell. The object moves between the action and the judgment, so a controller that
/// only reacts to where the object is now falls behind a moving one: it has to anticipate.
///
/// 1-DOF (HeadYaw), the paper's three actions: the object moves in bearing only.
///
/// The control net's input: LocNet's 10 probabilities plus its own previous action, one-hot (3), so
/// 13 -> hidden -> 3. Why the previous action rather than the previous LocNet output: one frame says
/// where the object is, not which way it is going; the previous action together with where the object
/// is now does (turned left and the object is still left of centre: it is moving left). The action is
/// the net's own, exact, 3 numbers; the previous LocNet output would add 10 noisy ones that carry the
/// same information only through a difference the net would have to learn.
///
/// That input says which way the object went in the last step, not for how long: at a slow speed the
/// object crosses a cell in several steps, and when to move next depends on how long ago the last move
/// was. TrackConfig::memory gives the net a past: an Elman hidden layer fed back (recurrent), or the
/// last inputs besides the current one (history); its state starts empty in each episode.
///
/// Needs a robot with ground truth and an object it can move: HeadWorld, or `anv1 nao sim` over its
/// ANV1Simulation service (a person cannot move an object along a seeded path).

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/partitioned_task.hpp"
#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/object_motion.hpp"
#include "anv1/tasks/worker_set.hpp"

namespace anv1 {

/// What moves the object on its arc: a simulator's object azimuth about the head's yaw axis.
struct ObjectMover {
  std::function<double()> azimuth;           ///< the object's azimuth now, rad
  std::function<void(double)> set_azimuth;   ///< moves it to this azimuth, rad
};

/// A tracking worker: the centering task's head and perception, and the object's mover.
struct TrackWorker {
  CenterWorker head;
  ObjectMover mover;
};

/// Settings of the tracking task; validated by the constructor.
struct TrackConfig {
  MotionConfig motion;      ///< how the object moves (its increment: the head's yaw increment)
  int steps = 30;           ///< perceive-act steps per episode, 1..1000
  /// Episodes per individual, 1..100, each with its own start and path: the fitness is their centred
  /// steps summed, so that selection rewards tracking more than an easy path.
  int trials = 1;
  int hidden = 10;          ///< control net hidden units, 1..1024
  Activation hidden_activation = Activation::Tanh;
  MlpMemory memory;         ///< what the control net carries between steps (none: feedforward)
  Perception perception = Perception::LocNet;
  double goal_fraction = 0.9;  ///< at_goal: centred in at least this fraction of the steps, (0, 1]

  void validate() const;
  /// 13 -> hidden -> 3: LocNet's 10 probabilities and the previous action one-hot; linear outputs;
  /// `memory`'s past besides.
  MlpShape shape() const;
  /// Centred steps (over all its trials) an individual needs to count as at the goal:
  /// ceil(goal_fraction * steps * trials).
  int goal_steps() const;
};

/// Inputs of the control net: kNumCells perception values, then the previous action one-hot.
inline constexpr int kTrackInputs = kNumCells + 3;

/// A controller: the perception (kNumCells values in Cell order) and its previous action (NoMovement
/// before the first step) -> the action; `reset` runs before each episode (a controller with memory
/// forgets the last one there).
struct TrackPolicy {
  std::function<HeadCommand(const Eigen::VectorXf& perception, HeadCommand previous)> act;
  std::function<void()> reset = [] {};
};

/// The obvious rule: the perceived cell's column decides, as the centering reward: left column Move
/// Left, centre column No Movement, right column Move Right; None: No Movement.
HeadCommand track_rule(Cell perceived);
/// track_rule on the argmax of the perception.
TrackPolicy rule_policy();
/// Each step one of the three actions, uniformly, from `seed`.
TrackPolicy random_policy(std::uint64_t seed);

/// What one episode did, step by step.
struct TrackTrace {
  std::vector<Cell> perceived;        ///< argmax of the perception, per step (before the action)
  std::vector<Cell> seen_truth;       ///< ground truth when perceived
  std::vector<HeadCommand> actions;
  std::vector<Cell> end_truth;        ///< ground truth at the end of each step (after the object moved)
  std::vector<double> offsets;        ///< the object's path: bearing offset from its start, rad, per step
  int centred = 0;                    ///< steps that ended with the object in the centre cell
};

/// The tracking stop rule: at least `count` individuals at the goal (the task's "at_goal" metric).
std::function<bool(const Evaluation&)> stop_when_at_goal(int count);

/// The task: a PartitionedTask, so threads and anv1::mpi give the same numbers. Workers are made on
/// first use, at most one per pool thread and at most `max_workers` (1 for one robot).
class TrackTask : public PartitionedTask {
 public:
  using WorkerFactory = std::function<TrackWorker()>;
  TrackTask(TrackConfig config, WorkerFactory make_worker, int max_workers);
  ~TrackTask() override;

  /// Records: {fitness = centred steps over the trials, at goal (0/1), steps perceived, of them
  /// perceived right}. Episode seeds derive from (run seed, generation, individual) for the first trial
  /// and (run seed, generation, individual, trial) for the others. Metrics: "at_goal",
  /// "perception_accuracy".
  int record_width() const override { return 4; }
  void evaluate_subset(const Population& genomes, const std::vector<int>& individuals, const EvalContext& ctx,
                       double* records) override;
  Evaluation combine(const std::vector<double>& records, int n) const override;

  /// Makes the first `count` workers now (connects, loads models) and checks that worker 0's robot has
  /// ground truth (std::runtime_error otherwise), so that a bad robot fails before a run writes anything.
  void prepare(int count);

  /// The control net of `genome` as a policy (std::invalid_argument for a genome of another shape); its
  /// memory, if any, resets at each episode's start.
  TrackPolicy genome_policy(const Genome& genome) const;
  /// One episode of `policy` from the start and object path `seed` fixes, on worker 0. The same seed
  /// gives every policy the same start and the same path.
  TrackTrace run_episode(const TrackPolicy& policy, std::uint64_t seed);

  const TrackConfig& config() const { return config_; }

 private:
  TrackTrace run(TrackWorker& w, const TrackPolicy& policy, std::uint64_t seed) const;

  TrackConfig config_;
  WorkerSet<TrackWorker> workers_;
};

}  // namespace anv1
