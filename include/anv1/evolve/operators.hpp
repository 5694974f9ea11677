#pragma once
/// \file Genetic operators as free functions, each testable alone.

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "anv1/evolve/magnitude.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/core/rng.hpp"

#include "anv1/core/validate.hpp"

namespace anv1 {

namespace detail {
inline void require_same_length(const Genome& a, const Genome& b, const char* who) {
  if (a.size() != b.size())
    throw std::invalid_argument(std::string(who) + ": parents differ in length (" + std::to_string(a.size()) +
                                " vs " + std::to_string(b.size()) + ")");
}
inline void require_length(const MlpShape& s, const Genome& g, const char* who) {
  if (g.size() != s.num_params())
    throw std::invalid_argument(std::string(who) + ": genome has " + std::to_string(g.size()) +
                                " parameters, shape " + s.describe() + " needs " + std::to_string(s.num_params()));
}
}  // namespace detail

/// ANv1's checkered crossover over the flattened genome (layout in mlp.hpp: W_0, b_0, W_1, b_1, ...):
/// the first child takes a[0], b[1], a[2], b[3], ...; the second child starts with the other parent,
/// b[0], a[1], b[2], ...
inline std::pair<Genome, Genome> checkered_crossover(const Genome& a, const Genome& b) {
  detail::require_same_length(a, b, "checkered_crossover");
  Genome c1 = a, c2 = b;
  for (Eigen::Index i = 1; i < a.size(); i += 2) {
    c1[i] = b[i];
    c2[i] = a[i];
  }
  return {std::move(c1), std::move(c2)};
}

/// How layer_swap_crossover builds its second child.
enum class LayerSwapMode {
  Intended,  ///< child 1 = a with b's W_layer, child 2 = b with a's W_layer (biases stay)
  Aliased    ///< the baseline as written: child 1 = a with b's W_layer, child 2 = an unchanged copy of b
};

/// The baseline's crossover: exchange the whole weight matrix W_layer (biases stay with their parent).
inline std::pair<Genome, Genome> layer_swap_crossover(const MlpShape& shape, const Genome& a, const Genome& b,
                                                      int layer = 0, LayerSwapMode mode = LayerSwapMode::Intended) {
  detail::require_length(shape, a, "layer_swap_crossover");
  detail::require_length(shape, b, "layer_swap_crossover");
  if (layer < 0 || layer >= shape.num_layers())
    throw std::invalid_argument("layer_swap_crossover: layer must be in 0.." + std::to_string(shape.num_layers() - 1) +
                                ", got " + std::to_string(layer));
  const Eigen::Index off = shape.weight_offset(layer), n = shape.weight_count(layer);
  Genome c1 = a, c2 = b;
  c1.segment(off, n) = b.segment(off, n);
  if (mode == LayerSwapMode::Intended) c2.segment(off, n) = a.segment(off, n);
  return {std::move(c1), std::move(c2)};
}

/// Distribution of a mutation's perturbation.
enum class MutationKind {
  Uniform,  ///< add U(-magnitude, magnitude)
  Gaussian  ///< add N(0, magnitude^2)
};

/// Per-weight mutation: each parameter, independently with `probability`, gets a perturbation of
/// constant `magnitude`. Draws per parameter: one uniform for the decision, then one (uniform) or two
/// (gaussian) for the perturbation when it mutates. Returns the number of parameters changed.
inline int mutate(Genome& g, double probability, double magnitude, Rng& rng,
                  MutationKind kind = MutationKind::Uniform) {
  if (!(probability >= 0.0 && probability <= 1.0))
    throw std::invalid_argument("mutate: probability must be in [0, 1], got " + std::to_string(probability));
  if (!(magnitude >= 0.0) || !std::isfinite(magnitude))
    throw std::invalid_argument("mutate: magnitude must be finite and >= 0, got " + std::to_string(magnitude));
  int changed = 0;
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    if (!rng.bernoulli(probability)) continue;
    double d = kind == MutationKind::Uniform ? rng.uniform(-magnitude, magnitude) : magnitude * rng.normal();
    g[i] += static_cast<float>(d);
    ++changed;
  }
  return changed;
}

/// The baseline's mutation: per "row" of every weight array (a column of W_l in our layout: the weights
/// leaving one input, = a row of a Keras kernel; a net with memory's fed-back inputs too) and per bias element, with `probability` add ONE value
/// from U(-magnitude, magnitude) to every weight of that row. Sites are visited layer by layer: W_l's
/// rows in input order, then b_l's elements. A 3-7-1 net has 3+7+7+1 = 18 sites. Returns sites mutated.
inline int mutate_rows(const MlpShape& shape, Genome& g, double probability, double magnitude, Rng& rng) {
  detail::require_length(shape, g, "mutate_rows");
  if (!(probability >= 0.0 && probability <= 1.0))
    throw std::invalid_argument("mutate_rows: probability must be in [0, 1], got " + std::to_string(probability));
  if (!(magnitude >= 0.0) || !std::isfinite(magnitude))
    throw std::invalid_argument("mutate_rows: magnitude must be finite and >= 0, got " + std::to_string(magnitude));
  int sites = 0;
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int n_in = shape.layer_inputs(l), n_out = shape.sizes[l + 1];
    for (int j = 0; j < n_in; ++j) {
      if (!rng.bernoulli(probability)) continue;
      auto d = static_cast<float>(rng.uniform(-magnitude, magnitude));
      g.segment(shape.weight_offset(l) + Eigen::Index{j} * n_out, n_out).array() += d;
      ++sites;
    }
    for (int k = 0; k < n_out; ++k) {
      if (!rng.bernoulli(probability)) continue;
      g[shape.bias_offset(l) + k] += static_cast<float>(rng.uniform(-magnitude, magnitude));
      ++sites;
    }
  }
  return sites;
}

/// How initial genomes are drawn.
enum class InitKind {
  GlorotUniform,  ///< Keras' default Dense init: W ~ U(-sqrt(6/(in+out)), +sqrt(6/(in+out))), biases 0
  Uniform         ///< every parameter (biases too) ~ U(-scale, scale)
};

/// Initial-genome settings.
struct InitConfig {
  InitKind kind = InitKind::Uniform;
  double scale = 1.0;  ///< for InitKind::Uniform
  /// The range of the weights that read a net's memory (the first layer's columns for the past inputs
  /// and the fed-back hidden values, mlp.hpp), as a multiple of the other weights' range. At 0 (the
  /// default) they start at 0: every initial net acts as a feedforward one, and mutation brings memory
  /// in where it pays. Why not the other weights' range: ten tanh units fed back through U(-1, 1)
  /// weights make a loop of gain about 1.8, whose state swings with every step whatever the inputs
  /// (docs/tracking.md measures both starts). No effect on a net without memory.
  double memory_scale = 0.0;
  /// Throws ConfigError naming `prefix`.scale or `prefix`.memory_scale.
  void validate(const std::string& prefix = "InitConfig") const {
    require_in_left_open(prefix + ".scale", scale, 0.0, kMaxMagnitude);
    require_in(prefix + ".memory_scale", memory_scale, 0.0, kMaxMagnitude);
  }
};

/// Draws one genome of `shape`.
inline Genome random_genome(const MlpShape& shape, const InitConfig& init, Rng& rng) {
  init.validate();
  Genome g = Genome::Zero(shape.num_params());
  for (int l = 0; l < shape.num_layers(); ++l) {
    const int n_in = shape.layer_inputs(l), n_out = shape.sizes[l + 1];
    const double limit = init.kind == InitKind::GlorotUniform ? std::sqrt(6.0 / (n_in + n_out)) : init.scale;
    const Eigen::Index w0 = shape.weight_offset(l), nw = shape.weight_count(l), b0 = shape.bias_offset(l);
    // Column-major: weights [0, sizes[0] * n_out) read the current input, the rest of layer 0 the memory.
    const Eigen::Index current = l == 0 ? Eigen::Index{shape.sizes[0]} * n_out : nw;
    const double memory_limit = limit * init.memory_scale;
    // One draw per weight whatever its range, so that a net without memory draws what it always drew.
    for (Eigen::Index i = 0; i < nw; ++i) {
      const double r = i < current ? limit : memory_limit;
      g[w0 + i] = static_cast<float>(rng.uniform(-r, r));
    }
    if (init.kind == InitKind::Uniform)
      for (int k = 0; k < n_out; ++k) g[b0 + k] = static_cast<float>(rng.uniform(-limit, limit));
  }
  return g;
}

/// A population of N random genomes, (params x N).
inline Population random_population(const MlpShape& shape, int n, const InitConfig& init, Rng& rng) {
  Population p(shape.num_params(), n);
  for (int i = 0; i < n; ++i) p.col(i) = random_genome(shape, init, rng);
  return p;
}

}  // namespace anv1
