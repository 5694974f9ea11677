#pragma once
/// \file Evaluating LocNet on a labelled folder (the `anv1 dataset` layout: PNGs + labels.csv):
/// accuracy, per-class accuracy and the confusion matrix as text (anv1::plot::ConfusionChart draws it).

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "anv1/core/cell.hpp"
#include "anv1/core/image.hpp"
#include "anv1/locnet/locnet.hpp"

namespace anv1::locnet {

/// A labels.csv that cannot be used.
struct LabelsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One labelled image of a folder.
struct LabeledImage {
  std::filesystem::path file;  ///< resolved against the folder
  Cell label = Cell::None;
};

/// Reads DIR/labels.csv: a header row naming at least the columns `file` and a class id (`class_id`,
/// `class`, `id` or `label`), or no header and the columns file, class id, ... A `class_name` column,
/// when present, must agree with the id. Throws LabelsError naming the file and line on a missing
/// file, a bad row or an id outside 0..9.
std::vector<LabeledImage> read_labels(const std::filesystem::path& dir);

/// Results of an evaluation. Rows of `confusion` are the true class, columns the predicted class.
struct ClassificationReport {
  long total = 0;
  long correct = 0;
  double accuracy = 0;                                     ///< correct / total
  std::array<long, kNumCells> support{};                   ///< images per true class
  std::array<double, kNumCells> per_class_accuracy{};      ///< recall per class; -1 where support is 0
  std::array<std::array<long, kNumCells>, kNumCells> confusion{};
};

/// Classifies every image (in batches of `batch`, >= 1) and tallies the results. `progress(done)`
/// (optional) is called after each batch with the number of images classified so far.
ClassificationReport evaluate(LocNet& net, const std::vector<LabeledImage>& items, int batch = 64,
                    const std::function<void(long)>& progress = {});

/// Tallies predictions against labels (the same length, else std::invalid_argument).
ClassificationReport tally(const std::vector<Cell>& labels, const std::vector<Cell>& predicted);

/// The confusion matrix as an aligned text table with class names (rows true, columns predicted),
/// followed by per-class accuracy.
std::string confusion_text(const ClassificationReport& e);

}  // namespace anv1::locnet
