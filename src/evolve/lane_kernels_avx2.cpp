// The AVX2 kernels of lane_kernels.hpp. This file alone is compiled with -mavx2 (and without FMA, so
// that a multiply-add stays two roundings, as on baseline x86-64), at -O3: every Eigen function it uses
// is inlined, so it shares no inline function with other objects at link time, neither giving baseline
// code an AVX2 copy nor taking a copy built with FMA (tests/evolve/check_avx2_symbols.cmake checks the
// object). Hence only dense_layer.hpp's plain data and Eigen's packet functions here.
#include <Eigen/Core>

#include <cstddef>

#if !defined(EIGEN_VECTORIZE_AVX2) || defined(EIGEN_VECTORIZE_FMA)
#error "lane_kernels_avx2.cpp must be compiled with -mavx2 and without -mfma"
#endif

#include "anv1/evolve/dense_layer.hpp"
#include "dense_layer.inl"

namespace anv1::detail {

void dense_layer_avx2_unchecked(const DenseLayer& layer) { dense_layer_packets<Eigen::internal::Packet8f>(layer); }

// Eigen's sigmoid expression, (1 + exp(-x))^-1, as its packet path evaluates it. The negation flips the
// sign bit, as Eigen's SSE one does (its AVX one subtracts from zero, which keeps a NaN's sign).
void sigmoid_packets_avx2(float* x, std::size_t n) {
  using namespace Eigen::internal;
  const Packet8f one = pset1<Packet8f>(1.0f), sign = pset1frombits<Packet8f>(0x80000000u);
  for (std::size_t i = 0; i < n; i += 8)
    pstoreu(x + i, pdiv(one, padd(one, pexp(pxor(ploadu<Packet8f>(x + i), sign)))));
}

void tanh_packets_avx2(float* x, std::size_t n) {
  using namespace Eigen::internal;
  for (std::size_t i = 0; i < n; i += 8) pstoreu(x + i, ptanh(ploadu<Packet8f>(x + i)));
}

}  // namespace anv1::detail
