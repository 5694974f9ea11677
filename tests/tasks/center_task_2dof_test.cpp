// The centering task with two degrees of freedom: the reward for every cell and action, the
// 10 -> hidden -> 5 net, the config's checks, and a hand-built perfect controller at the maximum from
// every start cell, on a fake two-axis head and on the MuJoCo head.
#include <gtest/gtest.h>

#include <cmath>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/tasks/center_task.hpp"

using namespace anv1;

namespace {

constexpr HeadCommand L = HeadCommand::MoveLeft, N = HeadCommand::NoMovement, R = HeadCommand::MoveRight,
                      U = HeadCommand::MoveUp, D = HeadCommand::MoveDown;

// A head without a camera: the object's bearing and elevation (deg; + = left, + = up) are the whole
// state; a move turns the head by `inc`. Cells by angle: > 8 left column / top row, |a| <= 8 centre,
// < -8 right / bottom, |a| > 24 on either axis none.
class FakeHead2 : public HeadRobot {
 public:
  double bearing = 0, elevation = 0, inc = 10;
  void reset(StartSide s, std::uint64_t) override {
    const Cell c = start_cell(s);
    bearing = 16.0 * (1 - *cell_column(c));
    elevation = 16.0 * (1 - *cell_row(c));
  }
  Image observe() override { return Image(4, 4, 3); }
  double yaw() override { return 0; }
  double pitch() override { return 0; }
  void apply(HeadCommand c) override {
    if (c == L) bearing -= inc;
    if (c == R) bearing += inc;
    if (c == U) elevation -= inc;  // the camera tilts up: the object sinks in view
    if (c == D) elevation += inc;
  }
  std::optional<GroundTruth> ground_truth() override {
    GroundTruth g;
    if (std::abs(bearing) > 24 || std::abs(elevation) > 24) return g;
    const int col = bearing > 8 ? 0 : bearing < -8 ? 2 : 1;
    const int row = elevation > 8 ? 0 : elevation < -8 ? 2 : 1;
    g.cell = cell_at(col, row);
    return g;
  }
};

// 10 -> 10 -> 5 net that maps a one-hot cell to one correct 2-DOF action: hidden k copies input k, the
// output of cell k's action gets its weight. Corners turn first (either axis is correct).
Genome perfect_controller_2dof(const MlpShape& s) {
  EXPECT_EQ(s.sizes.back(), 5);
  Genome g = Genome::Zero(s.num_params());
  for (int k = 0; k < 10; ++k) g[s.weight_offset(0) + k * 10 + k] = 1.0f;
  for (int k = 0; k < 9; ++k) {
    const int col = k % 3, row = k / 3;
    const HeadCommand a = col == 0 ? L : col == 2 ? R : row == 0 ? U : row == 2 ? D : N;
    g[s.weight_offset(1) + k * 5 + static_cast<int>(a)] = 1.0f;
  }
  return g;
}

CenterConfig config_2dof(StartSide start = StartSide::TopLeft) {
  CenterConfig c;
  c.dof = 2;
  c.start = start;
  c.perception = Perception::Oracle;
  return c;
}

}  // namespace

TEST(CenterTask2Dof, RewardForEveryCellAndAction) {
  // Rows: cells in id order; columns: L, N, R, U, D. 1 = the action moves the object toward the centre
  // cell on an off-centre axis (or holds it there).
  const int want[kNumCells][5] = {
      {1, 0, 0, 1, 0},  // top-left: turn left or look up
      {0, 0, 0, 1, 0},  // top-center
      {0, 0, 1, 1, 0},  // top-right
      {1, 0, 0, 0, 0},  // left
      {0, 1, 0, 0, 0},  // center
      {0, 0, 1, 0, 0},  // right
      {1, 0, 0, 0, 1},  // bottom-left
      {0, 0, 0, 0, 1},  // bottom-center
      {0, 0, 1, 0, 1},  // bottom-right
      {0, 0, 0, 0, 0},  // none: no correct action
  };
  for (int c = 0; c < kNumCells; ++c)
    for (int a = 0; a < 5; ++a)
      EXPECT_EQ(reward_center_2dof(static_cast<Cell>(c), static_cast<HeadCommand>(a)), 100.0 * want[c][a])
          << cell_name(c) << " " << head_command_name(static_cast<HeadCommand>(a));
}

TEST(CenterTask2Dof, TheCommandOrderAndNetShapeKeepOneDofUnchanged) {
  EXPECT_EQ(static_cast<int>(HeadCommand::MoveLeft), 0);
  EXPECT_EQ(static_cast<int>(HeadCommand::NoMovement), 1);
  EXPECT_EQ(static_cast<int>(HeadCommand::MoveRight), 2);
  EXPECT_EQ(static_cast<int>(HeadCommand::MoveUp), 3);
  EXPECT_EQ(static_cast<int>(HeadCommand::MoveDown), 4);
  CenterConfig one;
  EXPECT_EQ(one.shape().sizes, (std::vector<int>{10, 10, 3}));
  EXPECT_EQ(one.shape().num_params(), 10 * 10 + 10 + 10 * 3 + 3);
  EXPECT_EQ(config_2dof().shape().sizes, (std::vector<int>{10, 10, 5}));
  EXPECT_EQ(head_command_count(1), 3);
  EXPECT_EQ(head_command_count(2), 5);
  EXPECT_THROW(head_command_count(3), std::invalid_argument);
  // The middle row keeps its values (reset seeds derive from them); the names parse back.
  EXPECT_EQ(static_cast<int>(StartSide::Left), 0);
  EXPECT_EQ(static_cast<int>(StartSide::Center), 1);
  EXPECT_EQ(static_cast<int>(StartSide::Right), 2);
  for (int s = 0; s < kNumStartSides; ++s)
    EXPECT_EQ(parse_start_side(start_side_name(static_cast<StartSide>(s))), static_cast<StartSide>(s));
  EXPECT_THROW(parse_start_side("up"), std::invalid_argument);
}

TEST(CenterTask2Dof, ConfigChecksDofStartAndReward) {
  CenterConfig c = config_2dof();
  EXPECT_NO_THROW(c.validate());
  c.dof = 3;
  EXPECT_THROW(c.validate(), ConfigError);
  c = config_2dof();
  c.dof = 1;  // a top-left start cannot be centred by yaw alone
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CenterConfig.start"), std::string::npos) << e.what();
  }
  c = config_2dof();
  c.reward = Reward::LeftThird;
  EXPECT_THROW(c.validate(), ConfigError);
  c = config_2dof();
  c.start = static_cast<StartSide>(9);
  EXPECT_THROW(c.validate(), ConfigError);
}

TEST(CenterTask2Dof, PerfectControllerScoresTheMaximumFromEveryStartOnAFakeHead) {
  for (int s = 0; s < kNumStartSides; ++s) {
    const CenterConfig c = config_2dof(static_cast<StartSide>(s));
    CenterTask t(c, [] { return CenterWorker{std::make_unique<FakeHead2>(), {}}; }, 1);
    const EpisodeTrace tr = t.run_episode(perfect_controller_2dof(c.shape()), c.start, 5, 1);
    EXPECT_TRUE(tr.at_max()) << start_side_name(c.start);
    EXPECT_EQ(tr.fitness, 500) << start_side_name(c.start);
    EXPECT_EQ(tr.final_truth, Cell::Center) << start_side_name(c.start);
  }
  // A controller that holds still in the top row misses every step there.
  const CenterConfig c = config_2dof(StartSide::Top);
  CenterTask t(c, [] { return CenterWorker{std::make_unique<FakeHead2>(), {}}; }, 1);
  Genome yaw_only = perfect_controller_2dof(c.shape());
  yaw_only[c.shape().weight_offset(1) + 1 * 5 + 3] = 0.0f;  // top-center no longer says Move Up,
  yaw_only[c.shape().weight_offset(1) + 1 * 5 + 1] = 1.0f;  // but No Movement
  EXPECT_EQ(t.run_episode(yaw_only, StartSide::Top, 5, 1).fitness, 0);
}

TEST(CenterTask2DofSim, PerfectControllerScoresTheMaximumFromEveryStartCellInTheHeadWorld) {
  // The real geometry (camera ahead of and above both axes, the table, jittered starts), judged by the
  // ground truth: at the library's 10 deg and the CLI's 15 deg increments.
  auto model = HeadModel::load("");
  for (double inc_deg : {10.0, 15.0}) {
    HeadWorldConfig hc;
    hc.yaw_increment = hc.pitch_increment = inc_deg * M_PI / 180.0;
    for (int s = 0; s < kNumStartSides; ++s) {
      const CenterConfig c = config_2dof(static_cast<StartSide>(s));
      CenterTask t(c, [&] { return CenterWorker{std::make_unique<HeadWorld>(hc, model), {}}; }, 1);
      for (std::uint64_t seed = 0; seed < 20; ++seed) {
        const EpisodeTrace tr = t.run_episode(perfect_controller_2dof(c.shape()), c.start, 5, seed);
        EXPECT_TRUE(tr.at_max()) << start_side_name(c.start) << " seed " << seed << " inc " << inc_deg;
        EXPECT_EQ(tr.final_truth, Cell::Center) << start_side_name(c.start) << " seed " << seed;
      }
    }
  }
}

TEST(CenterTask2DofSim, OracleRunConvergesFromTheLeftWithFiveActions) {
  // The middle row with all five actions (two of them never right there). The corners, which need
  // three distinct mappings, are harder for this search: docs/center_2dof.md reports them as measured.
  const CenterConfig c = config_2dof(StartSide::Left);
  auto model = HeadModel::load("");
  CenterTask task(c, [model] { return CenterWorker{std::make_unique<HeadWorld>(HeadWorldConfig{}, model), {}}; }, 1);
  Anv1Config ac;
  ac.population = 15;
  Anv1Strategy s(ac, c.shape(), 2);
  EvolutionConfig ec;
  ec.seed = 2;
  ec.max_generations = 40;
  ec.stop_when = stop_when_at_max(7);
  Evolution ev(s, task, ec);
  ev.run();
  EXPECT_TRUE(ev.converged()) << ev.history().size() << " generations";
}
