// bench_render: milliseconds per frame of HeadWorld::render_into on this machine's software renderer.
// For each size (64, 128, 224 px square) and thread count (1, 2): frames/s with shadows and
// anti-aliasing off (the default), and the reference in the same run: shadows on (plus 4x AA at the
// largest size). Also apply() and reset() costs. Prints JSON on stdout.
//
// Usage: bench_render [--frames N] [--quick]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "anv1/env/head_world.hpp"
#include "bench_args.hpp"

namespace {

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

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: bench_render [--frames N] [--quick]\n";
  if (anv1::bench::wants_help(argc, argv)) {
    std::printf("%s", usage);
    return 0;
  }
  int frames = 300;
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) frames = anv1::bench::int_arg("--frames", argv[++i], 1);
      else if (std::strcmp(argv[i], "--quick") == 0) frames = 40;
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
  std::printf("{\n  \"benchmark\": \"head_world_render\",\n  \"renderer\": \"OSMesa (llvmpipe)\",\n");
  std::printf("  \"hardware_threads\": %u,\n  \"frames_per_config\": %d,\n  \"results\": [\n",
              std::thread::hardware_concurrency(), frames);
  bool first = true;
  for (int size : {64, 128, 224}) {
    for (int threads : {1, 2}) {
      for (int variant = 0; variant < 3; ++variant) {
        if (variant == 2 && size != 224) continue;  // shadows + AA: the reference at the largest size
        const bool shadows = variant >= 1, aa = variant == 2;
        const int n = variant == 0 ? frames : std::max(10, frames / 4);
        const Result r = time_render(size, threads, shadows, aa, n, model);
        std::printf("%s    {\"size\": %d, \"threads\": %d, \"shadows\": %s, \"antialias\": %s, "
                    "\"ms_per_frame\": %.4f, \"frames_per_second\": %.1f}",
                    first ? "" : ",\n", size, threads, shadows ? "true" : "false", aa ? "true" : "false",
                    r.ms_per_frame, r.frames_per_second);
        first = false;
      }
    }
  }
  std::printf("\n  ],\n");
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
  std::printf("  \"centering_costs_64px\": {\"reset_us\": %.2f, \"apply_us\": %.2f, \"apply_simulated_s\": %.4f, "
              "\"observe_ms\": %.4f}\n}\n",
              reset_us, apply_us, sim / n, observe_ms);
  return 0;
}
