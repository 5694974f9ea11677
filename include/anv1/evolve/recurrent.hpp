#pragma once
/// \file Stepping nets with memory: one state per lane, reset per episode.
///
/// Why a separate class from Mlp: a net with memory (MlpShape::memory, layout in mlp.hpp) answers a
/// step from the input and what it carried from the steps before, so a forward pass needs a state, and
/// a state belongs to one episode. RecurrentMlp keeps one state per lane (an individual, an episode of
/// a batch, a bird of a flock), so a population steps as one batch and each member remembers only its
/// own past. It steps memory-free shapes too (their state is empty), so a task can run either policy
/// through one class.
///
/// A lane's state is state_size() floats: the last `history` inputs, newest first, then the first
/// hidden layer's last values (recurrent). reset() zeroes it: an episode starts with no past.
/// Each step is
///   z = [x_t, x_{t-1}, ..., x_{t-history}, h_{t-1}],  h_t = hidden(W_0 z + b_0),  ... ,  y_t = output(...)
/// then the window shifts in x_t and h_t replaces h_{t-1}. A lane's numbers depend on its genome, its
/// inputs and its own past only, so any split of lanes over threads or ranks gives the same outputs.

#include <Eigen/Core>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/evolve/mlp.hpp"
#include "anv1/evolve/population.hpp"

namespace anv1 {

class RecurrentMlp {
 public:
  /// `lanes` independent states (1..2^20), all starting reset.
  explicit RecurrentMlp(MlpShape shape, int lanes = 1) : shape_(std::move(shape)) {
    shape_.validate();
    if (lanes < 1 || lanes > (1 << 20))
      throw std::invalid_argument("RecurrentMlp: lanes must be in 1..1048576, got " + std::to_string(lanes));
    state_ = Eigen::MatrixXf::Zero(shape_.state_size(), lanes);
    z_.resize(shape_.layer_inputs(0));
    const int widest = detail::widest_layer(shape_);
    h_.resize(widest);
    a_.resize(widest);
    b_.resize(widest);
  }
  const MlpShape& shape() const { return shape_; }
  int lanes() const { return static_cast<int>(state_.cols()); }
  /// Every lane's state, (state_size() x lanes): what the next step remembers.
  const Eigen::MatrixXf& state() const { return state_; }

  /// Forgets every lane's past: the start of an episode.
  void reset() { state_.setZero(); }
  /// Forgets lane `lane`'s past only (one episode of a batch ended).
  void reset(int lane) { state_.col(check_lane(lane)).setZero(); }
  /// Keeps lanes `keep` only (each in 0..lanes()-1, at least one), with their pasts: lane keep[i]
  /// becomes lane i. Throws std::invalid_argument or std::out_of_range, changing nothing, on a bad list.
  void keep_lanes(const std::vector<int>& keep) {
    if (keep.empty()) throw std::invalid_argument("RecurrentMlp: keep_lanes keeps no lane");
    for (int k : keep) check_lane(k);
    Eigen::MatrixXf kept(state_.rows(), static_cast<Eigen::Index>(keep.size()));
    for (std::size_t i = 0; i < keep.size(); ++i) kept.col(static_cast<Eigen::Index>(i)) = state_.col(keep[i]);
    state_.swap(kept);
  }

  /// One step of every lane: column k of `inputs` (inputs() x lanes()) through genome column k of
  /// `genomes` (num_params() x lanes(), or x 1: one genome for every lane) from lane k's state.
  /// Returns (outputs() x lanes()). Throws std::invalid_argument on a size mismatch, changing nothing.
  Eigen::MatrixXf step_batch(const Eigen::Ref<const Population>& genomes,
                             const Eigen::Ref<const Eigen::MatrixXf>& inputs) {
    if (genomes.rows() != shape_.num_params())
      throw std::invalid_argument("RecurrentMlp: genomes have " + std::to_string(genomes.rows()) + " parameters, shape " +
                                  shape_.describe() + " needs " + std::to_string(shape_.num_params()));
    if (genomes.cols() != 1 && genomes.cols() != lanes())
      throw std::invalid_argument("RecurrentMlp: " + std::to_string(genomes.cols()) + " genomes for " +
                                  std::to_string(lanes()) + " lanes (give one per lane, or one for all)");
    if (inputs.rows() != shape_.inputs() || inputs.cols() != lanes())
      throw std::invalid_argument("RecurrentMlp: inputs are " + std::to_string(inputs.rows()) + " x " +
                                  std::to_string(inputs.cols()) + ", expected " + std::to_string(shape_.inputs()) +
                                  " x " + std::to_string(lanes()) + " (inputs x lanes)");
    Eigen::MatrixXf out(shape_.outputs(), lanes());
    for (int k = 0; k < lanes(); ++k)
      step_unchecked(k, genomes.col(genomes.cols() == 1 ? 0 : k).data(), inputs.col(k).data(), out.col(k).data());
    return out;
  }
  /// One step of a one-lane net: `input` (inputs()) -> outputs() (std::invalid_argument with more lanes).
  Eigen::VectorXf step(const Eigen::Ref<const Genome>& genome, const Eigen::Ref<const Eigen::VectorXf>& input) {
    if (lanes() != 1)
      throw std::invalid_argument("RecurrentMlp: step() steps a one-lane net; this one has " + std::to_string(lanes()) +
                                  " lanes (use step_batch)");
    return step_batch(Eigen::Map<const Population>(genome.data(), genome.size(), 1),
                Eigen::Map<const Eigen::MatrixXf>(input.data(), input.size(), 1));
  }

  /// The hot path for simulators: lane `lane` (unchecked), raw pointers to a genome of num_params(),
  /// inputs() inputs and outputs() outputs; no allocation.
  void step_unchecked(int lane, const float* genome, const float* input, float* out) {
    const int n = shape_.inputs(), window = n * shape_.memory.history;
    float* s = state_.col(lane).data();
    // Plain copies: the input may be a short caller array (Flappy's float[3]), which Eigen's packet
    // loads would read past in the compiler's eyes.
    std::copy_n(input, n, z_.data());
    std::copy_n(s, shape_.state_size(), z_.data() + n);
    detail::forward_layers(shape_, genome, z_.data(), h_.data(), a_.data(), b_.data(), out);
    // The window's newest slot is x_t: z holds [x_t, x_{t-1}, ..., x_{t-history}], keep its first `window`.
    std::copy_n(z_.data(), window, s);
    if (shape_.memory.recurrent) std::copy_n(h_.data(), shape_.sizes[1], s + window);
  }

 private:
  int check_lane(int lane) const {
    if (lane < 0 || lane >= lanes())
      throw std::out_of_range("RecurrentMlp: lane " + std::to_string(lane) + " not in 0.." + std::to_string(lanes() - 1));
    return lane;
  }
  MlpShape shape_;
  Eigen::MatrixXf state_;          // (state_size x lanes)
  Eigen::VectorXf z_, h_, a_, b_;  // the first layer's input; hidden activations
};

}  // namespace anv1
