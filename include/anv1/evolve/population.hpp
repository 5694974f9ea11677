#pragma once
/// \file The population type shared by strategies and tasks.

#include <Eigen/Core>

namespace anv1 {

/// A population of flat genomes, (params x N): column i is individual i, contiguous in memory.
using Population = Eigen::MatrixXf;

/// One genome, (params).
using Genome = Eigen::VectorXf;

}  // namespace anv1
