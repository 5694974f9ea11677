#pragma once
/// \file The kernels of BatchedMlp's interleaved pass (a dense layer, the activation of whole packets),
/// on the fastest instruction set that gives the very values of the baseline build.
///
/// Why: a population's policies spend their step in multiply-adds and in the exponential of their
/// sigmoids. The build targets baseline x86-64, where Eigen's packet exp takes about 11 ns for 4 floats
/// (SSE2 has no floor instruction; Eigen emulates it); compiled for AVX2 the same Eigen code takes
/// about 7 ns for 8. Every operation of these kernels is an exactly rounded IEEE operation (floor is
/// exact, and without FMA a multiply-add is a multiply and an add), applied lane by lane in the same
/// order, so both instruction sets give the same bits for every input:
/// tests/evolve/lane_kernels_test.cpp compares them on every 256th float bit pattern (and, in its
/// disabled Exhaustive case, on all 2^32) and on random layers.
///
/// Rows: value v of lane k lives at row_v[k]; a kernel reads and writes n lanes from each row pointer
/// it is given, n a multiple of 8, every row pointer aligned to 16 bytes. Where avx2_available() is
/// true, the environment variable ANV1_LANE_KERNELS=baseline (read once) keeps the baseline kernels.

#include <cstddef>

#include "anv1/evolve/dense_layer.hpp"
#include "anv1/evolve/mlp.hpp"

namespace anv1::detail {

/// One dense layer (dense_layer.hpp) in Eigen's order (batched_mlp.hpp's file comment).
/// With the CPU's best kernel: AVX2 where avx2_available(), else the baseline's.
void dense_layer(const DenseLayer& layer);
void dense_layer_baseline(const DenseLayer& layer);
/// Only where avx2_available().
void dense_layer_avx2(const DenseLayer& layer);

/// x[0..n) as apply_activation (mlp.hpp) leaves an element that falls in Eigen's packet part of a
/// baseline-build vector (an aligned buffer's first 4 * floor(size / 4) elements); the scalar tail of
/// such a vector takes Eigen's scalar functions instead (the C library's expf for the sigmoid) and is
/// not these kernels' business. With the CPU's best kernel (AVX2 for sigmoid and tanh where
/// avx2_available()).
void activate_packets(Activation a, float* x, std::size_t n);
void activate_packets_baseline(Activation a, float* x, std::size_t n);
/// Sigmoid and tanh by AVX2, the others as the baseline. Only where avx2_available().
void activate_packets_avx2(Activation a, float* x, std::size_t n);

/// True where this build has the AVX2 kernels (x86-64), the CPU and OS run AVX2 and
/// ANV1_LANE_KERNELS is not "baseline".
bool avx2_available();

}  // namespace anv1::detail
