// bench_render: frames per second of HeadWorld::render_into on this machine's software renderer, and
// how they scale with rendering threads. For each size (64, 128, 224 px square), 1 thread and --threads
// threads render --frames frames each (shadows and anti-aliasing off, the experiments' setting); the
// rounds are interleaved (every round times every size at both thread counts, the order alternating) so
// that load from other processes hits both alike, and the scaling is the ratio of the two within a round:
// its median and best are printed with every round. References in the same run: shadows on (plus 4x AA
// at the largest size), and apply() / reset() / observe() costs. Prints JSON on stdout.
//
// Usage: bench_render [--frames N] [--rounds N] [--threads N] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "anv1/env/head_world.hpp"
#include "bench_args.hpp"
#include "bench_stats.hpp"

namespace {

using anv1::bench::median;

using Clock = std::chrono::steady_clock;

struct Result {
  double ms_per_frame;  // wall time per frame, per thread
  double frames_per_second;  // all threads together
};

Result time_render(int size, int threads, bool shadows, bool aa, int frames,
                   const std::shared_ptr<const anv1::HeadModel>& model) {
  anv1::HeadWorldConfig c;
  c.width = c.height = size;
  c.shadows = shadows;
  c.antialias = aa;
  std::vector<double> per_thread(static_cast<std::size_t>(threads), 0.0);
  auto work = [&](int t) {
    anv1::HeadWorld w(c, model);
    w.reset(anv1::StartSide::Left, static_cast<std::uint64_t>(t));
    anv1::Image img;
    for (int i = 0; i < 5; ++i) w.render_into(img);  // warm up (first frames compile shaders)
    const auto t0 = Clock::now();
    for (int i = 0; i < frames; ++i) {
      w.set_pose(0.002 * (i % 50), 0.0);  // a changing scene, as in an experiment
      w.render_into(img);
    }
    per_thread[static_cast<std::size_t>(t)] = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  double sum = 0;
  for (double x : per_thread) sum += x;
  Result r;
  r.ms_per_frame = sum / threads / frames;
  r.frames_per_second = threads * 1000.0 / r.ms_per_frame;
  return r;
}

double round4(double x) { return std::round(x * 1e4) / 1e4; }

std::vector<double> round4(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) out.push_back(round4(x));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: bench_render [--frames N] [--rounds N] [--threads N] [--quick]\n";
  if (anv1::bench::wants_help(argc, argv)) {
    std::printf("%s", usage);
    return 0;
  }
  int frames = 400, rounds = 5, threads = 2;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--frames" && i + 1 < argc) frames = anv1::bench::int_arg("--frames", argv[++i], 1);
      else if (a == "--rounds" && i + 1 < argc) rounds = anv1::bench::int_arg("--rounds", argv[++i], 1);
      else if (a == "--threads" && i + 1 < argc) threads = anv1::bench::int_arg("--threads", argv[++i], 2, 256);
      else if (a == "--quick") frames = 40, rounds = 3;
      else {
        std::fprintf(stderr, "%s", usage);
        return 2;
      }
    }
  } catch (const anv1::bench::UsageError& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 2;
  }
  const auto model = anv1::HeadModel::load("");
  const std::vector<int> sizes{64, 128, 224};
  // fps[size index][0: 1 thread, 1: `threads` threads][round]
  std::vector<std::vector<std::vector<double>>> fps(sizes.size(), std::vector<std::vector<double>>(2));
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      for (int j = 0; j < 2; ++j) {
        const int which = r % 2 == 0 ? j : 1 - j;  // alternate which thread count goes first
        const Result res = time_render(sizes[k], which == 0 ? 1 : threads, false, false, frames, model);
        fps[k][static_cast<std::size_t>(which)].push_back(res.frames_per_second);
      }
    }
  }
  nlohmann::json scaling = nlohmann::json::array();
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    std::vector<double> ratio;
    for (int r = 0; r < rounds; ++r)
      ratio.push_back(fps[k][1][static_cast<std::size_t>(r)] / fps[k][0][static_cast<std::size_t>(r)]);
    scaling.push_back({{"size", sizes[k]},
                       {"frames_per_second_1_thread_median", round4(median(fps[k][0]))},
                       {"frames_per_second_1_thread_rounds", round4(fps[k][0])},
                       {"frames_per_second_threads_median", round4(median(fps[k][1]))},
                       {"frames_per_second_threads_rounds", round4(fps[k][1])},
                       {"ms_per_frame_1_thread_median", round4(1000.0 / median(fps[k][0]))},
                       {"scaling_median", round4(median(ratio))},
                       {"scaling_best_round", round4(*std::max_element(ratio.begin(), ratio.end()))},
                       {"scaling_rounds", round4(ratio)}});
  }
  nlohmann::json references = nlohmann::json::array();
  for (int size : sizes) {
    for (int variant = 1; variant <= 2; ++variant) {
      if (variant == 2 && size != 224) continue;  // shadows + AA: the reference at the largest size
      const Result res = time_render(size, 1, true, variant == 2, std::max(10, frames / 4), model);
      references.push_back({{"size", size}, {"threads", 1}, {"shadows", true}, {"antialias", variant == 2},
                            {"ms_per_frame", round4(res.ms_per_frame)}});
    }
  }
  // Centering-task costs: reset, apply (simulate until settled, no rendering), observe at 64 px.
  anv1::HeadWorldConfig c;
  anv1::HeadWorld w(c, model);
  const int n = 2000;
  auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) w.reset(static_cast<anv1::StartSide>(i % 3), static_cast<std::uint64_t>(i));
  const double reset_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / n;
  double sim = 0;
  t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    const double s0 = w.sim_time();
    w.apply(i % 4 < 2 ? anv1::HeadCommand::MoveLeft : anv1::HeadCommand::MoveRight);
    sim += w.sim_time() - s0;
  }
  const double apply_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / n;
  anv1::Image img;
  t0 = Clock::now();
  for (int i = 0; i < n / 4; ++i) img = w.observe();
  const double observe_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / (n / 4);
  nlohmann::json out = {
      {"benchmark", "head_world_render"},
      {"renderer", "OSMesa (llvmpipe)"},
      {"hardware_threads", std::thread::hardware_concurrency()},
      {"frames_per_thread_per_round", frames},
      {"rounds", rounds},
      {"threads", threads},
      {"statistic", "rounds interleaved; scaling = frames/s of all threads together over 1 thread's, paired within "
                    "a round; median and best of the rounds"},
      {"scaling", scaling},
      {"references_shadows", references},
      {"centering_costs_64px",
       {{"reset_us", round4(reset_us)}, {"apply_us", round4(apply_us)}, {"apply_simulated_s", round4(sim / n)},
        {"observe_ms", round4(observe_ms)}}}};
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
