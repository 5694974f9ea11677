// The lifelong schedule file: the default round-trips, and every malformed field is refused with one
// line naming the file and the field (the CLI's own source file, apps/anv1/lifelong_schedule.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "anv1/core/files.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/tasks/changed_head.hpp"
#include "cli.hpp"
#include "lifelong_schedule.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;
using namespace anv1::cli;
using nlohmann::json;

namespace {

json one_phase() {
  return json::parse(R"({"format": "anv1 lifelong schedule", "version": 1, "phases": [
    {"name": "a", "mirror": true, "reverse_yaw": false, "goal": "left-third", "object": null}]})");
}

// The message parse_schedule refuses `j` with.
std::string refusal(const json& j) {
  try {
    parse_schedule(j.dump(), "s.json");
  } catch (const UsageError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(LifelongSchedule, TheDefaultRoundTripsThroughItsFile) {
  const auto phases = default_schedule();
  ASSERT_EQ(phases.size(), 6u);
  const auto back = parse_schedule(schedule_json(phases).dump(), "default");
  ASSERT_EQ(back.size(), phases.size());
  EXPECT_EQ(schedule_json(back), schedule_json(phases));
  EXPECT_TRUE(back[1].change.mirror);
  EXPECT_EQ(back[2].goal, Reward::LeftThird);
  EXPECT_EQ(back[4].measures, PhaseMeasure::Perception);
  EXPECT_EQ(back[4].object->shape, ObjectShape::Sphere);
}

TEST(LifelongSchedule, TheDefaultChangesTheMapAtEveryPhaseButThePerceptionOne) {
  const auto p = default_schedule();
  for (std::size_t k = 1; k < p.size(); ++k) {
    const bool same_world = p[k].change.mirror == p[k - 1].change.mirror && p[k].goal == p[k - 1].goal &&
                            p[k].starts == p[k - 1].starts;
    EXPECT_EQ(same_world, p[k].measures == PhaseMeasure::Perception) << p[k].name;
  }
  // The new object has a shape no earlier phase used and is darker than any training object (v < 0.45).
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NE(p[k].object->shape, p[4].object->shape);
  EXPECT_LT(std::max({p[4].object->rgb[0], p[4].object->rgb[1], p[4].object->rgb[2]}), 0.45);
}

TEST(LifelongSchedule, LeftOutOptionalKeysTakeTheirDefaults) {
  const auto phases = parse_schedule(one_phase().dump(), "s.json");
  ASSERT_EQ(phases.size(), 1u);
  EXPECT_EQ(phases[0].max_generations, 30);
  EXPECT_EQ(phases[0].measures, PhaseMeasure::Adaptation);
  EXPECT_EQ(phases[0].starts, std::vector<StartSide>{StartSide::Left});
  EXPECT_FALSE(phases[0].object.has_value());
}

TEST(LifelongSchedule, AWorldKeyLeftOutIsRefused) {
  json j = one_phase();
  j["phases"][0].erase("mirror");
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0] needs 'mirror' (every phase gives its world in full)");
}

TEST(LifelongSchedule, AnUnknownKeyIsRefusedNotIgnored) {
  json j = one_phase();
  j["phases"][0]["mirrored"] = true;
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0] has an unknown key 'mirrored'");
}

TEST(LifelongSchedule, BadValuesNameTheirField) {
  json j = one_phase();
  j["phases"][0]["goal"] = "up";
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].goal must be center or left-third, got 'up'");
  j = one_phase();
  j["phases"][0]["mirror"] = "yes";
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].mirror must be true or false, got \"yes\"");
  j = one_phase();
  j["phases"][0]["max_generations"] = 0;
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].max_generations must be a whole number in 1..1000, got 0");
  j = one_phase();
  j["phases"][0]["starts"] = {"left", "top"};
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].starts must hold left, center or right (a 1-DOF head), got 'top'");
  j = one_phase();
  j["phases"][0]["starts"] = {"left", "left"};
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].starts repeats 'left'");
  j = one_phase();
  j["phases"][0]["name"] = "Has Space";
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].name must be 1..40 of a-z, 0-9 and '-', got 'Has Space'");
}

TEST(LifelongSchedule, AnObjectIsCheckedLikeTheLibrarysObjectSpec) {
  json j = one_phase();
  j["phases"][0]["object"] = {{"shape", "box"}, {"half_size", {0.04, 0.04, 5.0}}, {"rgb", {1, 0, 0}}, {"texture", "none"}};
  EXPECT_NE(refusal(j).find("schedule 's.json': phases[0].object is not a valid object: ObjectSpec.half_size"),
            std::string::npos)
      << refusal(j);
  j["phases"][0]["object"] = {{"shape", "torus"}, {"half_size", {0.04, 0.04, 0.04}}, {"rgb", {1, 0, 0}}, {"texture", "none"}};
  EXPECT_NE(refusal(j).find("phases[0].object unknown object type"), std::string::npos) << refusal(j);
  j["phases"][0]["object"] = {{"shape", "box"}, {"rgb", {1, 0, 0}}, {"texture", "none"}};
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[0].object needs 'half_size' (every phase gives its world in full)");
}

TEST(LifelongSchedule, TheFileItselfIsChecked) {
  EXPECT_EQ(refusal(json::array()), "schedule 's.json': the file must hold a JSON object");
  json j = one_phase();
  j["format"] = "something else";
  EXPECT_EQ(refusal(j), "schedule 's.json': format must be 'anv1 lifelong schedule', got \"something else\"");
  j = one_phase();
  j["version"] = 2;
  EXPECT_EQ(refusal(j), "schedule 's.json': version must be a whole number in 1..1, got 2");
  j = one_phase();
  j["phases"] = json::array();
  EXPECT_EQ(refusal(j), "schedule 's.json': phases must be a list of 1..50 phases");
  j = one_phase();
  j["phases"].push_back(j["phases"][0]);
  EXPECT_EQ(refusal(j), "schedule 's.json': phases[1].name repeats the name 'a'");
  try {
    parse_schedule("{\"format\": ", "s.json");
    FAIL() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("schedule 's.json': not valid JSON: ", 0), 0u) << e.what();
  }
}

TEST(LifelongSchedule, AMissingOrOversizedFileIsAUsageError) {
  anv1::test::TempDir dir;
  EXPECT_THROW(read_schedule(dir.path / "none.json"), UsageError);
  const auto big = dir.path / "big.json";
  anv1::atomic_write_file(big, std::string(kMaxScheduleBytes + 1, ' '));
  try {
    read_schedule(big);
    FAIL() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--schedule '", 0), 0u) << e.what();
  }
}

namespace {

// 10 -> 10 -> 3 net mapping a one-hot middle-row cell to `cmd[column]`.
Genome column_controller(const MlpShape& s, std::array<HeadCommand, 3> cmd) {
  Genome g = Genome::Zero(s.num_params());
  for (int k = 0; k < 10; ++k) g[s.weight_offset(0) + k * 10 + k] = 1.0f;
  for (int k = 0; k < 9; ++k) g[s.weight_offset(1) + k * 3 + static_cast<int>(cmd[static_cast<std::size_t>(k % 3)])] = 1.0f;
  return g;
}

}  // namespace

// Every default phase can be learnt in the simulator: the map the header promises for it scores the
// maximum by effect from the phase's start (oracle perception, seeds 1..6 of the start's jitter), and
// the previous phase's map does not: each phase but the perception one changes what is right.
TEST(LifelongScheduleSim, EachDefaultPhaseHasTheMapItsCommentStatesAndThePreviousOneFails) {
  using C = HeadCommand;
  const std::array<std::array<C, 3>, 6> maps = {{
      {C::MoveLeft, C::NoMovement, C::MoveRight},   // paper: seen left -> Move Left
      {C::MoveRight, C::NoMovement, C::MoveLeft},   // mirrored: seen left -> Move Right
      {C::NoMovement, C::MoveLeft, C::MoveLeft},    // mirrored, left third: right and centre -> Move Left
      {C::NoMovement, C::MoveRight, C::MoveRight},  // left third: right and centre -> Move Right
      {C::NoMovement, C::MoveRight, C::MoveRight},  // the new object: the same map
      {C::MoveLeft, C::NoMovement, C::MoveRight},   // the paper's again
  }};
  const auto phases = default_schedule();
  auto model = HeadModel::load("");
  for (std::size_t k = 0; k < phases.size(); ++k) {
    CenterConfig c;
    c.perception = Perception::Oracle;
    c.judge = Judge::Effect;
    c.reward = phases[k].goal;
    c.starts = phases[k].starts;
    HeadWorldConfig hc;
    hc.yaw_increment = 15.0 * M_PI / 180.0;  // `anv1 lifelong`'s default --increment
    hc.object = phases[k].object;
    const WorldChange change = phases[k].change;
    CenterTask task(c, [&] { return CenterWorker{std::make_unique<ChangedHead>(std::make_unique<HeadWorld>(hc, model), change), {}}; }, 1);
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const EpisodeTrace t = task.run_episode(column_controller(c.shape(), maps[k]), phases[k].starts.front(), 5, seed);
      EXPECT_TRUE(t.at_max()) << phases[k].name << " seed " << seed << ": " << t.correct << " of 5";
      if (k == 0 || phases[k].measures != PhaseMeasure::Adaptation) continue;
      EXPECT_FALSE(task.run_episode(column_controller(c.shape(), maps[k - 1]), phases[k].starts.front(), 5, seed).at_max())
          << phases[k].name << " seed " << seed << ": the previous phase's map still works";
    }
  }
}

// The new object is the one the simulator shows in phase 5: its shape and colour, at the start's place.
TEST(LifelongScheduleSim, TheNewObjectPhasePutsItsObjectInTheWorld) {
  const auto phases = default_schedule();
  HeadWorldConfig hc;
  hc.object = phases[4].object;
  HeadWorld world(hc, HeadModel::load(""));
  world.reset(phases[4].starts.front(), 3);
  EXPECT_EQ(world.object().shape, ObjectShape::Sphere);
  EXPECT_EQ(world.object().rgb, phases[4].object->rgb);
  EXPECT_EQ(world.ground_truth()->cell, Cell::Right);  // the right start, camera as mounted
  hc.object = phases[0].object;
  HeadWorld paper(hc, HeadModel::load(""));
  paper.reset(StartSide::Left, 3);
  EXPECT_EQ(paper.object().shape, ObjectShape::Box);
}
