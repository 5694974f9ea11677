#pragma once
/// \file Fixed-topology multilayer perceptrons whose weights are one flat genome, with or without memory.
///
/// Genome layout, layer by layer (l = 0 .. L-2, from layer_inputs(l) inputs to sizes[l+1] outputs):
///   W_l  (sizes[l+1] x layer_inputs(l)) stored column-major: column j holds the weights leaving input j,
///   b_l  (sizes[l+1])
/// so genome = [W_0, b_0, W_1, b_1, ...]. Column j of W_l is row j of a Keras Dense kernel
/// (in x out), which is what the baseline's per-row mutation acts on.
///
/// A net with memory (MlpMemory) is the same layout with a wider first layer: layer_inputs(0) =
/// sizes[0] x (1 + history) + (recurrent ? sizes[1] : 0), its columns in the order
///   x_t (sizes[0]), x_{t-1}, ..., x_{t-history}, then h_{t-1} (the first hidden layer's last values),
/// which is an Elman network (Elman 1990) when `recurrent`, a sliding input window when `history` > 0.
/// Every operator that walks the layout (crossover, mutation, initialisation) so covers the recurrent
/// weights too, unchanged. Such a net is stepped by RecurrentMlp (recurrent.hpp), which holds the state;
/// Mlp runs memory-free shapes only.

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

/// The most past inputs a net may see besides the current one.
inline constexpr int kMaxMlpHistory = 16;

/// What a net remembers between the steps of an episode. Both off: a feedforward net.
struct MlpMemory {
  bool recurrent = false;  ///< the first hidden layer's last values feed back into it (Elman)
  int history = 0;         ///< the last `history` inputs join the current one, 0..kMaxMlpHistory
  bool any() const { return recurrent || history > 0; }
  bool operator==(const MlpMemory& o) const { return recurrent == o.recurrent && history == o.history; }
};

/// Layer sizes and activations of a fixed-topology MLP, e.g. {3, 50, 1}, and its memory.
struct MlpShape {
  std::vector<int> sizes;                      ///< input, hidden..., output; at least 2 entries
  Activation hidden = Activation::Sigmoid;     ///< on every hidden layer
  Activation output = Activation::Sigmoid;     ///< on the output layer
  MlpMemory memory;                            ///< none by default

  MlpShape() = default;
  MlpShape(std::vector<int> s, Activation h = Activation::Sigmoid, Activation o = Activation::Sigmoid,
           MlpMemory m = {})
      : sizes(std::move(s)), hidden(h), output(o), memory(m) {
    validate();
  }
  /// Throws ConfigError unless there are >= 2 layers of 1..65536 units each, a hidden layer when
  /// recurrent, a history in 0..kMaxMlpHistory and at most kMaxMlpParams parameters in all (counted in
  /// 64 bits).
  void validate() const {
    require(sizes.size() >= 2, "MlpShape.sizes", "at least 2 layers (input, output)",
            std::to_string(sizes.size()) + " layers");
    for (std::size_t i = 0; i < sizes.size(); ++i)
      require_in("MlpShape.sizes[" + std::to_string(i) + "]", sizes[i], 1, 65536);
    require(!memory.recurrent || sizes.size() >= 3, "MlpShape.memory.recurrent",
            "a hidden layer to feed back (at least 3 layers)", std::to_string(sizes.size()) + " layers");
    require_in("MlpShape.memory.history", memory.history, 0, kMaxMlpHistory);
    std::int64_t params = 0;
    for (int l = 0; l < num_layers(); ++l)
      params += static_cast<std::int64_t>(sizes[static_cast<std::size_t>(l) + 1]) * (std::int64_t{layer_inputs(l)} + 1);
    require(params <= kMaxMlpParams, "MlpShape", "at most " + std::to_string(kMaxMlpParams) + " parameters",
            std::to_string(params));
  }
  int inputs() const { return sizes.front(); }
  int outputs() const { return sizes.back(); }
  int num_layers() const { return static_cast<int>(sizes.size()) - 1; }  ///< weight layers
  /// Inputs of weight layer l: sizes[l], and for layer 0 of a net with memory also the past inputs and
  /// the fed-back hidden values (the file comment's order). At most 65536 x 17 + 65536, so an int.
  int layer_inputs(int l) const {
    if (l != 0) return sizes[static_cast<std::size_t>(l)];
    return sizes[0] * (1 + memory.history) + (memory.recurrent && sizes.size() >= 3 ? sizes[1] : 0);
  }
  /// Values a net of this shape carries from one step to the next: the past inputs, then the fed-back
  /// hidden values; 0 for a feedforward net.
  int state_size() const { return layer_inputs(0) - sizes[0]; }
  /// Offset of W_l in the genome, l in 0..num_layers() (num_layers() gives num_params()). 64-bit and
  /// overflow-checked, so even a shape that skipped validate() cannot wrap into a short buffer.
  Eigen::Index weight_offset(int l) const {
    if (l < 0 || l > num_layers())
      throw std::out_of_range("MlpShape: layer " + std::to_string(l) + " not in 0.." + std::to_string(num_layers()));
    Eigen::Index off = 0;
    for (int k = 0; k < l; ++k) off = detail::checked_mul_add(sizes[k + 1], Eigen::Index{layer_inputs(k)} + 1, off);
    return off;
  }
  /// Number of weights in W_l, sizes[l+1] * layer_inputs(l).
  Eigen::Index weight_count(int l) const {
    if (l < 0 || l >= num_layers())
      throw std::out_of_range("MlpShape: layer " + std::to_string(l) + " not in 0.." + std::to_string(num_layers() - 1));
    return detail::checked_mul_add(sizes[l + 1], layer_inputs(l), 0);
  }
  /// Offset of b_l in the genome.
  Eigen::Index bias_offset(int l) const { return detail::checked_mul_add(1, weight_offset(l), weight_count(l)); }
  /// Total number of parameters (weights and biases).
  Eigen::Index num_params() const { return weight_offset(num_layers()); }
  /// "3-50-1 sigmoid/sigmoid", "13-10-3 tanh/linear recurrent", "... history 2".
  std::string describe() const {
    std::string s;
    for (std::size_t i = 0; i < sizes.size(); ++i) s += (i ? "-" : "") + std::to_string(sizes[i]);
    s += std::string(" ") + activation_name(hidden) + "/" + activation_name(output);
    if (memory.recurrent) s += " recurrent";
    if (memory.history > 0) s += " history " + std::to_string(memory.history);
    return s;
  }
  bool operator==(const MlpShape& o) const {
    return sizes == o.sizes && hidden == o.hidden && output == o.output && memory == o.memory;
  }
};

/// Read-only view of layer l's weights inside a genome, (sizes[l+1] x layer_inputs(l)).
inline Eigen::Map<const Eigen::MatrixXf> layer_weights(const MlpShape& s, const float* genome, int l) {
  return {genome + s.weight_offset(l), s.sizes[l + 1], s.layer_inputs(l)};
}
/// Read-only view of layer l's biases inside a genome, (sizes[l+1]).
inline Eigen::Map<const Eigen::VectorXf> layer_biases(const MlpShape& s, const float* genome, int l) {
  return {genome + s.bias_offset(l), s.sizes[l + 1]};
}

namespace detail {
/// The layer loop of every forward pass (Mlp's, RecurrentMlp's): `x` holds layer_inputs(0) values;
/// layer 0 writes into `first` (kept: a recurrent net feeds it back), the later hidden layers alternate
/// between `a` and `b`, the output layer writes `out`. Each buffer holds the widest layer. No checks.
inline void forward_layers(const MlpShape& s, const float* genome, const float* x, float* first, float* a, float* b,
                           float* out) {
  for (int l = 0; l < s.num_layers(); ++l) {
    const int n_in = s.layer_inputs(l), n_out = s.sizes[static_cast<std::size_t>(l) + 1];
    const bool last = l + 1 == s.num_layers();
    float* y = last ? out : l == 0 ? first : (l % 2 == 1 ? a : b);
    Eigen::Map<Eigen::VectorXf> yv(y, n_out);
    yv.noalias() = layer_weights(s, genome, l) * Eigen::Map<const Eigen::VectorXf>(x, n_in);
    yv += layer_biases(s, genome, l);
    apply_activation(last ? s.output : s.hidden, yv);
    x = y;
  }
}

/// The widest layer of `s` (validate() bounds each size to 1..65536).
inline int widest_layer(const MlpShape& s) {
  int widest = 0;
  for (int n : s.sizes) widest = std::max(widest, n);
  return widest;
}
}  // namespace detail

/// Forward passes of one memory-free shape. Holds scratch buffers, so one Mlp per thread; no
/// allocation per call. A shape with memory needs its state carried: RecurrentMlp (recurrent.hpp).
class Mlp {
 public:
  explicit Mlp(MlpShape shape) : shape_(std::move(shape)) {
    shape_.validate();
    if (shape_.memory.any())
      throw std::invalid_argument("Mlp: " + shape_.describe() + " carries state between steps; step it with RecurrentMlp");
    const int widest = detail::widest_layer(shape_);
    h_.resize(widest);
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
    detail::forward_layers(shape_, genome, input, h_.data(), a_.data(), b_.data(), out);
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
  Eigen::VectorXf h_, a_, b_;  // hidden activations: the first layer's, then ping-pong
};

/// Index of the largest output (ties -> the lowest index), for argmax policies.
inline int argmax(const Eigen::Ref<const Eigen::VectorXf>& v) {
  Eigen::Index i = 0;
  v.maxCoeff(&i);
  return static_cast<int>(i);
}

}  // namespace anv1
