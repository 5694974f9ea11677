#pragma once
/// \file Fixed-topology multilayer perceptrons whose weights are one flat genome.
///
/// Genome layout, layer by layer (l = 0 .. L-2, from sizes[l] inputs to sizes[l+1] outputs):
///   W_l  (sizes[l+1] x sizes[l]) stored column-major: column j holds the weights leaving input j,
///   b_l  (sizes[l+1])
/// so genome = [W_0, b_0, W_1, b_1, ...]. Column j of W_l is row j of a Keras Dense kernel
/// (in x out), which is what the baseline's per-row mutation acts on.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/core/validate.hpp"

namespace anv1 {

/// Activation functions for hidden and output layers.
enum class Activation { Sigmoid, Tanh, Relu, Linear };

/// "sigmoid", "tanh", "relu", "linear".
inline const char* activation_name(Activation a) {
  switch (a) {
    case Activation::Sigmoid: return "sigmoid";
    case Activation::Tanh: return "tanh";
    case Activation::Relu: return "relu";
    case Activation::Linear: return "linear";
  }
  return "?";
}

/// Parses an activation name; throws std::invalid_argument naming the allowed values.
inline Activation parse_activation(const std::string& s) {
  if (s == "sigmoid") return Activation::Sigmoid;
  if (s == "tanh") return Activation::Tanh;
  if (s == "relu") return Activation::Relu;
  if (s == "linear") return Activation::Linear;
  throw std::invalid_argument("activation must be sigmoid, tanh, relu or linear, got '" + s + "'");
}

/// Applies `a` in place to every element.
template <class Derived>
void apply_activation(Activation a, Eigen::MatrixBase<Derived>& x) {
  switch (a) {
    case Activation::Sigmoid: x = (1.0f + (-x.array()).exp()).inverse().matrix(); break;
    case Activation::Tanh: x = x.array().tanh().matrix(); break;
    case Activation::Relu: x = x.array().max(0.0f).matrix(); break;
    case Activation::Linear: break;
  }
}

/// The most parameters an MLP may have: 2^28 (1 GiB of float32 per genome, 1 GiB per individual of a
/// population). Offsets and sizes are 64-bit (Eigen::Index) and overflow-checked besides, so the cap
/// bounds memory, not arithmetic.
inline constexpr std::int64_t kMaxMlpParams = std::int64_t{1} << 28;

namespace detail {
/// a * b + c in Eigen::Index; throws std::overflow_error instead of wrapping.
inline Eigen::Index checked_mul_add(Eigen::Index a, Eigen::Index b, Eigen::Index c) {
  Eigen::Index ab = 0, sum = 0;
  if (__builtin_mul_overflow(a, b, &ab) || __builtin_add_overflow(ab, c, &sum))
    throw std::overflow_error("MlpShape: parameter offset overflows 64 bits (" + std::to_string(a) + " * " +
                              std::to_string(b) + " + " + std::to_string(c) + ")");
  return sum;
}
}  // namespace detail

/// Layer sizes and activations of a fixed-topology MLP, e.g. {3, 50, 1}.
struct MlpShape {
  std::vector<int> sizes;                      ///< input, hidden..., output; at least 2 entries
  Activation hidden = Activation::Sigmoid;     ///< on every hidden layer
  Activation output = Activation::Sigmoid;     ///< on the output layer

  MlpShape() = default;
  MlpShape(std::vector<int> s, Activation h = Activation::Sigmoid, Activation o = Activation::Sigmoid)
      : sizes(std::move(s)), hidden(h), output(o) {
    validate();
  }
  /// Throws ConfigError unless there are >= 2 layers of 1..65536 units each and at most
  /// kMaxMlpParams parameters in all (counted in 64 bits).
  void validate() const {
    require(sizes.size() >= 2, "MlpShape.sizes", "at least 2 layers (input, output)",
            std::to_string(sizes.size()) + " layers");
    for (std::size_t i = 0; i < sizes.size(); ++i)
      require_in("MlpShape.sizes[" + std::to_string(i) + "]", sizes[i], 1, 65536);
    std::int64_t params = 0;
    for (std::size_t i = 0; i + 1 < sizes.size(); ++i)
      params += static_cast<std::int64_t>(sizes[i + 1]) * (static_cast<std::int64_t>(sizes[i]) + 1);
    require(params <= kMaxMlpParams, "MlpShape", "at most " + std::to_string(kMaxMlpParams) + " parameters",
            std::to_string(params));
  }
  int inputs() const { return sizes.front(); }
  int outputs() const { return sizes.back(); }
  int num_layers() const { return static_cast<int>(sizes.size()) - 1; }  ///< weight layers
  /// Offset of W_l in the genome, l in 0..num_layers() (num_layers() gives num_params()). 64-bit and
  /// overflow-checked, so even a shape that skipped validate() cannot wrap into a short buffer.
  Eigen::Index weight_offset(int l) const {
    if (l < 0 || l > num_layers())
      throw std::out_of_range("MlpShape: layer " + std::to_string(l) + " not in 0.." + std::to_string(num_layers()));
    Eigen::Index off = 0;
    for (int k = 0; k < l; ++k) off = detail::checked_mul_add(sizes[k + 1], Eigen::Index{sizes[k]} + 1, off);
    return off;
  }
  /// Number of weights in W_l, sizes[l+1] * sizes[l].
  Eigen::Index weight_count(int l) const {
    if (l < 0 || l >= num_layers())
      throw std::out_of_range("MlpShape: layer " + std::to_string(l) + " not in 0.." + std::to_string(num_layers() - 1));
    return detail::checked_mul_add(sizes[l + 1], sizes[l], 0);
  }
  /// Offset of b_l in the genome.
  Eigen::Index bias_offset(int l) const { return detail::checked_mul_add(1, weight_offset(l), weight_count(l)); }
  /// Total number of parameters (weights and biases).
  Eigen::Index num_params() const { return weight_offset(num_layers()); }
  /// "3-50-1 sigmoid/sigmoid".
  std::string describe() const {
    std::string s;
    for (std::size_t i = 0; i < sizes.size(); ++i) s += (i ? "-" : "") + std::to_string(sizes[i]);
    return s + " " + activation_name(hidden) + "/" + activation_name(output);
  }
  bool operator==(const MlpShape& o) const { return sizes == o.sizes && hidden == o.hidden && output == o.output; }
};

/// Read-only view of layer l's weights inside a genome, (sizes[l+1] x sizes[l]).
inline Eigen::Map<const Eigen::MatrixXf> layer_weights(const MlpShape& s, const float* genome, int l) {
  return {genome + s.weight_offset(l), s.sizes[l + 1], s.sizes[l]};
}
/// Read-only view of layer l's biases inside a genome, (sizes[l+1]).
inline Eigen::Map<const Eigen::VectorXf> layer_biases(const MlpShape& s, const float* genome, int l) {
  return {genome + s.bias_offset(l), s.sizes[l + 1]};
}

/// Forward passes of one shape. Holds scratch buffers, so one Mlp per thread; no allocation per call.
class Mlp {
 public:
  explicit Mlp(MlpShape shape) : shape_(std::move(shape)) {
    shape_.validate();
    int widest = 0;
    for (int n : shape_.sizes) widest = std::max(widest, n);  // validate() bounds each size to 1..65536
    a_.resize(widest);
    b_.resize(widest);
  }
  const MlpShape& shape() const { return shape_; }

  /// One input (inputs()) -> `out` (outputs()), with the genome's weights. The genome must hold
  /// num_params() floats; this is checked.
  void forward(const Eigen::Ref<const Eigen::VectorXf>& genome, const Eigen::Ref<const Eigen::VectorXf>& input,
               Eigen::Ref<Eigen::VectorXf> out) {
    check(genome.size(), input.size(), out.size());
    forward_unchecked(genome.data(), input.data(), out.data());
  }
  /// Convenience: returns the output vector.
  Eigen::VectorXf forward(const Eigen::Ref<const Eigen::VectorXf>& genome,
                          const Eigen::Ref<const Eigen::VectorXf>& input) {
    Eigen::VectorXf out(shape_.outputs());
    forward(genome, input, out);
    return out;
  }
  /// A batch of inputs (inputs() x B) through one genome -> (outputs() x B).
  Eigen::MatrixXf forward_batch(const Eigen::Ref<const Eigen::VectorXf>& genome,
                                const Eigen::Ref<const Eigen::MatrixXf>& inputs) const {
    if (genome.size() != shape_.num_params())
      throw std::invalid_argument("Mlp: genome has " + std::to_string(genome.size()) + " parameters, shape " +
                                  shape_.describe() + " needs " + std::to_string(shape_.num_params()));
    if (inputs.rows() != shape_.inputs())
      throw std::invalid_argument("Mlp: batch has " + std::to_string(inputs.rows()) + " input rows, expected " +
                                  std::to_string(shape_.inputs()));
    Eigen::MatrixXf x = inputs;
    for (int l = 0; l < shape_.num_layers(); ++l) {
      Eigen::MatrixXf y = layer_weights(shape_, genome.data(), l) * x;
      y.colwise() += layer_biases(shape_, genome.data(), l);
      if (l + 1 < shape_.num_layers()) apply_activation(shape_.hidden, y);
      else apply_activation(shape_.output, y);
      x.swap(y);
    }
    return x;
  }
  /// The hot path for simulators: raw pointers, no checks, no allocation.
  void forward_unchecked(const float* genome, const float* input, float* out) {
    const float* x = input;
    for (int l = 0; l < shape_.num_layers(); ++l) {
      const int n_in = shape_.sizes[l], n_out = shape_.sizes[l + 1];
      const bool last = l + 1 == shape_.num_layers();
      float* y = last ? out : (l % 2 == 0 ? a_.data() : b_.data());
      Eigen::Map<Eigen::VectorXf> yv(y, n_out);
      yv.noalias() = layer_weights(shape_, genome, l) * Eigen::Map<const Eigen::VectorXf>(x, n_in);
      yv += layer_biases(shape_, genome, l);
      apply_activation(last ? shape_.output : shape_.hidden, yv);
      x = y;
    }
  }

 private:
  void check(Eigen::Index g, Eigen::Index in, Eigen::Index out) const {
    if (g != shape_.num_params())
      throw std::invalid_argument("Mlp: genome has " + std::to_string(g) + " parameters, shape " + shape_.describe() +
                                  " needs " + std::to_string(shape_.num_params()));
    if (in != shape_.inputs())
      throw std::invalid_argument("Mlp: input has " + std::to_string(in) + " values, expected " +
                                  std::to_string(shape_.inputs()));
    if (out != shape_.outputs())
      throw std::invalid_argument("Mlp: output has " + std::to_string(out) + " values, expected " +
                                  std::to_string(shape_.outputs()));
  }
  MlpShape shape_;
  Eigen::VectorXf a_, b_;  // ping-pong buffers for hidden activations
};

/// Index of the largest output (ties -> the lowest index), for argmax policies.
inline int argmax(const Eigen::Ref<const Eigen::VectorXf>& v) {
  Eigen::Index i = 0;
  v.maxCoeff(&i);
  return static_cast<int>(i);
}

}  // namespace anv1
