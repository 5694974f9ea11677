#pragma once
/// \file How differently two controllers act: their discrete actions on a fixed set of probe inputs.
///
/// Why actions and not fitness or weights: two genomes far apart in weight space can act the same
/// (a saturated unit, a bias that never changes an argmax), and two with equal fitness can make
/// different moves that a changed world would tell apart. What the world sees is the action, so the
/// distance counts the probes on which the two choose a different one:
///   argmax policies (more than one output): the index of the largest output;
///   one output: whether it is above 0.5 (Flappy's flap rule, a sigmoid's midpoint).
/// A task that knows its inputs gives its own probes (the head tasks: the one-hot of each cell LocNet
/// can report); otherwise `random_probes` draws them uniformly from a box.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"
#include "anv1/evolve/recurrent.hpp"

namespace anv1 {

/// One controller's actions on the probe set, one per probe.
using Behaviour = std::vector<int>;

/// `count` probe inputs for `shape`, each input ~ U(lo, hi), (inputs x count), drawn from `seed` alone.
inline Eigen::MatrixXf random_probes(const MlpShape& shape, int count, double lo, double hi, std::uint64_t seed) {
  if (count < 1) throw std::invalid_argument("random_probes: count must be >= 1, got " + std::to_string(count));
  Rng rng(seed);
  Eigen::MatrixXf p(shape.inputs(), count);
  for (Eigen::Index j = 0; j < p.cols(); ++j)
    for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, j) = static_cast<float>(rng.uniform(lo, hi));
  return p;
}

/// The one-hot probes of a net with `inputs` inputs: column k is input k at 1, the rest 0.
inline Eigen::MatrixXf one_hot_probes(int inputs) { return Eigen::MatrixXf::Identity(inputs, inputs); }

/// The actions of `genome` (a net of `shape`) on each column of `probes` (inputs x P). A net with
/// memory answers each probe as the first step of an episode (from a reset state): the same question
/// for every genome, which is what a distance needs.
inline Behaviour behaviour_of(const MlpShape& shape, const Eigen::Ref<const Genome>& genome,
                              const Eigen::MatrixXf& probes) {
  const Eigen::MatrixXf out =
      shape.memory.any()
          ? RecurrentMlp(shape, static_cast<int>(probes.cols()))
                .step_batch(Eigen::Map<const Population>(genome.data(), genome.size(), 1), probes)
          : Mlp(shape).forward_batch(genome, probes);
  Behaviour b(static_cast<std::size_t>(out.cols()));
  for (Eigen::Index j = 0; j < out.cols(); ++j)
    b[static_cast<std::size_t>(j)] = out.rows() == 1 ? (out(0, j) > 0.5f ? 1 : 0) : argmax(out.col(j));
  return b;
}

/// Probes on which `a` and `b` act differently. Throws std::invalid_argument for different probe counts.
inline int behaviour_distance(const Behaviour& a, const Behaviour& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("behaviour_distance: " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                " probes");
  int d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d += a[i] != b[i];
  return d;
}

/// Whether `b` acts like one of `others` on every probe.
inline bool acts_like_any(const Behaviour& b, const std::vector<Behaviour>& others) {
  for (const Behaviour& o : others)
    if (behaviour_distance(b, o) == 0) return true;
  return false;
}

}  // namespace anv1
