// Cost of one perceive-act step of the centering experiment at the default image size (64x64):
// render (observe) + LocNet + control net + physics (apply), measured as a whole and per part in the
// same run. Prints JSON.
//   bench_center_step [steps]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "anv1/env/head_world.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/locnet/locnet.hpp"
#include "anv1/tasks/center_task.hpp"
#include "bench_args.hpp"

using namespace anv1;
using Clock = std::chrono::steady_clock;

namespace {
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  if (bench::wants_help(argc, argv)) {
    std::printf("usage: bench_center_step [STEPS]  (default 2000)\n");
    return 0;
  }
  int steps = 2000;
  try {
    if (argc > 2) throw bench::UsageError("takes one argument, STEPS; got " + std::to_string(argc - 1));
    if (argc > 1) steps = bench::int_arg("STEPS", argv[1], 1);
  } catch (const bench::UsageError& e) {
    std::fprintf(stderr, "bench_center_step: %s\n", e.what());
    return 2;
  }
  HeadWorld world;
  locnet::LocNetConfig lc;
  lc.card = ANV1_MODEL_CARD;
  locnet::LocNet net(lc);
  CenterConfig cc;
  Mlp policy(cc.shape());
  Rng rng(1);
  Genome g = random_genome(cc.shape(), {}, rng);
  Eigen::VectorXf in(kNumCells), out(head_command_count(1));

  std::vector<double> render, classify, control, physics, whole;
  world.reset(StartSide::Left, 1);
  for (int s = 0; s < steps; ++s) {
    if (s % 5 == 0) world.reset(static_cast<StartSide>(s / 5 % 3), static_cast<std::uint64_t>(s));
    auto t0 = Clock::now();
    Image img = world.observe();
    double t_render = ms_since(t0);
    auto t1 = Clock::now();
    auto p = net.classify(img);
    double t_classify = ms_since(t1);
    auto t2 = Clock::now();
    for (int k = 0; k < kNumCells; ++k) in[k] = p.probs[static_cast<std::size_t>(k)];
    policy.forward(g, in, out);
    auto action = static_cast<HeadCommand>(argmax(out));
    double t_control = ms_since(t2);
    auto t3 = Clock::now();
    world.apply(action);
    double t_physics = ms_since(t3);
    whole.push_back(ms_since(t0));
    render.push_back(t_render);
    classify.push_back(t_classify);
    control.push_back(t_control);
    physics.push_back(t_physics);
  }
  double mean = 0;
  for (double w : whole) mean += w;
  mean /= static_cast<double>(whole.size());
  std::printf(
      "{\n  \"benchmark\": \"center_perceive_act_step\",\n  \"image\": \"%dx%d\",\n  \"steps\": %d,\n"
      "  \"step_ms_median\": %.3f,\n  \"step_ms_mean\": %.3f,\n  \"target_ms\": 5.0,\n"
      "  \"parts_ms_median\": {\"render\": %.3f, \"locnet\": %.3f, \"control_net\": %.4f, \"physics_apply\": %.3f}\n}\n",
      world.config().width, world.config().height, steps, median(whole), mean, median(render), median(classify),
      median(control), median(physics));
}
