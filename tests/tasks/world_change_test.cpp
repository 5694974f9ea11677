// A changed world (ChangedHead), judging actions by their effect (Judge::Effect), several starts per
// individual (CenterConfig::starts): the pieces `anv1 lifelong` builds its phases from.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/changed_head.hpp"

using namespace anv1;

namespace {

constexpr double kViewDeg = 48.0;  // the fake camera's horizontal view: u = 0.5 - bearing / 48

// A head without physics: the object's bearing (deg, + = left of the head) is the state; a move turns
// the head `inc` degrees. The frame is 12 pixels wide with one white pixel where the object is.
class ArcHead : public HeadRobot {
 public:
  double bearing = 0, start_offset = 16, inc = 15;
  int applied_left = 0, applied_right = 0;
  void reset(StartSide s, std::uint64_t) override {
    bearing = s == StartSide::Left ? start_offset : s == StartSide::Right ? -start_offset : 0;
  }
  Image observe() override {
    Image im(12, 1, 3);
    const int x = static_cast<int>(std::floor(u() * 12));
    if (x >= 0 && x < 12) std::fill_n(im.pixel(x, 0), 3, std::uint8_t{255});
    return im;
  }
  double yaw() override { return 0; }
  double pitch() override { return 0; }
  void apply(HeadCommand c) override {
    if (c == HeadCommand::MoveLeft) bearing -= inc, ++applied_left;
    if (c == HeadCommand::MoveRight) bearing += inc, ++applied_right;
  }
  double u() const { return 0.5 - bearing / kViewDeg; }
  std::optional<GroundTruth> ground_truth() override {
    GroundTruth g;
    g.u = u();
    g.v = 0.5;
    g.bearing = bearing * M_PI / 180;
    g.cell = g.u < 0 || g.u >= 1 ? Cell::None : cell_at(static_cast<int>(g.u * 3), 1);
    return g;
  }
};

GroundTruth at(double u, Cell c) {
  GroundTruth g;
  g.u = u;
  g.v = 0.5;
  g.cell = c;
  return g;
}

// 10 -> 10 -> 3 net mapping a one-hot middle-row cell to a command per column: `cmd[col]`.
Genome controller(const MlpShape& s, std::array<HeadCommand, 3> cmd) {
  Genome g = Genome::Zero(s.num_params());
  for (int k = 0; k < 10; ++k) g[s.weight_offset(0) + k * 10 + k] = 1.0f;
  for (int k = 0; k < 9; ++k) g[s.weight_offset(1) + k * 3 + static_cast<int>(cmd[static_cast<std::size_t>(k % 3)])] = 1.0f;
  return g;
}

CenterTask oracle_task(CenterConfig c, WorldChange change, ArcHead** inner = nullptr) {
  c.perception = Perception::Oracle;
  return CenterTask(
      c,
      [change, inner] {
        auto head = std::make_unique<ArcHead>();
        if (inner) *inner = head.get();
        return CenterWorker{std::make_unique<ChangedHead>(std::move(head), change), {}};
      },
      1);
}

}  // namespace

TEST(MirrorImage, SwapsColumnsOfEveryRowAndKeepsChannels) {
  Image im(3, 2, 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 3; ++c) im.pixel(x, y)[c] = static_cast<std::uint8_t>(100 * y + 10 * x + c);
  const Image m = mirror_image(im);
  ASSERT_EQ(m.width, 3);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(m.pixel(x, y)[c], im.pixel(2 - x, y)[c]);
  EXPECT_EQ(mirror_image(m).data, im.data);
}

TEST(MirrorImage, RefusesAnImageWhoseBytesDoNotMatchItsSize) {
  Image bad(4, 4, 3);
  bad.data.resize(5);
  EXPECT_THROW(mirror_image(bad), ImageError);
}

TEST(MirrorCell, SwapsColumnsKeepsRowsAndNone) {
  EXPECT_EQ(mirror_cell(Cell::Left), Cell::Right);
  EXPECT_EQ(mirror_cell(Cell::Right), Cell::Left);
  EXPECT_EQ(mirror_cell(Cell::Center), Cell::Center);
  EXPECT_EQ(mirror_cell(Cell::TopLeft), Cell::TopRight);
  EXPECT_EQ(mirror_cell(Cell::BottomRight), Cell::BottomLeft);
  EXPECT_EQ(mirror_cell(Cell::None), Cell::None);
}

TEST(ChangedHead, MirrorFlipsTheFrameAndTheTruthTogether) {
  auto head = std::make_unique<ArcHead>();
  ArcHead* inner = head.get();
  ChangedHead mirrored(std::move(head), WorldChange{true, false});
  mirrored.reset(StartSide::Left, 1);  // the object 16 deg to the left: u = 1/6, the left column
  EXPECT_EQ(mirrored.observe().data, mirror_image(inner->observe()).data);
  const GroundTruth t = *mirrored.ground_truth();
  EXPECT_EQ(t.cell, Cell::Right);
  EXPECT_NEAR(t.u, 1.0 - inner->u(), 1e-12);
  EXPECT_NEAR(t.bearing, -inner->ground_truth()->bearing, 1e-12);
}

TEST(ChangedHead, ReversedYawSwapsLeftAndRightAndPassesTheRest) {
  auto head = std::make_unique<ArcHead>();
  ArcHead* inner = head.get();
  ChangedHead reversed(std::move(head), WorldChange{false, true});
  reversed.apply(HeadCommand::MoveLeft);
  reversed.apply(HeadCommand::MoveLeft);
  reversed.apply(HeadCommand::MoveRight);
  reversed.apply(HeadCommand::NoMovement);
  EXPECT_EQ(inner->applied_right, 2);
  EXPECT_EQ(inner->applied_left, 1);
  EXPECT_EQ(reversed.ground_truth()->cell, inner->ground_truth()->cell);  // the camera is unchanged
}

TEST(ChangedHead, RefusesNoRobot) { EXPECT_THROW(ChangedHead(nullptr, WorldChange{}), std::invalid_argument); }

TEST(RewardByEffect, PaysAMoveTowardTheGoalAndAHoldInsideIt) {
  const GoalRegion centre = goal_region(Reward::Center, 1);
  EXPECT_EQ(reward_by_effect(centre, at(0.2, Cell::Left), at(0.5, Cell::Center)), kFullStepReward);
  EXPECT_EQ(reward_by_effect(centre, at(0.1, Cell::Left), at(0.25, Cell::Left)), kFullStepReward);  // nearer
  EXPECT_EQ(reward_by_effect(centre, at(0.5, Cell::Center), at(0.5, Cell::Center)), kFullStepReward);
  EXPECT_EQ(reward_by_effect(centre, at(0.2, Cell::Left), at(0.2, Cell::Left)), 0.0);   // stayed off the goal
  EXPECT_EQ(reward_by_effect(centre, at(0.5, Cell::Center), at(0.8, Cell::Right)), 0.0);
  EXPECT_EQ(reward_by_effect(centre, at(0.8, Cell::Right), at(0.95, Cell::Right)), 0.0);  // away
}

TEST(RewardByEffect, NeedsRealProgressAndTheObjectInView) {
  const GoalRegion centre = goal_region(Reward::Center, 1);
  // Settling noise below kEffectProgress is not a move toward the goal.
  EXPECT_EQ(reward_by_effect(centre, at(0.2, Cell::Left), at(0.2 + kEffectProgress / 2, Cell::Left)), 0.0);
  EXPECT_EQ(reward_by_effect(centre, at(0.2, Cell::Left), at(0.2 + 1.5 * kEffectProgress, Cell::Left)), kFullStepReward);
  EXPECT_EQ(reward_by_effect(centre, at(-0.2, Cell::None), at(0.1, Cell::Left)), 0.0);
  EXPECT_EQ(reward_by_effect(centre, at(0.9, Cell::Right), at(1.3, Cell::None)), 0.0);
}

TEST(RewardByEffect, LeftThirdGoalAndTheTwoDofCentreCell) {
  const GoalRegion left = goal_region(Reward::LeftThird, 1);
  EXPECT_EQ(reward_by_effect(left, at(0.2, Cell::Left), at(0.2, Cell::Left)), kFullStepReward);
  EXPECT_EQ(reward_by_effect(left, at(0.5, Cell::Center), at(0.2, Cell::Left)), kFullStepReward);
  EXPECT_EQ(reward_by_effect(left, at(0.5, Cell::Center), at(0.5, Cell::Center)), 0.0);
  const GoalRegion cell = goal_region(Reward::Center, 2);
  GroundTruth high = at(0.5, Cell::TopCenter);
  high.v = 0.2;
  EXPECT_EQ(goal_distance(cell, high), 1.0 / 3.0 - 0.2);
  EXPECT_EQ(reward_by_effect(cell, at(0.5, Cell::Center), high), 0.0);  // left the centre cell upward
  EXPECT_EQ(goal_distance(goal_region(Reward::Center, 1), high), 0.0);   // 1-DOF: rows do not count
}

// In the mirrored world the paper's map earns nothing where it moved the object before, and the
// mirrored map earns the maximum: judged by effect, never by the command's name.
TEST(EffectJudge, TheMirroredWorldNeedsTheMirroredMap) {
  CenterConfig c;
  c.judge = Judge::Effect;
  c.start = StartSide::Left;
  CenterTask mirrored = oracle_task(c, WorldChange{true, false});
  const auto paper = controller(c.shape(), {HeadCommand::MoveLeft, HeadCommand::NoMovement, HeadCommand::MoveRight});
  const auto flipped = controller(c.shape(), {HeadCommand::MoveRight, HeadCommand::NoMovement, HeadCommand::MoveLeft});
  const EpisodeTrace good = mirrored.run_episode(flipped, StartSide::Left, 5, 1);
  EXPECT_TRUE(good.at_max());
  EXPECT_EQ(good.final_truth, Cell::Center);
  EXPECT_EQ(good.actions.front(), HeadCommand::MoveLeft);  // seen on the right; the head turns left
  EXPECT_EQ(mirrored.run_episode(paper, StartSide::Left, 5, 1).correct, 0);
  CenterTask plain = oracle_task(c, WorldChange{});
  EXPECT_TRUE(plain.run_episode(paper, StartSide::Left, 5, 1).at_max());
}

TEST(EffectJudge, AReversedMotorNeedsTheOtherCommand) {
  CenterConfig c;
  c.judge = Judge::Effect;
  CenterTask reversed = oracle_task(c, WorldChange{false, true});
  const auto paper = controller(c.shape(), {HeadCommand::MoveLeft, HeadCommand::NoMovement, HeadCommand::MoveRight});
  const auto swapped = controller(c.shape(), {HeadCommand::MoveRight, HeadCommand::NoMovement, HeadCommand::MoveLeft});
  EXPECT_TRUE(reversed.run_episode(swapped, StartSide::Right, 5, 1).at_max());
  EXPECT_FALSE(reversed.run_episode(paper, StartSide::Right, 5, 1).at_max());
}

TEST(EffectJudge, NeedsGroundTruth) {
  struct Blind : ArcHead {
    std::optional<GroundTruth> ground_truth() override { return std::nullopt; }
  };
  CenterConfig c;
  c.judge = Judge::Effect;
  c.perception = Perception::LocNet;
  CenterTask t(c, [] { return CenterWorker{std::make_unique<Blind>(), [](const Image&) { return std::array<float, kNumCells>{}; }}; }, 1);
  try {
    t.run_episode(Genome::Zero(c.shape().num_params()), StartSide::Left, 1, 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "judging by effect needs a simulator; this robot has none");
  }
}

TEST(CenterStarts, FitnessSumsTheStartsAndTheMaximumNeedsEveryOne) {
  CenterConfig c;
  c.judge = Judge::Effect;
  c.starts = {StartSide::Left, StartSide::Center, StartSide::Right};
  EXPECT_EQ(c.max_fitness(), 1500.0);
  CenterTask task = oracle_task(c, WorldChange{});
  Population pop(c.shape().num_params(), 2);
  pop.col(0) = controller(c.shape(), {HeadCommand::MoveLeft, HeadCommand::NoMovement, HeadCommand::MoveRight});
  // Right for the left and centre starts only: from the right it turns the object out of the centre.
  pop.col(1) = controller(c.shape(), {HeadCommand::MoveLeft, HeadCommand::NoMovement, HeadCommand::MoveLeft});
  const Evaluation e = task.evaluate(pop, EvalContext{1, 0, nullptr});
  EXPECT_EQ(e.fitness[0], 1500.0);
  EXPECT_LT(e.fitness[1], 1500.0);
  EXPECT_GE(e.fitness[1], 1000.0);  // the two starts it handles
  ASSERT_FALSE(e.metrics.empty());
  EXPECT_EQ(e.metrics.front(), std::make_pair(std::string("at_max"), 1.0));  // only the first: all three at max
}

TEST(CenterStarts, ValidateNamesTheListAndRefusesARowOffTheMiddleWithOneDof) {
  CenterConfig c;
  c.starts = {StartSide::Left, StartSide::Top};
  try {
    c.validate();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CenterConfig.starts must be left, center or right with dof 1"), std::string::npos)
        << e.what();
  }
}
