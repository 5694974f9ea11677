// Cost of the evolution core per generation (ask + tell) for population 50 x 251 parameters (a 3-50-1
// net), against a reference measured in the same run: the policy forward passes of a single 1000-frame
// Flappy generation (50 birds x 1000 frames), which is a small part of any real evaluation.
#include <chrono>
#include <cstdio>
#include <vector>

#include "anv1/evolve.hpp"

using namespace anv1;
using Clock = std::chrono::steady_clock;

template <class F>
double best_of(int repeats, int iters, F&& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    for (int i = 0; i < iters; ++i) f();
    best = std::min(best, std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / iters);
  }
  return best;
}

int main() {
  const MlpShape shape({3, 50, 1});
  Rng fr(1);
  std::vector<double> fitness(50);
  for (auto& f : fitness) f = fr.uniform(0, 1000);

  Anv1Strategy anv1({}, shape, 1);
  double anv1_us = best_of(5, 200, [&] {
    volatile float sink = anv1.ask()(0, 0);
    (void)sink;
    anv1.tell(fitness);
  });
  BatchuStrategy batchu({}, shape, 1);
  double batchu_us = best_of(5, 200, [&] {
    volatile float sink = batchu.ask()(0, 0);
    (void)sink;
    batchu.tell(fitness);
  });
  Anv1Strategy probe({}, shape, 2);
  const Population& pop = probe.ask();
  // The birds' policies as play_flappy steps them: one BatchedMlp step of all 50 per frame.
  std::vector<const float*> birds;
  for (int b = 0; b < 50; ++b) birds.push_back(pop.col(b).data());
  BatchedMlp net(shape, birds);
  float out = 0;
  double ref_us = best_of(3, 3, [&] {
    for (int frame = 0; frame < 1000; ++frame) {
      for (int b = 0; b < 50; ++b) {
        net.input_row(0)[b] = 0.001f * static_cast<float>(frame);
        net.input_row(1)[b] = -0.2f;
        net.input_row(2)[b] = 0.3f;
      }
      net.step();
      out += net.output_row(0)[frame % 50];
    }
  });
  volatile float sink = out;
  (void)sink;
  std::printf(
      "{\n  \"benchmark\": \"evolve_ask_tell\",\n  \"population\": 50,\n  \"parameters\": %d,\n"
      "  \"anv1_ask_tell_us\": %.2f,\n  \"batchu_ask_tell_us\": %.2f,\n"
      "  \"reference\": \"policy forward passes of one 1000-frame generation (50 birds x 1000 frames)\",\n"
      "  \"reference_us\": %.1f,\n  \"anv1_fraction_of_reference\": %.5f\n}\n",
      static_cast<int>(shape.num_params()), anv1_us, batchu_us, ref_us, anv1_us / ref_us);
}
