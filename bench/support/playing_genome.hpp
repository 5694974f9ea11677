#pragma once
// The Flappy benchmarks' policies: hand-made genomes that play, so games last as a trained
// population's do (the benchmarks measure the world, not the learning).

#include "anv1/core/rng.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"

namespace anv1::bench {

// A 3-H-1 sigmoid genome that flaps when the bird's top is more than `margin_px` below the gap centre.
inline Genome playing_genome(const MlpShape& s, float margin_px, Rng& rng) {
  Genome g = Genome::Zero(s.num_params());
  const int h = s.sizes[1];
  for (int i = 0; i < g.size(); ++i) g[i] = static_cast<float>(rng.uniform(-0.05, 0.05));
  const float k = 512.0f;  // 1 px of height difference = 1 unit of pre-activation
  g[s.weight_offset(0) + 0 * h + 0] = k;   // W0(0, y)
  g[s.weight_offset(0) + 1 * h + 0] = 0;   // W0(0, distance)
  g[s.weight_offset(0) + 2 * h + 0] = -k;  // W0(0, gap)
  g[s.bias_offset(0) + 0] = -margin_px;
  for (int j = 0; j < h; ++j) g[s.weight_offset(1) + j] = 0.0f;
  g[s.weight_offset(1) + 0] = -40.0f;  // output <= 0.5 (flap) iff hidden 0 >= 0.5
  g[s.bias_offset(1)] = 20.0f;
  return g;
}

}  // namespace anv1::bench
