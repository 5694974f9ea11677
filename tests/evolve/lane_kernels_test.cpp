// The lane kernels (lane_kernels.hpp): the AVX2 ones give the baseline build's values bit for bit, on a
// spread of every float bit pattern (the activations) and on random layers (the dense layer).
#include <gtest/gtest.h>

#include <cstdint>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/evolve/lane_kernels.hpp"

using namespace anv1;
using anv1::detail::activate_packets_avx2;
using anv1::detail::activate_packets_baseline;

namespace {

// Bit patterns first, first + step, ... (wrapping past 2^32), count of them, a multiple of 8.
Eigen::VectorXf patterns(std::uint64_t first, std::uint64_t step, std::size_t count) {
  Eigen::VectorXf x(static_cast<Eigen::Index>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const auto bits = static_cast<std::uint32_t>(first + i * step);
    std::memcpy(&x[static_cast<Eigen::Index>(i)], &bits, 4);
  }
  return x;
}

// Patterns where the two kernels' bits differ (NaNs compared by their bits too).
std::size_t differences(Activation a, const Eigen::VectorXf& x, std::uint32_t* first_bad) {
  Eigen::VectorXf base = x, avx = x;
  activate_packets_baseline(a, base.data(), static_cast<std::size_t>(base.size()));
  activate_packets_avx2(a, avx.data(), static_cast<std::size_t>(avx.size()));
  std::size_t bad = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::memcmp(&base[i], &avx[i], 4) != 0 && bad++ == 0) std::memcpy(first_bad, &x[i], 4);
  return bad;
}

}  // namespace

TEST(LaneKernels, TheBaselinePathIsApplyActivationOnEveryElement) {
  // An aligned vector of a multiple of 4 elements: apply_activation's packet part is all of it.
  for (Activation a : {Activation::Sigmoid, Activation::Tanh, Activation::Relu, Activation::Linear}) {
    Eigen::VectorXf x = Eigen::VectorXf::LinSpaced(4096, -30.0f, 30.0f), ref = x;
    activate_packets_baseline(a, x.data(), 4096);
    apply_activation(a, ref);
    EXPECT_EQ(std::memcmp(x.data(), ref.data(), 4096 * 4), 0) << activation_name(a);
  }
}

TEST(LaneKernels, Avx2GivesTheBaselineBitsOnEvery256thFloatPattern) {
  if (!detail::avx2_available()) GTEST_SKIP() << "this CPU or build has no AVX2 kernels";
  // 2^24 patterns, 256 apart, starting off the round numbers: every exponent, both signs, the
  // denormals, infinities and NaNs; in chunks to bound the memory.
  for (Activation a : {Activation::Sigmoid, Activation::Tanh}) {
    std::size_t bad = 0;
    std::uint32_t first_bad = 0;
    for (std::uint64_t chunk = 0; chunk < 16; ++chunk)
      bad += differences(a, patterns(chunk * (std::uint64_t{1} << 28) + 77, 256, std::size_t{1} << 20), &first_bad);
    EXPECT_EQ(bad, 0u) << activation_name(a) << ": first differing pattern 0x" << std::hex << first_bad;
  }
  // The special values outright.
  Eigen::VectorXf special(8);
  special << 0.0f, -0.0f, 88.7f, -88.8f, 1e-40f, -1e-40f, INFINITY, -INFINITY;
  std::uint32_t first_bad = 0;
  EXPECT_EQ(differences(Activation::Sigmoid, special, &first_bad), 0u);
  EXPECT_EQ(differences(Activation::Tanh, special, &first_bad), 0u);
}

// All 2^32 patterns (about two minutes): run with --gtest_also_run_disabled_tests.
TEST(LaneKernels, DISABLED_Avx2GivesTheBaselineBitsOnEveryFloat) {
  if (!detail::avx2_available()) GTEST_SKIP() << "this CPU or build has no AVX2 kernels";
  for (Activation a : {Activation::Sigmoid, Activation::Tanh}) {
    std::size_t bad = 0;
    std::uint32_t first_bad = 0;
    for (std::uint64_t chunk = 0; chunk < 4096; ++chunk)
      bad += differences(a, patterns(chunk << 20, 1, std::size_t{1} << 20), &first_bad);
    EXPECT_EQ(bad, 0u) << activation_name(a) << ": first differing pattern 0x" << std::hex << first_bad;
  }
}

TEST(LaneKernels, TheDispatchTakesAvx2OnlyWhereTheCpuHasIt) {
  Eigen::VectorXf x = Eigen::VectorXf::LinSpaced(64, -5.0f, 5.0f), ref = x;
  detail::activate_packets(Activation::Sigmoid, x.data(), 64);
  activate_packets_baseline(Activation::Sigmoid, ref.data(), 64);
  EXPECT_EQ(std::memcmp(x.data(), ref.data(), 64 * 4), 0);
  if (!detail::avx2_available()) {
    EXPECT_THROW(activate_packets_avx2(Activation::Sigmoid, x.data(), 64), std::logic_error);
  }
}

namespace {

// A random layer of n_in x n_out over `lanes` lanes (a multiple of 8), through `kernel`.
std::vector<float> run_layer(void (*kernel)(const detail::DenseLayer&), int n_in, int n_out, int lanes,
                             std::uint64_t seed) {
  Rng rng(seed);
  auto spread = [&] { return static_cast<float>(rng.uniform(-1.0, 1.0) * std::pow(10.0, rng.uniform(-3.0, 2.0))); };
  const Eigen::Index params = Eigen::Index{n_out} * (n_in + 1);
  Eigen::VectorXf p(params * lanes), x(Eigen::Index{n_in} * lanes);
  Eigen::VectorXf y = Eigen::VectorXf::Zero(Eigen::Index{n_out} * lanes);
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] = spread();
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = spread();
  std::vector<const float*> xs;
  std::vector<float*> ys;
  for (int j = 0; j < n_in; ++j) xs.push_back(x.data() + Eigen::Index{j} * lanes);
  for (int i = 0; i < n_out; ++i) ys.push_back(y.data() + Eigen::Index{i} * lanes);
  detail::DenseLayer d;
  d.params = p.data();
  d.stride = lanes;
  d.n = lanes;
  d.weights = 0;
  d.biases = Eigen::Index{n_out} * n_in;
  d.n_in = n_in;
  d.n_out = n_out;
  d.x = xs.data();
  d.y = ys.data();
  kernel(d);
  return {y.data(), y.data() + y.size()};
}

}  // namespace

TEST(LaneKernels, Avx2DenseLayersGiveTheBaselineBits) {
  if (!detail::avx2_available()) GTEST_SKIP() << "this CPU or build has no AVX2 kernels";
  std::uint64_t seed = 1;
  // One output (the dot product), several, and past 127 inputs (blocks of 16 columns).
  for (auto [n_in, n_out] : std::vector<std::pair<int, int>>{{3, 50}, {50, 1}, {1, 1}, {130, 5}, {200, 1}, {7, 9}}) {
    const auto base = run_layer(detail::dense_layer_baseline, n_in, n_out, 24, seed);
    const auto avx = run_layer(detail::dense_layer_avx2, n_in, n_out, 24, seed++);
    EXPECT_EQ(std::memcmp(base.data(), avx.data(), base.size() * 4), 0) << n_in << " x " << n_out;
  }
}
