#pragma once
/// \file Many nets of one shape stepped together, each lane with a genome of its own: a population's
/// policies in one simulated world, one batched pass per frame.
///
/// Why: a Flappy world steps 50 to 100,000 birds a frame, each with its own 3-50-1 policy. Stepped one
/// by one (RecurrentMlp::step_unchecked), each bird pays Eigen's small-matrix dispatch and a 4-wide
/// exponential. Here the genomes are copied once, lane-interleaved (parameter p of 64 lanes side by
/// side, each tile of 64 lanes' parameters one block), so each operation of the pass runs across lanes:
/// the dense layers and the activation on whole packets of lanes, with AVX2 where the CPU has it
/// (lane_kernels.hpp). The copy doubles the genomes' memory while the batch lives.
///
/// The contract: lane k's outputs and state are bit for bit those of RecurrentMlp::step_unchecked for
/// the same genome, input and past, written to a 16-byte aligned output (the alignment decides which
/// output elements Eigen treats as packets; hidden layers always live in aligned buffers). For that the
/// pass repeats Eigen's order exactly: a layer with several outputs as Eigen's column-major
/// matrix-vector product (per output, the columns summed in order from zero, in blocks of 16 or 4 past
/// 127 columns, the block sums added in order), a layer with one output as Eigen's dot product (in
/// order from the first term), then the bias, then the activation, whose first 4 * floor(units / 4)
/// units take Eigen's packet functions and the rest the scalar ones. Eigen's order holds on builds whose
/// Eigen uses SSE packets without FMA (baseline x86-64, this project's build); on any other build
/// (ARM, -march=native) every lane is stepped through RecurrentMlp itself, so the contract holds there
/// too. tests/evolve/batched_mlp_test.cpp checks both paths against RecurrentMlp for many shapes.

#include <cstddef>
#include <memory>
#include <vector>

#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/recurrent.hpp"

namespace anv1 {

class BatchedMlp {
 public:
  /// Lanes are computed in blocks of this many (one AVX2 packet): a batch of n lanes costs what one of
  /// the next multiple of kLaneBlock does.
  static constexpr int kLaneBlock = 8;

  /// How a pass runs: interleaved across lanes (where Eigen's order can be repeated, else per lane), or
  /// each lane through RecurrentMlp (for tests and comparisons).
  enum class Path { Best, PerLane };

  /// One lane per genome (each shape.num_params() floats, copied), every state reset. Throws
  /// std::invalid_argument for no genomes, a null one, or more than 2^20.
  BatchedMlp(MlpShape shape, const std::vector<const float*>& genomes, Path path = Path::Best);
  ~BatchedMlp();
  BatchedMlp(BatchedMlp&&) noexcept;
  BatchedMlp& operator=(BatchedMlp&&) noexcept;

  const MlpShape& shape() const { return shape_; }
  int lanes() const { return lanes_; }
  /// True where passes run interleaved across lanes (false: per lane through RecurrentMlp).
  bool interleaved() const;

  /// Input j of every lane (lanes() floats, lane k at [k]); set before step(). j < shape().inputs().
  float* input_row(int j);
  /// Output j of every lane after step(). j < shape().outputs().
  const float* output_row(int j) const;

  /// One step of every lane from its input and its own past.
  void step();

  /// Keeps only the lanes `keep` (strictly increasing, each < lanes(), at least one), with their
  /// genomes and states; kept lane keep[i] becomes lane i. Throws std::invalid_argument on a bad list
  /// (or std::bad_alloc), changing nothing.
  void keep_lanes(const std::vector<int>& keep);

 private:
  struct Interleaved;
  MlpShape shape_;
  int lanes_ = 0;
  std::unique_ptr<Interleaved> fast_;  // null on the per-lane path
  // The per-lane path: genomes side by side (num_params x lanes), RecurrentMlp's states, and the
  // interleaved input and output rows copied to and from its lane-major calls (through x_ and y_, y_
  // aligned as the contract's output).
  Population genomes_;
  std::unique_ptr<RecurrentMlp> net_;
  std::vector<float> in_, out_;
  Eigen::VectorXf x_, y_;
};

}  // namespace anv1
