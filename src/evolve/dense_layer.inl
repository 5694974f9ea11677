// The dense layer (dense_layer.hpp) over packets of lanes, written once and compiled once per
// instruction set (lane_kernels.cpp with the baseline's packets, lane_kernels_avx2.cpp with AVX2's).
// In an anonymous namespace: each object keeps its own copy, which the linker never merges.
#include <Eigen/Core>

#include <algorithm>

// The loops over the U packets unrolled, so that the packets live in registers, at any optimisation level.
#define ANV1_UNROLL _Pragma("GCC unroll 8")

namespace anv1::detail {
namespace {

// Eigen's order: a layer with one output is its dot product (the first term, each next one added, then
// into a zeroed result); with several, its column-major matrix-vector product (each block of columns
// summed from zero, the block sums added, times alpha = 1, into a zeroed result); then the bias.
// Eigen's multiply-add without FMA is pmul then padd, which is what is written here.
// Output i of lanes [k, k + U * packet size): U packets side by side, so that their sums, each a chain
// of dependent additions, overlap.
template <class Packet, int U>
void dense_output(const DenseLayer& L, int i, int k, int block) {
  using namespace Eigen::internal;
  constexpr int P = unpacket_traits<Packet>::size;
  const Packet zero = pset1<Packet>(0.0f), one = pset1<Packet>(1.0f);
  const Eigen::Index next_column = Eigen::Index{L.n_out} * L.stride;  // from W(i, j) to W(i, j + 1)
  const float* w = L.params + (L.weights + i) * L.stride + k;  // W(i, 0)
  const float* bias = L.params + (L.biases + i) * L.stride + k;
  Packet r[U];
  if (L.n_out == 1) {
    ANV1_UNROLL for (int u = 0; u < U; ++u) r[u] = pmul(ploadu<Packet>(w + u * P), ploadu<Packet>(L.x[0] + k + u * P));
    for (int j = 1; j < L.n_in; ++j) {
      w += next_column;
      ANV1_UNROLL for (int u = 0; u < U; ++u)
        r[u] = padd(r[u], pmul(ploadu<Packet>(w + u * P), ploadu<Packet>(L.x[j] + k + u * P)));
    }
    ANV1_UNROLL for (int u = 0; u < U; ++u) r[u] = padd(zero, r[u]);
  } else {
    ANV1_UNROLL for (int u = 0; u < U; ++u) r[u] = zero;
    for (int j0 = 0; j0 < L.n_in; j0 += block) {
      const int j1 = std::min(L.n_in, j0 + block);
      Packet c[U];
      ANV1_UNROLL for (int u = 0; u < U; ++u) c[u] = zero;
      for (int j = j0; j < j1; ++j, w += next_column)
        ANV1_UNROLL for (int u = 0; u < U; ++u)
          c[u] = padd(pmul(ploadu<Packet>(w + u * P), ploadu<Packet>(L.x[j] + k + u * P)), c[u]);
      ANV1_UNROLL for (int u = 0; u < U; ++u) r[u] = padd(pmul(c[u], one), r[u]);
    }
  }
  ANV1_UNROLL for (int u = 0; u < U; ++u) pstoreu(L.y[i] + k + u * P, padd(r[u], ploadu<Packet>(bias + u * P)));
}

template <class Packet>
void dense_layer_packets(const DenseLayer& L) {
  constexpr int P = Eigen::internal::unpacket_traits<Packet>::size, U = 4;
  const int block = L.n_in < 128 ? L.n_in : (L.n_out * static_cast<int>(sizeof(float)) < 32000 ? 16 : 4);
  for (int i = 0; i < L.n_out; ++i) {
    int k = 0;
    for (; k + U * P <= L.n; k += U * P) dense_output<Packet, U>(L, i, k, block);
    for (; k + 2 * P <= L.n; k += 2 * P) dense_output<Packet, 2>(L, i, k, block);
    for (; k < L.n; k += P) dense_output<Packet, 1>(L, i, k, block);
  }
}

}  // namespace
}  // namespace anv1::detail

#undef ANV1_UNROLL
