#pragma once
/// \file The LocNet the head commands (center, track, lifelong) give their workers: loaded once from
/// --model (or the shipped card), cloned per worker, since one LocNet serves one thread at a time.

#include <array>
#include <functional>
#include <memory>
#include <string>

#include "anv1/core/cell.hpp"
#include "anv1/core/image.hpp"
#include "anv1/tasks/center_task.hpp"

namespace anv1::locnet {
class LocNet;
}

namespace anv1::cli {

/// A worker's perception: camera frame -> LocNet's 10 probabilities.
using Classifier = std::function<std::array<float, kNumCells>(const Image&)>;

/// The model all workers clone; empty for oracle perception.
struct WorkerLocNet {
  std::shared_ptr<locnet::LocNet> base;
  std::string card;  ///< the model card path ("" without a model)

  /// A classifier for one more worker, on its own clone; empty (no model) for oracle perception.
  Classifier classifier() const;
};

/// Loads the model for `perception` from the card `model_flag` names (UsageError when that file is
/// missing: bad input), or the shipped models/locnet.json when it is empty; single-threaded, since the
/// workers are the parallelism. Nothing for Perception::Oracle.
WorkerLocNet load_worker_locnet(Perception perception, const std::string& model_flag);

}  // namespace anv1::cli
