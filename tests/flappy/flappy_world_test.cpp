// The Flappy Bird world: constants, validation, kinematics, observation, deaths, shared pipes, and the
// Box2D world against a pixel-only model of the baseline.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "anv1/env/flappy_game.hpp"
#include "anv1/core/rng.hpp"
#include "flappy_reference.hpp"

namespace anv1 {
namespace {

std::vector<std::uint8_t> all(int n, bool flap) { return std::vector<std::uint8_t>(static_cast<std::size_t>(n), flap); }

TEST(FlappyConfig, DefaultsAreFlapPyBird2014AsTheBaselinePlaysIt) {
  FlappyConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.screen_width, 288.0f);
  EXPECT_EQ(c.screen_height, 512.0f);
  EXPECT_FLOAT_EQ(c.ground_y, 0.79f * 512.0f);
  EXPECT_EQ(c.bird_x, 57.0f);
  EXPECT_EQ(c.bird_start_y, 244.0f);
  EXPECT_EQ(c.flap_velocity, -9.0f);
  EXPECT_EQ(c.max_fall_velocity, 10.0f);
  EXPECT_EQ(c.pipe_gap, 100.0f);
  EXPECT_EQ(c.gap_top_min, 80);
  EXPECT_EQ(c.gap_top_max, 221);
  EXPECT_EQ(c.scroll_speed, 4.0f);
  EXPECT_EQ(c.fitness_per_pipe, 25.0);
  EXPECT_EQ(c.max_frames, 10000);
  EXPECT_TRUE(c.first_pipe_read_early);
  // 1 px/frame must be exactly 1 m/s, with power-of-two factors (exact float positions).
  EXPECT_EQ(c.pixels_per_meter * c.time_step, 1.0f);
}

void expect_invalid(const std::function<void(FlappyConfig&)>& edit, const std::string& field, const std::string& range) {
  FlappyConfig c;
  edit(c);
  try {
    c.validate();
    FAIL() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("FlappyConfig." + field), std::string::npos) << msg;
    EXPECT_NE(msg.find(range), std::string::npos) << msg;
  }
}

TEST(FlappyConfig, ValidationNamesTheFieldAndTheAllowedRange) {
  expect_invalid([](FlappyConfig& c) { c.max_frames = 0; }, "max_frames", "1..100000000");
  expect_invalid([](FlappyConfig& c) { c.pipe_gap = 20; }, "pipe_gap", "> bird_height");
  expect_invalid([](FlappyConfig& c) { c.gap_top_max = 70; }, "gap_top_max", "[gap_top_min");
  expect_invalid([](FlappyConfig& c) { c.gap_top_min = -1; }, "gap_top_min", ">= 0");
  expect_invalid([](FlappyConfig& c) { c.scroll_speed = 0; }, "scroll_speed", "> 0");
  expect_invalid([](FlappyConfig& c) { c.gravity = std::nanf(""); }, "gravity", "[0, max_fall_velocity]");
  expect_invalid([](FlappyConfig& c) { c.pixels_per_meter = 0; }, "pixels_per_meter", "[1, 1000]");
  expect_invalid([](FlappyConfig& c) { c.time_step = -1; }, "time_step", "(0, 1]");
  expect_invalid([](FlappyConfig& c) { c.flap_velocity = -100; }, "flap_velocity", "2 m per step");
  expect_invalid([](FlappyConfig& c) { c.bird_start_y = 390; }, "bird_start_y", "starts alive");
  expect_invalid([](FlappyConfig& c) { c.bird_width = -3; }, "bird_width", "(0,");
  expect_invalid([](FlappyConfig& c) { c.hitbox_inset = 8; }, "hitbox_inset", "[0, min(bird_width, bird_height) / 4)");
  expect_invalid([](FlappyConfig& c) { c.obs_distance_scale = 0; }, "obs_distance_scale", "(0,");
  expect_invalid([](FlappyConfig& c) { c.second_pipe_x = 100; }, "second_pipe_x", "> first_pipe_x");
  expect_invalid([](FlappyConfig& c) { c.fitness_per_pipe = INFINITY; }, "fitness_per_pipe", "finite");
}

TEST(FlappyGame, RejectsBadBirdCountsAndBadConfigs) {
  EXPECT_THROW(FlappyGame(FlappyConfig{}, 0, 1), std::invalid_argument);
  FlappyConfig c;
  c.pipe_width = 0;
  EXPECT_THROW(FlappyGame(c, 5, 1), std::invalid_argument);
  FlappyGame g(FlappyConfig{}, 3, 1);
  EXPECT_THROW(g.step(all(2, false)), std::invalid_argument);
  EXPECT_THROW(g.bird(3), std::out_of_range);
}

TEST(FlappyGame, KinematicsFollowTheBaseline) {
  FlappyGame g(FlappyConfig{}, 2, 7);
  // Bird 0 never flaps: velocity -9 at the start, +1 per frame, capped at 10.
  // Bird 1 flaps every 6th frame: a flap sets -9 and moves 9 px up in that frame.
  float y0 = 244, v0 = -9, y1 = 244, v1 = -9;
  for (int f = 0; f < 40 && g.bird(0).alive; ++f) {
    const bool flap1 = f % 6 == 0;
    g.step({0, static_cast<std::uint8_t>(flap1)});
    if (v0 < 10) v0 += 1;
    y0 += std::min(v0, 404.48f - y0 - 24);  // the baseline lands a bird on the ground
    if (flap1) v1 = -9;
    else if (v1 < 10) v1 += 1;
    y1 += v1;
    if (g.bird(0).alive) {
      ASSERT_EQ(g.bird(0).y, y0) << "frame " << f;  // exact: positions never drift in Box2D
      ASSERT_EQ(g.bird(0).velocity, v0);
    }
    ASSERT_EQ(g.bird(1).y, y1) << "frame " << f;
  }
  EXPECT_EQ(g.bird(0).velocity, 10.0f);
}

TEST(FlappyGame, ObservationIsNormalisedAsTheBaseline) {
  FlappyConfig c;
  const std::uint64_t seed = 42;
  FlappyGame g(c, 1, seed);
  const int gap0 = flappy_pipe_gaps(c, seed, 1)[0];
  float o[3];
  g.observe(0, o);
  EXPECT_FLOAT_EQ(o[0], 244.0f / 512.0f - 0.5f);
  EXPECT_FLOAT_EQ(o[1], (488.0f - 4.0f) / 450.0f - 0.5f);  // the baseline reads the first pipe 4 px early
  EXPECT_FLOAT_EQ(o[2], (gap0 + 50.0f) / 512.0f - 0.5f);
  g.step({0});
  g.observe(0, o);
  EXPECT_FLOAT_EQ(o[0], 236.0f / 512.0f - 0.5f);
  EXPECT_FLOAT_EQ(o[1], (484.0f - 4.0f) / 450.0f - 0.5f);
  // Heights are capped at the scale before normalising.
  c.obs_height_scale = 200;
  FlappyGame capped(c, 1, seed);
  capped.observe(0, o);
  EXPECT_FLOAT_EQ(o[0], 0.5f);
}

// The baseline's own copy of the next pipe's x is decremented before it is read, so the first pipe
// reads scroll_speed px early until it is passed; later pipes read their true x.
TEST(FlappyGame, FirstPipeReadsOneScrollEarlyUntilPassedThenTrueX) {
  for (bool early : {true, false}) {
    FlappyConfig c;
    c.first_pipe_read_early = early;
    FlappyGame g(c, 1, 3);
    test::PlanningController pilot(c);
    float o[3];
    int checked_before = 0, checked_after = 0;
    while (!g.done() && g.frame() < 200) {
      g.observe(0, o);
      const auto pipes = g.pipes();
      const FlappyPipe& next = pipes[0].passed ? pipes[1] : pipes[0];
      const bool first = g.score() == 0;
      const float lead = early && first ? 4.0f : 0.0f;
      ASSERT_FLOAT_EQ(o[1], (next.x - lead) / 450.0f - 0.5f) << "frame " << g.frame() << " early " << early;
      (first ? checked_before : checked_after)++;
      g.step({static_cast<std::uint8_t>(pilot.flap(g, 0))});
    }
    ASSERT_TRUE(g.bird(0).alive);
    EXPECT_EQ(checked_before, 122);  // frames 0..121 see the first pipe
    EXPECT_GT(checked_after, 70);
  }
}

TEST(FlappyGame, NextPipeSwitchesOnceTheBirdHasPassedIt) {
  FlappyConfig c;
  FlappyGame g(c, 1, 3);
  const auto gaps = flappy_pipe_gaps(c, 3, 2);
  float o[3];
  test::PlanningController pilot(c);
  int switched_at = -1;
  while (!g.done() && g.frame() < 122) {
    g.step({static_cast<std::uint8_t>(pilot.flap(g, 0))});
    g.observe(0, o);
    if (switched_at < 0 && o[2] != (gaps[0] + 50.0f) / 512.0f - 0.5f) switched_at = g.frame();
  }
  ASSERT_TRUE(g.bird(0).alive);
  // The first pipe's right edge (488 + 52 - 4k) reaches x = 57 in frame k = 121; the next frame sees pipe 2.
  EXPECT_EQ(switched_at, 122);
  EXPECT_FLOAT_EQ(o[2], (gaps[1] + 50.0f) / 512.0f - 0.5f);
  EXPECT_EQ(g.bird(0).pipes, 1);
}

TEST(FlappyDeath, GroundKillsAndKeepsTheFramesCredit) {
  FlappyGame g(FlappyConfig{}, 1, 1);
  while (!g.done()) g.step({0});
  const FlappyBird& b = g.bird(0);
  EXPECT_EQ(b.death, FlappyDeath::Ground);
  // Falls 244 -> ... : the first frame whose position has bottom >= 403.48 is the death frame.
  float y = 244, v = -9;
  int frame = 0;
  while (y + 24 < 403.48f) {
    if (v < 10) v += 1;
    y += std::min(v, 404.48f - y - 24);
    ++frame;
  }
  EXPECT_EQ(b.death_frame, frame);
  EXPECT_EQ(b.frames, frame + 1);
  EXPECT_EQ(b.fitness, frame + 1.0);
  EXPECT_EQ(b.y, y);  // stays where it died
}

TEST(FlappyDeath, TopOfTheScreenKillsWithoutTheFramesCredit) {
  FlappyGame g(FlappyConfig{}, 1, 1);
  while (!g.done()) g.step({1});
  const FlappyBird& b = g.bird(0);
  EXPECT_EQ(b.death, FlappyDeath::Ceiling);
  EXPECT_LT(b.y, 0.0f);
  EXPECT_EQ(b.frames, b.death_frame);  // no credit for the frame that found it above the screen
  // 244 - 9k < 0 first at k = 28.
  EXPECT_EQ(b.death_frame, 28);
}

TEST(FlappyDeath, CeilingRuleCanBeSwitchedOff) {
  FlappyConfig c;
  c.ceiling_kills = false;
  c.max_frames = 200;
  FlappyGame g(c, 1, 1);
  while (!g.done()) g.step({1});
  EXPECT_NE(g.bird(0).death, FlappyDeath::Ceiling);
}

TEST(FlappyDeath, PipeKillsOnTheFirstPixelOfOverlap) {
  // Hover near y = 300 whatever the gap: the bird flies into a pipe.
  FlappyConfig c;
  for (std::uint64_t seed = 1; seed < 40; ++seed) {
    FlappyGame g(c, 1, seed);
    std::vector<FlappyPipe> before;
    float y_before = 0;
    while (!g.done()) {
      before = g.pipes();
      y_before = g.bird(0).y;
      g.step({static_cast<std::uint8_t>(g.bird(0).y > 300)});
    }
    if (g.bird(0).death != FlappyDeath::Pipe) continue;
    // The positions at the death frame (before its move) overlap a pipe by a positive area.
    bool overlaps = false;
    for (const FlappyPipe& p : before) {
      const bool x = c.bird_x < p.x + c.pipe_width && p.x < c.bird_x + c.bird_width;
      const bool upper = y_before < p.gap_top;
      const bool lower = y_before + c.bird_height > p.gap_top + c.pipe_gap;
      overlaps |= x && (upper || lower);
    }
    EXPECT_TRUE(overlaps) << "seed " << seed;
    EXPECT_EQ(g.bird(0).frames, g.bird(0).death_frame + 1);
    return;
  }
  FAIL() << "no seed gave a pipe death";
}

// The Box2D world and the pixel-only reference agree frame by frame on position, death, frames and
// pipes, for controlled birds with random slips, over many seeds.
TEST(FlappyGame, MatchesAPixelModelOfTheBaselineFrameByFrame) {
  FlappyConfig c;
  c.max_frames = 3000;
  int pipes_seen = 0, deaths[4] = {0, 0, 0, 0};
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const int n = 8;
    FlappyGame g(c, n, seed);
    std::vector<test::ReferenceBird> ref;
    for (int i = 0; i < n; ++i) ref.emplace_back(c, flappy_pipe_gaps(c, seed, 200));
    Rng rng(seed);
    std::vector<test::PlanningController> pilots(n, test::PlanningController(c));
    std::vector<std::uint8_t> flap(n);
    float o[3];
    while (!g.done()) {
      for (int i = 0; i < n; ++i) {
        if (!g.bird(i).alive) continue;
        g.observe(i, o);
        bool f = i % 2 == 0 ? pilots[static_cast<std::size_t>(i)].flap(g, i) : test::hand_controller(o, c);
        if (rng.bernoulli(0.01 * i)) f = !f;  // birds 0 and 1 are clean, the others slip more and more
        flap[static_cast<std::size_t>(i)] = f;
        ref[static_cast<std::size_t>(i)].frame(f);
      }
      g.step(flap);
      for (int i = 0; i < n; ++i) {
        const auto& r = ref[static_cast<std::size_t>(i)];
        const FlappyBird& b = g.bird(i);
        ASSERT_EQ(b.alive, r.alive) << "seed " << seed << " bird " << i << " frame " << g.frame();
        ASSERT_EQ(b.frames, r.frames) << "seed " << seed << " bird " << i;
        ASSERT_EQ(b.pipes, r.pipes_passed) << "seed " << seed << " bird " << i;
        if (b.alive) {
          ASSERT_FLOAT_EQ(b.y, static_cast<float>(r.y)) << "seed " << seed << " bird " << i;
        } else {
          ASSERT_EQ(b.death, r.death) << "seed " << seed << " bird " << i;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      pipes_seen += g.bird(i).pipes;
      deaths[static_cast<int>(g.bird(i).death)]++;
    }
  }
  // The comparison covered pipes, ground and pipe deaths (not a vacuous run).
  EXPECT_GT(pipes_seen, 100);
  EXPECT_GT(deaths[static_cast<int>(FlappyDeath::Pipe)], 0);
  EXPECT_GT(deaths[static_cast<int>(FlappyDeath::Ground)] + deaths[static_cast<int>(FlappyDeath::Ceiling)], 0);
}

TEST(FlappyGame, AHandWrittenControllerPassesAtLeast50Pipes) {
  FlappyConfig c;
  c.max_frames = 2500;  // 121 frames to the first pipe, then one pipe every ~37 frames
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    FlappyGame g(c, 1, seed);
    test::PlanningController pilot(c);
    while (!g.done()) g.step({static_cast<std::uint8_t>(pilot.flap(g, 0))});
    EXPECT_GE(g.bird(0).pipes, 50) << "seed " << seed << " died of " << flappy_death_name(g.bird(0).death);
    EXPECT_EQ(g.bird(0).fitness, g.bird(0).frames + 25.0 * g.bird(0).pipes);
  }
}

TEST(FlappyGame, EveryBirdSeesIdenticalPipes) {
  FlappyConfig c;
  const std::uint64_t seed = 11;
  const int n = 30;
  FlappyGame g(c, n, seed);
  Rng rng(5);
  std::vector<std::uint8_t> flap(n);
  float o[3], first[3];
  while (!g.done() && g.frame() < 1500) {
    bool have = false;
    for (int i = 0; i < n; ++i) {
      if (!g.bird(i).alive) continue;
      g.observe(i, o);
      if (!have) std::memcpy(first, o, sizeof first), have = true;
      ASSERT_EQ(o[1], first[1]);
      ASSERT_EQ(o[2], first[2]);
      const bool ctl = test::hand_controller(o, c);
      flap[static_cast<std::size_t>(i)] = rng.bernoulli(0.02) ? !ctl : ctl;
    }
    g.step(flap);
  }
  // The sequence is the seed's, whatever the birds do, and whatever other games use the same seed.
  const auto& seen = g.gap_history();
  const auto expected = flappy_pipe_gaps(c, seed, static_cast<int>(seen.size()));
  EXPECT_EQ(seen, expected);
  EXPECT_GT(seen.size(), 5u);
  FlappyGame other(c, 2, seed);
  for (int f = 0; f < 300 && !other.done(); ++f) {
    float oo[3];
    std::vector<std::uint8_t> fl(2);
    for (int i = 0; i < 2; ++i) {
      other.observe(i, oo);
      fl[static_cast<std::size_t>(i)] = test::hand_controller(oo, c);
    }
    other.step(fl);
  }
  for (std::size_t k = 0; k < other.gap_history().size(); ++k) EXPECT_EQ(other.gap_history()[k], seen.at(k));
  EXPECT_NE(flappy_pipe_gaps(c, seed, 20), flappy_pipe_gaps(c, seed + 1, 20));
  for (int gtop : flappy_pipe_gaps(c, 99, 2000)) {
    ASSERT_GE(gtop, 80);
    ASSERT_LE(gtop, 221);
  }
}

TEST(FlappyGame, FrameCapEndsTheGame) {
  FlappyConfig c;
  c.max_frames = 150;
  FlappyGame g(c, 1, 2);
  test::PlanningController pilot(c);
  while (!g.done()) g.step({static_cast<std::uint8_t>(pilot.flap(g, 0))});
  EXPECT_EQ(g.frame(), 150);
  EXPECT_TRUE(g.bird(0).alive);
  EXPECT_EQ(g.bird(0).frames, 150);
  EXPECT_THROW(g.step({0}), std::logic_error);
}

}  // namespace
}  // namespace anv1

namespace {

// The flap of bird `bird` in frame `frame` of a seeded random flapper: a function of both alone, so a
// bird flies the same way whatever game it is in.
bool random_flap(int bird, int frame) {
  return (anv1::derive_seed(99, {static_cast<std::uint64_t>(bird), static_cast<std::uint64_t>(frame)}) % 9) == 0;
}

}  // namespace

TEST(FlappyGame, BirdsInAnyWorldPlayAsIfTheyWereAlone) {
  // Birds are spread over Box2D worlds of birds_per_world(); a bird in the third world must play exactly
  // as it would alone in a game of one.
  anv1::FlappyConfig c;
  c.max_frames = 600;
  const int n = 2 * anv1::FlappyGame::birds_per_world() + 22;
  anv1::FlappyGame many(c, n, 5);
  std::vector<std::uint8_t> flap(static_cast<std::size_t>(n));
  while (!many.done()) {
    for (int i = 0; i < n; ++i) flap[static_cast<std::size_t>(i)] = random_flap(i, many.frame());
    many.step(flap);
  }
  const int per = anv1::FlappyGame::birds_per_world();
  for (int i : {0, per - 1, per, 2 * per, n - 1}) {
    anv1::FlappyGame alone(c, 1, 5);
    std::vector<std::uint8_t> one(1);
    while (!alone.done()) {
      one[0] = random_flap(i, alone.frame());
      alone.step(one);
    }
    const anv1::FlappyBird& a = alone.bird(0);
    const anv1::FlappyBird& b = many.bird(i);
    EXPECT_EQ(a.y, b.y) << "bird " << i;
    EXPECT_EQ(a.death, b.death) << "bird " << i;
    EXPECT_EQ(a.death_frame, b.death_frame) << "bird " << i;
    EXPECT_EQ(a.fitness, b.fitness) << "bird " << i;
  }
}

TEST(FlappyGame, OnceAWorldsBirdsAreAllDeadTheOthersAndThePipesPlayOn) {
  // The first world's birds never flap and die within a second; the game then steps only the other
  // worlds and reads the pipes from the second. The others hold the gap's height (each with its own
  // margin), so they meet pipes; one of the third world must still play as it would alone, and the
  // pipes must be where its lone game has them, frame by frame.
  anv1::FlappyConfig c;
  c.max_frames = 900;
  const int per = anv1::FlappyGame::birds_per_world(), n = 2 * per + 10, watched = 2 * per + 5;
  auto keeps_height = [](const anv1::FlappyGame& g, int bird, int margin) {
    float obs[3];
    g.observe(bird, obs);
    return obs[0] > obs[2] + 0.01f * static_cast<float>(margin % 5);
  };
  anv1::FlappyGame many(c, n, 9), alone(c, 1, 9);
  std::vector<std::uint8_t> flap(static_cast<std::size_t>(n)), one(1);
  int frames_after_first_world_died = 0;
  while (!alone.done()) {
    ASSERT_FALSE(many.done());
    for (int i = 0; i < n; ++i)
      flap[static_cast<std::size_t>(i)] = i >= per && many.bird(i).alive && keeps_height(many, i, i);
    one[0] = keeps_height(alone, 0, watched);
    many.step(flap);
    alone.step(one);
    bool first_world_dead = true;
    for (int i = 0; i < per; ++i) first_world_dead = first_world_dead && !many.bird(i).alive;
    frames_after_first_world_died += first_world_dead;
    const auto a = alone.pipes(), m = many.pipes();
    ASSERT_EQ(a.size(), m.size()) << "frame " << alone.frame();
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].x, m[k].x) << "frame " << alone.frame() << ", pipe " << k;
      ASSERT_EQ(a[k].gap_top, m[k].gap_top) << "frame " << alone.frame() << ", pipe " << k;
    }
  }
  // The pipes were read from another world past spawns and removals.
  EXPECT_GT(frames_after_first_world_died, 300);
  EXPECT_GE(alone.bird(0).pipes, 2);
  EXPECT_EQ(alone.bird(0).y, many.bird(watched).y);
  EXPECT_EQ(alone.bird(0).fitness, many.bird(watched).fitness);
  EXPECT_EQ(alone.bird(0).death_frame, many.bird(watched).death_frame);
}

TEST(FlappyGame, BroadPhaseWorkPerBirdDoesNotGrowWithThePopulation) {
  // All birds start on one spot: in a single world the broad phase would propose ~N/2 pairs per bird
  // and frame (2000 birds: ~1000, 40 times population 50's). Split over worlds, a bird of a population
  // of 2000 costs at most twice what one of 50 does.
  anv1::FlappyConfig c;
  c.max_frames = 20;
  auto pairs_per_bird_frame = [&](int n) {
    anv1::FlappyGame game(c, n, 1);
    const std::vector<std::uint8_t> none(static_cast<std::size_t>(n), 0);
    long long bird_frames = 0;
    while (!game.done()) {
      bird_frames += game.alive();
      game.step(none);
    }
    return static_cast<double>(game.candidate_pairs()) / static_cast<double>(bird_frames);
  };
  const double small = pairs_per_bird_frame(50), large = pairs_per_bird_frame(2000);
  EXPECT_GT(small, 1.0) << "the counter counts the birds' overlapping pairs";
  EXPECT_LT(large, 2.0 * small) << "population 50: " << small << " pairs per bird-frame, 2000: " << large;
}
