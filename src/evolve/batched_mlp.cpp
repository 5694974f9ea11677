// Many nets stepped together: the interleaved pass in Eigen's order, and the per-lane path.
// See include/anv1/evolve/batched_mlp.hpp for the contract and the order.
#include "anv1/evolve/batched_mlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "anv1/evolve/lane_kernels.hpp"

namespace anv1 {

namespace {

// Whether this build's Eigen computes a forward pass in the order the interleaved pass repeats: SSE
// packets of 4 floats, a multiply-add rounded twice, tanh's packet function (EIGEN_FAST_MATH) and
// aligned buffers (which decide where Eigen's packet part of a vector begins).
#if defined(EIGEN_VECTORIZE_SSE2) && !defined(EIGEN_VECTORIZE_AVX) && !defined(EIGEN_VECTORIZE_FMA) && \
    !defined(__FMA__) && !defined(EIGEN_DONT_VECTORIZE) && EIGEN_FAST_MATH && EIGEN_MAX_ALIGN_BYTES >= 16
constexpr bool kEigenOrderRepeatable = true;
#else
constexpr bool kEigenOrderRepeatable = false;
#endif
constexpr int kEigenPacket = 4;  // floats per Eigen packet where kEigenOrderRepeatable

constexpr int kMaxLanes = 1 << 20;
constexpr int kLaneAlign = BatchedMlp::kLaneBlock;  // rows are padded to whole AVX2 packets
constexpr int kTile = 64;      // lanes per tile: a tile's hidden values stay in the L1 cache

int padded(int lanes) { return (lanes + kLaneAlign - 1) / kLaneAlign * kLaneAlign; }

// Where row j of a per-lane path's rows of `lanes` floats begins.
std::size_t row_start(int j, int lanes) { return std::size_t(j) * std::size_t(lanes); }

// The element's scalar activation, as Eigen's scalar tail computes it: for the sigmoid its functors
// written out (negate, the C library's expf, add one, divide one by it), the others by Eigen's own code
// on a vector of one.
void activate_scalar(Activation a, float* x) {
  if (a == Activation::Sigmoid) {
    *x = 1.0f / (1.0f + std::exp(-*x));
    return;
  }
  Eigen::Map<Eigen::VectorXf> one(x, 1);
  apply_activation(a, one);
}

}  // namespace

// The inputs, states and outputs as rows of `stride` floats (lane k at [k]); the genomes tile by tile
// (param_index), so that a tile's parameters are one contiguous block however many lanes there are. The
// padding lanes hold zeros and compute harmless values nobody reads.
struct BatchedMlp::Interleaved {
  Interleaved(const MlpShape& s, int lanes) : shape(s), stride(padded(lanes)) {
    const Eigen::Index st = stride;
    params = Eigen::VectorXf::Zero(s.num_params() * st);
    input = Eigen::VectorXf::Zero(s.inputs() * st);
    state = Eigen::VectorXf::Zero(Eigen::Index{s.state_size()} * st);
    output = Eigen::VectorXf::Zero(s.outputs() * st);
    num_params = s.num_params();
    const Eigen::Index widest = detail::widest_layer(s);
    first.resize(widest * kTile);
    a.resize(widest * kTile);
    b.resize(widest * kTile);
    for (int l = 0; l < s.num_layers(); ++l) {
      weight_offset.push_back(s.weight_offset(l));
      bias_offset.push_back(s.bias_offset(l));
    }
  }

  // Lanes [t0, t0 + n) through every layer, then their states move on.
  void step_tile(int t0, int n) {
    const MlpShape& s = shape;
    const int inputs = s.inputs();
    std::vector<const float*>& x = rows_in;
    std::vector<float*>& y = rows_out;
    x.resize(static_cast<std::size_t>(s.layer_inputs(0)));
    for (int j = 0; j < s.layer_inputs(0); ++j)
      x[static_cast<std::size_t>(j)] = j < inputs ? input.data() + Eigen::Index{j} * stride + t0
                                                  : state.data() + Eigen::Index{j - inputs} * stride + t0;
    for (int l = 0; l < s.num_layers(); ++l) {
      const int n_in = s.layer_inputs(l), n_out = s.sizes[static_cast<std::size_t>(l) + 1];
      const bool last = l + 1 == s.num_layers();
      float* base = l == 0 ? first.data() : (l % 2 == 1 ? a.data() : b.data());
      y.resize(static_cast<std::size_t>(n_out));
      for (int i = 0; i < n_out; ++i)
        y[static_cast<std::size_t>(i)] =
            last ? output.data() + Eigen::Index{i} * stride + t0 : base + Eigen::Index{i} * kTile;
      layer(l, n_in, n_out, t0, n);
      activate(last ? s.output : s.hidden, n_out, n);
      x.assign(y.begin(), y.end());
    }
    advance_state(t0, n);
  }

  // W_l x + b_l into the rows y, in Eigen's order (lane_kernels.hpp).
  void layer(int l, int n_in, int n_out, int t0, int n) {
    detail::DenseLayer d;
    d.params = params.data() + tile_offset(t0, num_params);
    d.stride = tile_width(t0, stride);
    d.n = n;
    d.weights = weight_offset[static_cast<std::size_t>(l)];
    d.biases = bias_offset[static_cast<std::size_t>(l)];
    d.n_in = n_in;
    d.n_out = n_out;
    d.x = rows_in.data();
    d.y = rows_out.data();
    detail::dense_layer(d);
  }

  // Eigen's packet functions for the first 4 * floor(units / 4) units, its scalar ones for the rest.
  void activate(Activation act, int n_out, int n) {
    const int packet_units = n_out / kEigenPacket * kEigenPacket;
    for (int i = 0; i < n_out; ++i) {
      float* out = rows_out[static_cast<std::size_t>(i)];
      if (i < packet_units) detail::activate_packets(act, out, static_cast<std::size_t>(n));
      else for (int k = 0; k < n; ++k) activate_scalar(act, out + k);
    }
  }

  // The window takes the new input in front; a recurrent net keeps its first hidden layer.
  void advance_state(int t0, int n) {
    const MlpShape& s = shape;
    const int inputs = s.inputs(), window = inputs * s.memory.history;
    auto row = [&](int r) { return state.data() + Eigen::Index{r} * stride + t0; };
    for (int r = window - 1; r >= inputs; --r) std::copy_n(row(r - inputs), n, row(r));
    for (int r = 0; r < std::min(inputs, window); ++r)
      std::copy_n(input.data() + Eigen::Index{r} * stride + t0, n, row(r));
    if (s.memory.recurrent)
      for (int i = 0; i < s.sizes[1]; ++i) std::copy_n(first.data() + Eigen::Index{i} * kTile, n, row(window + i));
  }

  void step() {
    for (int t0 = 0; t0 < stride; t0 += kTile) step_tile(t0, std::min(kTile, stride - t0));
  }

  // The parameter layout, tile by tile: the tile of lanes [t0, t0 + kTile) of a batch of `stride` lanes
  // holds rows of tile_width floats from tile_offset on (every tile before it is full).
  static int tile_width(int t0, int stride) { return std::min(kTile, stride - t0); }
  static Eigen::Index tile_offset(int t0, Eigen::Index num_params) { return Eigen::Index{t0} * num_params; }
  // Where parameter p of lane k is.
  static Eigen::Index param_index(Eigen::Index p, int k, int stride, Eigen::Index num_params) {
    const int t0 = k / kTile * kTile;
    return tile_offset(t0, num_params) + p * tile_width(t0, stride) + (k - t0);
  }
  float& param(Eigen::Index p, int k) { return params[param_index(p, k, stride, num_params)]; }

  // Rows of `old_stride` floats to rows of this->stride, keeping lanes `keep`.
  static Eigen::VectorXf gather(const Eigen::VectorXf& from, Eigen::Index rows, int old_stride, int new_stride,
                                const std::vector<int>& keep) {
    Eigen::VectorXf to = Eigen::VectorXf::Zero(rows * new_stride);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const float* src = from.data() + r * old_stride;
      float* dst = to.data() + r * new_stride;
      for (std::size_t i = 0; i < keep.size(); ++i) dst[i] = src[keep[i]];
    }
    return to;
  }

  // Everything is built aside first, so that a failed allocation leaves the batch as it was.
  void keep_lanes(const std::vector<int>& keep) {
    const int kept_stride = padded(static_cast<int>(keep.size()));
    Eigen::VectorXf kept_params = Eigen::VectorXf::Zero(num_params * kept_stride);
    for (std::size_t i = 0; i < keep.size(); ++i)
      for (Eigen::Index p = 0; p < num_params; ++p)
        kept_params[param_index(p, static_cast<int>(i), kept_stride, num_params)] =
            params[param_index(p, keep[i], stride, num_params)];
    Eigen::VectorXf kept_input = gather(input, shape.inputs(), stride, kept_stride, keep);
    Eigen::VectorXf kept_state = gather(state, shape.state_size(), stride, kept_stride, keep);
    Eigen::VectorXf kept_output = gather(output, shape.outputs(), stride, kept_stride, keep);
    params.swap(kept_params);
    input.swap(kept_input);
    state.swap(kept_state);
    output.swap(kept_output);
    stride = kept_stride;
  }

  MlpShape shape;
  int stride;
  Eigen::Index num_params = 0;
  Eigen::VectorXf params, input, state, output;
  Eigen::VectorXf first, a, b;  // one tile's hidden layers, rows of kTile
  std::vector<Eigen::Index> weight_offset, bias_offset;
  std::vector<const float*> rows_in;
  std::vector<float*> rows_out;
};

BatchedMlp::BatchedMlp(MlpShape shape, const std::vector<const float*>& genomes, Path path) : shape_(std::move(shape)) {
  shape_.validate();
  if (genomes.empty() || genomes.size() > static_cast<std::size_t>(kMaxLanes))
    throw std::invalid_argument("BatchedMlp: lanes must be in 1..1048576, got " + std::to_string(genomes.size()));
  for (std::size_t k = 0; k < genomes.size(); ++k)
    if (!genomes[k]) throw std::invalid_argument("BatchedMlp: genome " + std::to_string(k) + " is null");
  lanes_ = static_cast<int>(genomes.size());
  const Eigen::Index params = shape_.num_params();
  if (path == Path::Best && kEigenOrderRepeatable) {
    fast_ = std::make_unique<Interleaved>(shape_, lanes_);
    for (int k = 0; k < lanes_; ++k) {
      const float* g = genomes[static_cast<std::size_t>(k)];
      for (Eigen::Index p = 0; p < params; ++p) fast_->param(p, k) = g[p];
    }
    return;
  }
  genomes_.resize(params, lanes_);
  for (int k = 0; k < lanes_; ++k) std::copy_n(genomes[static_cast<std::size_t>(k)], params, genomes_.col(k).data());
  net_ = std::make_unique<RecurrentMlp>(shape_, lanes_);
  in_.assign(static_cast<std::size_t>(shape_.inputs()) * static_cast<std::size_t>(lanes_), 0.0f);
  out_.assign(static_cast<std::size_t>(shape_.outputs()) * static_cast<std::size_t>(lanes_), 0.0f);
  x_.resize(shape_.inputs());
  y_.resize(shape_.outputs());
}

BatchedMlp::~BatchedMlp() = default;
BatchedMlp::BatchedMlp(BatchedMlp&&) noexcept = default;
BatchedMlp& BatchedMlp::operator=(BatchedMlp&&) noexcept = default;

bool BatchedMlp::interleaved() const { return fast_ != nullptr; }

float* BatchedMlp::input_row(int j) {
  if (j < 0 || j >= shape_.inputs())
    throw std::out_of_range("BatchedMlp: input " + std::to_string(j) + " not in 0.." +
                            std::to_string(shape_.inputs() - 1));
  return fast_ ? fast_->input.data() + Eigen::Index{j} * fast_->stride : in_.data() + row_start(j, lanes_);
}

const float* BatchedMlp::output_row(int j) const {
  if (j < 0 || j >= shape_.outputs())
    throw std::out_of_range("BatchedMlp: output " + std::to_string(j) + " not in 0.." +
                            std::to_string(shape_.outputs() - 1));
  return fast_ ? fast_->output.data() + Eigen::Index{j} * fast_->stride : out_.data() + row_start(j, lanes_);
}

void BatchedMlp::step() {
  if (fast_) {
    fast_->step();
    return;
  }
  const int ni = shape_.inputs(), no = shape_.outputs();
  for (int k = 0; k < lanes_; ++k) {
    for (int j = 0; j < ni; ++j) x_[j] = in_[row_start(j, lanes_) + std::size_t(k)];
    net_->step_unchecked(k, genomes_.col(k).data(), x_.data(), y_.data());
    for (int j = 0; j < no; ++j) out_[row_start(j, lanes_) + std::size_t(k)] = y_[j];
  }
}

void BatchedMlp::keep_lanes(const std::vector<int>& keep) {
  if (keep.empty()) throw std::invalid_argument("BatchedMlp::keep_lanes: keeps no lane");
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i] < 0 || keep[i] >= lanes_ || (i > 0 && keep[i] <= keep[i - 1]))
      throw std::invalid_argument("BatchedMlp::keep_lanes: lanes must be strictly increasing in 0.." +
                                  std::to_string(lanes_ - 1) + ", got " + std::to_string(keep[i]) + " at position " +
                                  std::to_string(i));
  const int kept = static_cast<int>(keep.size());
  if (fast_) {
    fast_->keep_lanes(keep);
  } else {
    Population g(genomes_.rows(), kept);
    std::vector<float> in(row_start(shape_.inputs(), kept)), out(row_start(shape_.outputs(), kept));
    for (int i = 0; i < kept; ++i) {
      const int from = keep[std::size_t(i)];
      g.col(i) = genomes_.col(from);
      for (int j = 0; j < shape_.inputs(); ++j)
        in[row_start(j, kept) + std::size_t(i)] = in_[row_start(j, lanes_) + std::size_t(from)];
      for (int j = 0; j < shape_.outputs(); ++j)
        out[row_start(j, kept) + std::size_t(i)] = out_[row_start(j, lanes_) + std::size_t(from)];
    }
    net_->keep_lanes(keep);
    genomes_.swap(g);
    in_.swap(in);
    out_.swap(out);
  }
  lanes_ = kept;
}

}  // namespace anv1
