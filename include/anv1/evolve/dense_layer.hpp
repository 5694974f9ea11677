#pragma once
/// \file One dense layer of a lane-interleaved batch: where its parameters, inputs and outputs are.
/// Plain data for lane_kernels.hpp's kernels (and nothing else, so that the AVX2 kernels' file can
/// include it without anv1's inline functions).

#include <Eigen/Core>

namespace anv1::detail {

/// y_i = W x + b over n lanes, parameter p of lane k at params[p * stride + k]; W is column-major
/// (n_out x n_in). Rows hold lane k at [k]; every row pointer is aligned to 16 bytes.
struct DenseLayer {
  const float* params = nullptr;
  Eigen::Index stride = 0;   ///< floats per parameter row
  int n = 0;                 ///< lanes, a multiple of 8
  Eigen::Index weights = 0;  ///< parameter index of W(0, 0)
  Eigen::Index biases = 0;   ///< parameter index of b(0)
  int n_in = 0, n_out = 0;
  const float* const* x = nullptr;  ///< n_in input rows
  float* const* y = nullptr;        ///< n_out output rows
};

}  // namespace anv1::detail
