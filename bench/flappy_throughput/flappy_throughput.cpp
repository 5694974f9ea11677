// Flappy throughput: bird-frames per second for a population of 50 with a 3-50-1 policy, on 1 and 2
// threads, against a bare Box2D stepping loop of the same world measured in the same run. Prints JSON.
//
// The policies are hand-made 3-50-1 genomes that play (one hidden unit compares the bird's height with
// the gap's, the 49 others carry small random weights that do not reach the output), so games last
// thousands of frames as a trained population's do; each bird gets its own flap margin so the flock
// spreads over the screen. Every part plays the same 16 games (the pipe sequences of 16 generations),
// in whole cycles. The bare loop replays the very bird velocities, deaths and pipes of those games in a
// raw b2World built like FlappyGame's (same bodies, shapes and filters), stepping it with nothing else:
// no policy, no observation, no death or score bookkeeping.
#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "anv1/env/flappy_game.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "bench_args.hpp"
#include "bench_stats.hpp"
#include "playing_genome.hpp"

using namespace anv1;
using Clock = std::chrono::steady_clock;

namespace {


struct Recording {
  std::vector<std::vector<float>> dy;  // per frame, per bird: the move Box2D made (px), NaN once dead
  std::vector<std::vector<int>> gaps;  // per frame: the gap tops of the pipes on screen, nearest first
  std::vector<std::vector<float>> pipe_x;
};

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The bare world: FlappyGame's bodies without its rules.
double bare_loop(const FlappyConfig& c, const Recording& rec, int birds, long long& bird_frames) {
  const float m = 1.0f / c.pixels_per_meter, v = 1.0f / (c.pixels_per_meter * c.time_step);
  b2World world(b2Vec2(0, 0));
  world.SetAllowSleeping(false);
  world.SetContinuousPhysics(false);
  auto box = [&](b2Body* b, float x0, float x1, float y0, float y1, std::uint16_t cat, std::uint16_t mask, bool sensor) {
    b2PolygonShape s;
    s.SetAsBox(0.5f * (x1 - x0) * m - b2_polygonRadius, 0.5f * (y1 - y0) * m - b2_polygonRadius,
               b2Vec2(0.5f * (x0 + x1) * m, -0.5f * (y0 + y1) * m), 0.0f);
    b2FixtureDef fd;
    fd.shape = &s;
    fd.density = 0;
    fd.isSensor = sensor;
    fd.filter.categoryBits = cat;
    fd.filter.maskBits = mask;
    b->CreateFixture(&fd);
  };
  b2BodyDef sd;
  b2Body* ground = world.CreateBody(&sd);
  box(ground, -4000, 4000, c.ground_y - c.ground_margin, c.ground_y + 900, 2, 1, false);
  b2Body* ceiling = world.CreateBody(&sd);
  box(ceiling, -4000, 4000, -900, 0, 8, 1, false);
  std::vector<b2Body*> bird(static_cast<std::size_t>(birds));
  for (auto& b : bird) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.fixedRotation = true;
    bd.gravityScale = 0;
    bd.position = b2Vec2(c.bird_x * m, -c.bird_start_y * m);
    b = world.CreateBody(&bd);
    box(b, c.hitbox_inset, c.bird_width - c.hitbox_inset, c.hitbox_inset, c.bird_height - c.hitbox_inset, 1, 14, true);
  }
  std::vector<b2Body*> pipes;
  for (int k = 0; k < 8; ++k) {
    b2BodyDef bd;
    bd.type = b2_kinematicBody;
    bd.enabled = false;
    b2Body* p = world.CreateBody(&bd);
    box(p, 0, c.pipe_width, -c.pipe_length, 0, 4, 1, false);
    box(p, 0, c.pipe_width, c.pipe_gap, c.pipe_gap + c.pipe_length, 4, 1, false);
    pipes.push_back(p);
  }
  std::vector<bool> alive(static_cast<std::size_t>(birds), true);
  const auto t0 = Clock::now();
  for (std::size_t f = 0; f < rec.dy.size(); ++f) {
    // Pipes where the game had them (the game's spawns and removals, replayed).
    const auto& px = rec.pipe_x[f];
    for (std::size_t k = 0; k < pipes.size(); ++k) {
      const bool on = k < px.size();
      if (pipes[k]->IsEnabled() != on) pipes[k]->SetEnabled(on);
      if (on && f > 0 && (rec.pipe_x[f - 1].size() <= k || rec.gaps[f - 1][k] != rec.gaps[f][k]))
        pipes[k]->SetTransform(b2Vec2(px[k] * m, -static_cast<float>(rec.gaps[f][k]) * m), 0);
      if (on) pipes[k]->SetLinearVelocity(b2Vec2(-c.scroll_speed * v, 0));
    }
    for (int i = 0; i < birds; ++i) {
      const float d = rec.dy[f][static_cast<std::size_t>(i)];
      if (d != d) {
        if (alive[static_cast<std::size_t>(i)]) bird[static_cast<std::size_t>(i)]->SetEnabled(false), alive[static_cast<std::size_t>(i)] = false;
        continue;
      }
      ++bird_frames;
      bird[static_cast<std::size_t>(i)]->SetLinearVelocity(b2Vec2(0, -d * v));
    }
    world.Step(c.time_step, 1, 1);
  }
  return seconds_since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  if (bench::wants_help(argc, argv)) {
    std::printf("usage: flappy_throughput [MIN_SECONDS]  (default 2) | --write-population FILE\n");
    return 0;
  }
  FlappyConfig cfg;
  cfg.max_frames = 4000;
  const int pop = 50;
  MlpShape shape({3, 50, 1});
  Rng rng(2024);
  Population population(shape.num_params(), pop);
  for (int i = 0; i < pop; ++i) population.col(i) = bench::playing_genome(shape, 10.0f + 12.0f * i / (pop - 1), rng);
  // `--write-population FILE`: the benchmark's population as raw float32, N x P row-major (column i of
  // the Population is row i), so that bench/python measures anv1.flappy.evaluate on the very same birds.
  if (argc > 2 && std::string(argv[1]) == "--write-population") {
    std::FILE* f = std::fopen(argv[2], "wb");
    const auto n = static_cast<std::size_t>(population.size());
    if (!f || std::fwrite(population.data(), sizeof(float), n, f) != n || std::fclose(f) != 0) {
      std::fprintf(stderr, "cannot write %s\n", argv[2]);
      return 1;
    }
    return 0;
  }
  double min_seconds = 2.0;
  try {
    if (argc > 2) throw bench::UsageError("takes one argument, MIN_SECONDS; got " + std::to_string(argc - 1));
    if (argc > 1) min_seconds = bench::number_arg("MIN_SECONDS", argv[1], 0.001, 86400.0);
  } catch (const bench::UsageError& e) {
    std::fprintf(stderr, "flappy_throughput: %s\n", e.what());
    return 2;
  }
  FlappyTask task(cfg, shape);

  // Every part plays the same games: the 16 generations' pipe sequences of run seed 7, in cycles of
  // all 16, for at least its share of the round's time (games differ in length and in how many birds
  // live how long, and so in their cost per bird-frame).
  constexpr int kGames = 16;
  ThreadPool pool1(1), pool2(2);
  auto run_policy = [&](ThreadPool& pool, double budget, long long& bird_frames) {
    double secs = 0;
    do {
      for (int g = 0; g < kGames; ++g) {
        EvalContext ctx{7, g, &pool};
        const auto t0 = Clock::now();
        Evaluation ev = task.evaluate(population, ctx);
        secs += seconds_since(t0);
        for (const auto& m : ev.metrics)
          if (m.first == "bird_frames") bird_frames += static_cast<long long>(m.second);
      }
    } while (secs < budget);
    return secs;
  };

  // The same games bare: record each (the move of every living bird per frame), then replay them in a
  // raw b2World.
  std::vector<Recording> recs(kGames);
  for (int g = 0; g < kGames; ++g) {
    Recording& rec = recs[static_cast<std::size_t>(g)];
    std::vector<const float*> gs;
    for (int i = 0; i < pop; ++i) gs.push_back(population.col(i).data());
    std::vector<float> last_y(pop, cfg.bird_start_y);
    play_flappy(cfg, shape, gs, FlappyTask::pipe_seed(7, g), [&](const FlappyGame& game) {
      std::vector<FlappyPipe> ps = game.pipes();
      if (game.frame() > 0) {
        std::vector<float> dy(pop);
        for (int i = 0; i < pop; ++i) {
          const FlappyBird& b = game.bird(i);
          // Living: the move it made; dying in this frame: still in the world, unmoved; dead: gone.
          dy[static_cast<std::size_t>(i)] = b.alive ? b.y - last_y[static_cast<std::size_t>(i)]
                                                    : (b.death_frame == game.frame() - 1 ? 0.0f : NAN);
          last_y[static_cast<std::size_t>(i)] = b.y;
        }
        rec.dy.push_back(dy);
      }
      if (!game.done()) {
        std::vector<int> gp;
        std::vector<float> xs;
        for (const auto& p : ps) gp.push_back(static_cast<int>(p.gap_top)), xs.push_back(p.x);
        rec.gaps.push_back(gp);
        rec.pipe_x.push_back(xs);
      }
    });
  }
  auto run_bare = [&](double budget, long long& bird_frames) {
    double secs = 0;
    do {
      for (const Recording& rec : recs) secs += bare_loop(cfg, rec, pop, bird_frames);
    } while (secs < budget);
    return secs;
  };

  // What the 2-thread split allows: each game's two chunks (FlappyTask's split, even and odd
  // individuals) played one after the other on one thread. A generation on two threads lasts as long as
  // its slower chunk, so sum(whole game) / sum(max(chunk times)) is the 2-thread speedup a machine
  // whose two cores ran as fast together as alone would give.
  std::vector<const float*> all, even, odd;
  for (int i = 0; i < pop; ++i) {
    all.push_back(population.col(i).data());
    (i % 2 ? odd : even).push_back(population.col(i).data());
  }
  auto split_bound = [&] {
    double whole = 0, slower = 0;
    for (int g = 0; g < kGames; ++g) {
      const std::uint64_t seed = FlappyTask::pipe_seed(7, g);
      double t[3];
      const std::vector<const float*>* parts[3] = {&all, &even, &odd};
      for (int k = 0; k < 3; ++k) {
        const auto t0 = Clock::now();
        play_flappy(cfg, shape, *parts[k], seed);
        t[k] = seconds_since(t0);
      }
      whole += t[0];
      slower += std::max(t[1], t[2]);
    }
    return whole / slower;
  };

  // The machine is shared: measure in interleaved rounds and report the median round of each, so that
  // a change of load hits all three alike.
  const int rounds = 5;
  std::vector<double> rate1, rate2, rate_bare, round_ratio, round_speedup, round_bound;
  long long bf1 = 0, bf2 = 0, bf_bare = 0;
  double s1 = 0, s2 = 0, s_bare = 0;
  for (int r = 0; r < rounds; ++r) {
    long long a = 0, b = 0, c = 0;
    const double ta = run_policy(pool1, min_seconds / rounds, a);
    const double tc = run_bare(min_seconds / rounds, c);
    const double tb = run_policy(pool2, min_seconds / rounds, b);
    rate1.push_back(a / ta);
    rate2.push_back(b / tb);
    rate_bare.push_back(c / tc);
    round_ratio.push_back(rate1.back() / rate_bare.back());
    round_speedup.push_back(rate2.back() / rate1.back());
    round_bound.push_back(split_bound());
    bf1 += a, bf2 += b, bf_bare += c, s1 += ta, s2 += tb, s_bare += tc;
  }
  using anv1::bench::median;
  const double r1 = median(rate1), r2 = median(rate2), rb = median(rate_bare);
  const double ratio = median(round_ratio), speedup = median(round_speedup);
  nlohmann::json j;
  j["benchmark"] = "flappy_throughput";
  j["population"] = pop;
  j["policy"] = shape.describe();
  j["max_frames"] = cfg.max_frames;
  j["hardware_threads"] = std::thread::hardware_concurrency();
  j["rounds"] = rounds;
  j["note"] = "bird_frames_per_s: median over interleaved rounds; ratios: median of per-round ratios";
  j["policy_1_thread"] = {{"bird_frames", bf1}, {"seconds", s1}, {"bird_frames_per_s", r1}, {"rounds", rate1}};
  j["policy_2_threads"] = {{"bird_frames", bf2}, {"seconds", s2}, {"bird_frames_per_s", r2}, {"rounds", rate2}};
  j["games"] = kGames;
  j["bare_box2d_1_thread"] = {{"bird_frames", bf_bare}, {"seconds", s_bare}, {"bird_frames_per_s", rb}, {"rounds", rate_bare}};
  j["ratio_policy_to_bare"] = ratio;
  j["speedup_2_threads"] = speedup;
  j["speedup_2_threads_split_bound"] = median(round_bound);
  j["targets"] = {{"ratio_policy_to_bare", 0.85}, {"speedup_2_threads", 1.9}};
  j["targets_met"] = {{"ratio_policy_to_bare", ratio >= 0.85}, {"speedup_2_threads", speedup >= 1.9}};
  // The other engineers' builds share these cores: say how loaded the machine was.
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3) j["load_average_1_5_15_min"] = {load[0], load[1], load[2]};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
