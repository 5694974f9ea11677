// BatchedMlp against RecurrentMlp stepped lane by lane (the reference, measured in the same run): ns per
// lane-step of one step of every lane, for the paper's Flappy policy (3-50-1 sigmoid) at 50 and 1000
// lanes and the head's 13-10-3 tanh/linear at 50, in interleaved rounds; the medians and the median of
// the per-round ratios. Prints JSON.
//   bench_batched_mlp [--steps S] [--rounds R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/evolve/batched_mlp.hpp"
#include "anv1/evolve/lane_kernels.hpp"
#include "bench_args.hpp"
#include "bench_stats.hpp"

using namespace anv1;
using Clock = std::chrono::steady_clock;

namespace {

struct Setup {
  MlpShape shape;
  int lanes;
  std::vector<Genome> genomes;
  std::vector<const float*> ptrs;
  Setup(MlpShape s, int n) : shape(std::move(s)), lanes(n) {
    Rng rng(11);
    for (int k = 0; k < n; ++k) {
      Genome g(shape.num_params());
      for (Eigen::Index p = 0; p < g.size(); ++p) g[p] = static_cast<float>(rng.uniform(-1.0, 1.0));
      genomes.push_back(g);
    }
    for (const Genome& g : genomes) ptrs.push_back(g.data());
  }
  float input(int step, int k, int j) const {
    return 0.001f * static_cast<float>(step % 500) - 0.01f * static_cast<float>((k + j) % 7);
  }
};

// ns per lane-step; `sink` keeps the outputs alive.
double time_batched(const Setup& s, int steps, double& sink) {
  BatchedMlp net(s.shape, s.ptrs);
  const auto t0 = Clock::now();
  for (int t = 0; t < steps; ++t) {
    for (int j = 0; j < s.shape.inputs(); ++j) {
      float* row = net.input_row(j);
      for (int k = 0; k < s.lanes; ++k) row[k] = s.input(t, k, j);
    }
    net.step();
    sink += net.output_row(0)[t % s.lanes];
  }
  return std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (double(steps) * s.lanes);
}

double time_per_lane(const Setup& s, int steps, double& sink) {
  RecurrentMlp net(s.shape, s.lanes);
  Eigen::VectorXf x(s.shape.inputs()), y(s.shape.outputs());
  const auto t0 = Clock::now();
  for (int t = 0; t < steps; ++t) {
    for (int k = 0; k < s.lanes; ++k) {
      for (int j = 0; j < s.shape.inputs(); ++j) x[j] = s.input(t, k, j);
      net.step_unchecked(k, s.ptrs[static_cast<std::size_t>(k)], x.data(), y.data());
      if (k == t % s.lanes) sink += y[0];
    }
  }
  return std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (double(steps) * s.lanes);
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: bench_batched_mlp [--steps S] [--rounds R]\n";
  if (bench::wants_help(argc, argv)) {
    std::printf("%s", usage);
    return 0;
  }
  int steps = 4000, rounds = 5;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--steps" && i + 1 < argc) steps = bench::int_arg("--steps", argv[++i], 1);
      else if (a == "--rounds" && i + 1 < argc) rounds = bench::int_arg("--rounds", argv[++i], 1);
      else throw bench::UsageError("unknown argument " + a + " (see --help)");
    }
  } catch (const bench::UsageError& e) {
    std::fprintf(stderr, "bench_batched_mlp: %s\n", e.what());
    return 2;
  }
  std::vector<Setup> setups;
  setups.emplace_back(MlpShape({3, 50, 1}), 50);
  setups.emplace_back(MlpShape({3, 50, 1}), 1000);
  setups.emplace_back(MlpShape({13, 10, 3}, Activation::Tanh, Activation::Linear), 50);
  double sink = 0;
  nlohmann::json cases = nlohmann::json::array();
  for (const Setup& s : setups) {
    std::vector<double> batched, per_lane, ratio;
    // Fewer steps for many lanes: each round's work stays about the same.
    const int n = std::max(1, steps * 50 / s.lanes);
    for (int r = 0; r < rounds; ++r) {
      batched.push_back(time_batched(s, n, sink));
      per_lane.push_back(time_per_lane(s, n, sink));
      ratio.push_back(per_lane.back() / batched.back());
    }
    cases.push_back({{"policy", s.shape.describe()},
                     {"lanes", s.lanes},
                     {"steps_per_round", n},
                     {"batched_ns_per_lane_step", bench::median(batched)},
                     {"recurrent_mlp_ns_per_lane_step", bench::median(per_lane)},
                     {"speedup", bench::median(ratio)},
                     {"batched_rounds", batched},
                     {"recurrent_mlp_rounds", per_lane}});
  }
  nlohmann::json j = {{"bench", "batched_mlp"},
                      {"reference", "RecurrentMlp::step_unchecked lane by lane, same genomes and inputs, same run"},
                      {"rounds", rounds},
                      {"avx2_kernels", detail::avx2_available()},
                      {"note", "medians over interleaved rounds; speedup: median of per-round ratios"},
                      {"cases", cases},
                      {"sink", sink}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
