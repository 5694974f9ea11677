// Flappy cost per bird-frame as the population grows: populations 50, 1000, 10000 and 100000 in one
// run, one thread, each bird a 3-50-1 policy that plays, all through play_flappy (FlappyTask's game). Prints JSON: per population the seconds per
// bird-frame (the fastest of --rounds rounds), its ratio to population 50's measured in the same run,
// the broad-phase pairs per bird-frame (a clock-free measure of the same cost) and the peak RSS.
//   flappy_scaling [--frames F] [--rounds R] [--pops 50,1000,10000,100000]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/env/flappy_game.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/tasks/flappy_task.hpp"
#include "bench_args.hpp"
#include "playing_genome.hpp"

using namespace anv1;
using Clock = std::chrono::steady_clock;

namespace {


struct Measure {
  double seconds = 0;
  long long bird_frames = 0;
  long long pairs = 0;
};

// One game of `pop` birds for at most `frames` frames through play_flappy, what FlappyTask runs on one
// thread: the game's construction, the policies' batch, every frame.
Measure play(int pop, int frames) {
  const MlpShape shape({3, 50, 1});
  Rng rng(7);
  Population genomes(shape.num_params(), pop);
  for (int i = 0; i < pop; ++i) genomes.col(i) = bench::playing_genome(shape, static_cast<float>(-10 + (i % 41)), rng);
  std::vector<const float*> birds;
  for (int i = 0; i < pop; ++i) birds.push_back(genomes.col(i).data());
  FlappyConfig cfg;
  cfg.max_frames = frames;
  Measure m;
  const auto t0 = Clock::now();
  const FlappyOutcome out = play_flappy(cfg, shape, birds, 3, [&](const FlappyGame& g) {
    if (g.done()) m.pairs = g.candidate_pairs();
  });
  m.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  m.bird_frames = out.bird_frames;
  return m;
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: flappy_scaling [--frames F] [--rounds R] [--pops 50,1000,...]\n";
  if (bench::wants_help(argc, argv)) {
    std::printf("%s", usage);
    return 0;
  }
  int frames = 300, rounds = 3;
  std::vector<int> pops = {50, 1000, 10000, 100000};
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--frames" && i + 1 < argc) frames = bench::int_arg("--frames", argv[++i], 1);
      else if (a == "--rounds" && i + 1 < argc) rounds = bench::int_arg("--rounds", argv[++i], 1);
      else if (a == "--pops" && i + 1 < argc) {
        pops.clear();
        std::stringstream ss(argv[++i]);
        for (std::string t; std::getline(ss, t, ',');) pops.push_back(bench::int_arg("a --pops population", t, 1));
        if (pops.empty()) throw bench::UsageError("--pops needs at least one population");
      } else {
        std::fprintf(stderr, "%s", usage);
        return 2;
      }
    }
  } catch (const bench::UsageError& e) {
    std::fprintf(stderr, "flappy_scaling: %s\n", e.what());
    return 2;
  }
  // Rounds interleave the populations, so a slow moment of a shared host hits them alike.
  std::vector<Measure> best(pops.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < pops.size(); ++k) {
      Measure m = play(pops[k], frames);
      if (r == 0 || m.seconds / m.bird_frames < best[k].seconds / best[k].bird_frames) best[k] = m;
    }
  nlohmann::json runs = nlohmann::json::array();
  const double ref = best[0].seconds / static_cast<double>(best[0].bird_frames);
  for (std::size_t k = 0; k < pops.size(); ++k) {
    const double per = best[k].seconds / static_cast<double>(best[k].bird_frames);
    runs.push_back({{"population", pops[k]},
                    {"bird_frames", best[k].bird_frames},
                    {"ns_per_bird_frame", per * 1e9},
                    {"ratio_to_first", per / ref},
                    {"pairs_per_bird_frame", static_cast<double>(best[k].pairs) / static_cast<double>(best[k].bird_frames)}});
  }
  nlohmann::json j = {{"bench", "flappy_scaling"},
                      {"frames_per_game", frames},
                      {"rounds", rounds},
                      {"threads", 1},
                      {"birds_per_world", FlappyGame::birds_per_world()},
                      {"reference", "the first population's cost per bird-frame, same run"},
                      {"runs", runs},
                      {"peak_rss_mb", static_cast<double>(peak_rss_kb()) / 1024.0}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
