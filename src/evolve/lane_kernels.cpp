// The baseline build's lane kernels and the run-time choice of the AVX2 ones.
#include "anv1/evolve/lane_kernels.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "dense_layer.inl"

namespace anv1::detail {

#if defined(ANV1_HAVE_AVX2_KERNELS)
void dense_layer_avx2_unchecked(const DenseLayer& layer);  // lane_kernels_avx2.cpp
void sigmoid_packets_avx2(float* x, std::size_t n);
void tanh_packets_avx2(float* x, std::size_t n);
#endif

bool avx2_available() {
#if defined(ANV1_HAVE_AVX2_KERNELS)
  // libgcc's check covers the OS too (XSAVE enabled for the AVX state).
  static const bool yes = [] {
    const char* choice = std::getenv("ANV1_LANE_KERNELS");
    return __builtin_cpu_supports("avx2") && !(choice && std::string(choice) == "baseline");
  }();
  return yes;
#else
  return false;
#endif
}

namespace {
void require_avx2(const char* what) {
#if defined(ANV1_HAVE_AVX2_KERNELS)
  if (!avx2_available())
    throw std::logic_error(std::string(what) + ": no AVX2 (this CPU, or ANV1_LANE_KERNELS=baseline)");
#else
  throw std::logic_error(std::string(what) + ": this build has no AVX2 kernels");
#endif
}
}  // namespace

void dense_layer_baseline(const DenseLayer& layer) {
  dense_layer_packets<Eigen::internal::packet_traits<float>::type>(layer);
}

void dense_layer_avx2(const DenseLayer& layer) {
  require_avx2("dense_layer_avx2");
#if defined(ANV1_HAVE_AVX2_KERNELS)
  dense_layer_avx2_unchecked(layer);
#endif
}

void activate_packets_baseline(Activation a, float* x, std::size_t n) {
  // n is a multiple of every packet size and x is aligned, so Eigen takes its packet path throughout.
  Eigen::Map<Eigen::VectorXf, Eigen::Aligned16> v(x, static_cast<Eigen::Index>(n));
  apply_activation(a, v);
}

void activate_packets_avx2(Activation a, float* x, std::size_t n) {
  require_avx2("activate_packets_avx2");
#if defined(ANV1_HAVE_AVX2_KERNELS)
  switch (a) {
    case Activation::Sigmoid: sigmoid_packets_avx2(x, n); return;
    case Activation::Tanh: tanh_packets_avx2(x, n); return;
    case Activation::Relu:
    case Activation::Linear: activate_packets_baseline(a, x, n); return;
  }
#else
  (void)a, (void)x, (void)n;
#endif
}

// The dispatch calls the kernels directly once avx2_available() said yes: the checked entry points above
// would ask a second time for every row of every step.
void dense_layer(const DenseLayer& layer) {
#if defined(ANV1_HAVE_AVX2_KERNELS)
  if (avx2_available()) {
    dense_layer_avx2_unchecked(layer);
    return;
  }
#endif
  dense_layer_baseline(layer);
}

void activate_packets(Activation a, float* x, std::size_t n) {
#if defined(ANV1_HAVE_AVX2_KERNELS)
  if (avx2_available()) {
    if (a == Activation::Sigmoid) {
      sigmoid_packets_avx2(x, n);
      return;
    }
    if (a == Activation::Tanh) {
      tanh_packets_avx2(x, n);
      return;
    }
  }
#endif
  activate_packets_baseline(a, x, n);
}

}  // namespace anv1::detail
