#pragma once
/// \file LocNet: the CNN that says in which cell of the 3x3 grid (or nowhere) an object lies.
/// An ONNX model run through OpenCV's DNN module (backend OpenCV, target CPU). OpenCV types stay in
/// src/locnet (pimpl); callers see anv1::Image in and probabilities out.
///
/// Threading: a LocNet is NOT safe to call from two threads at once (cv::dnn::Net keeps its blobs
/// inside). Give every worker thread its own instance; clone() makes one cheaply from the model
/// bytes already read and verified. OpenCV's thread count is process-wide (cv::setNumThreads): the
/// config's `threads` sets it when the instance is built; keep 1 when the caller parallelises itself.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/core/cell.hpp"
#include "anv1/core/image.hpp"

namespace anv1::locnet {

/// The model or its card cannot be used: missing, truncated, not ONNX, sha256 mismatch, input or
/// output of the wrong shape, a card field missing or out of range.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The card itself is wrong: not JSON, nested too deep, a field missing, of the wrong type or out of
/// range (the user's file: the CLI exits 2 for it, as for any bad input).
struct ModelCardError : ModelError {
  using ModelError::ModelError;
};

/// Images LocNet cannot use are anv1::ImageError (core/image.hpp).
using anv1::ImageError;

/// The model card (models/locnet.json): what the network expects and how it was made.
struct ModelCard {
  std::filesystem::path model_path;      ///< the .onnx, resolved against the card's folder
  std::string sha256;                    ///< lower-case hex of the .onnx bytes
  std::array<std::string, kNumCells> classes;  ///< must equal kCellNames, in that order
  std::string input_name = "image";      ///< ONNX input blob
  std::string output_name = "probs";     ///< ONNX output blob: (batch x 10) softmax probabilities
  int width = 64;                        ///< network input width, pixels
  int height = 64;                       ///< network input height, pixels
  std::string channel_order = "RGB";     ///< only "RGB" is produced by the training script
  float scale = 1.0f / 255.0f;           ///< pixel -> [0, 1]
  std::array<float, 3> mean{};           ///< per channel, after scale
  std::array<float, 3> std{1.f, 1.f, 1.f};  ///< per channel, after scale
  double train_accuracy = 0;             ///< recorded by the training script
  double val_accuracy = 0;               ///< recorded by the training script
  double test_accuracy = -1;             ///< fresh-seed test set; -1 when none was recorded
  long dataset_count = 0;                ///< images rendered for training + validation
  std::int64_t dataset_seed = -1;        ///< their `anv1 dataset` seed (-1: a folder was used)
  std::int64_t test_seed = -1;           ///< the fresh test set's seed (-1: none)
};

/// Reads and validates a card; throws ModelError when the file cannot be read, ModelCardError naming the
/// file and the field when it is not a valid card.
ModelCard read_card(const std::filesystem::path& card_path);
/// Validates a card's text (`card_path` names it in errors and anchors a relative "model"); throws
/// ModelCardError. Nothing is read from disk.
ModelCard parse_card(const std::string& text, const std::filesystem::path& card_path);

/// Lower-case hex SHA-256 of a byte string (FIPS 180-4).
std::string sha256_hex(const void* data, std::size_t size);

/// Settings of a LocNet; validated by the constructor.
struct LocNetConfig {
  std::filesystem::path card;  ///< models/locnet.json (the .onnx is named inside it); required
  /// OpenCV threads, [0, 256]: > 0 calls cv::setNumThreads(threads) (process-wide), 0 leaves
  /// OpenCV's current setting. 1 suits callers that run one LocNet per worker thread.
  int threads = 1;
  bool verify_sha256 = true;   ///< refuse a model whose sha256 differs from the card's
  /// Throws ConfigError naming the field (LocNetConfig.<field>) and its range.
  void validate() const;
};

/// One classification.
struct Prediction {
  std::array<float, kNumCells> probs{};  ///< softmax probabilities in anv1::Cell order, sum 1
  Cell cell = Cell::None;                ///< argmax of probs
  float confidence = 0;                  ///< probs[cell]
};

/// LocNet over cv::dnn. Preprocessing is the training script's: RGB, (pixel/255 - mean) / std,
/// NCHW float32. Conversions for other inputs (documented, tested): 1-channel gray is replicated to
/// RGB, RGBA drops alpha, and an image of another size is resized to width x height with INTER_AREA
/// on the 8-bit RGB pixels (area averaging; an exact 2x downscale averages 2x2 blocks).
class LocNet {
 public:
  /// Reads the card and the model, verifies the sha256, loads the net and runs one dry forward to
  /// check the input and output shapes. Throws std::invalid_argument for a bad config field and
  /// ModelError for anything wrong with the files.
  explicit LocNet(const LocNetConfig& config);
  ~LocNet();
  LocNet(LocNet&&) noexcept;
  LocNet& operator=(LocNet&&) noexcept;
  LocNet(const LocNet&) = delete;
  LocNet& operator=(const LocNet&) = delete;

  /// A new instance over the same verified model bytes (no file access): one per worker thread.
  LocNet clone() const;

  /// Classifies one image (RGB, gray or RGBA, any size). Throws ImageError for an inconsistent Image.
  Prediction classify(const Image& image);
  /// Classifies a batch in one forward pass; results in input order. Empty in, empty out.
  std::vector<Prediction> classify(const std::vector<Image>& images);

  /// The network input for `image`: 3 x height x width floats (CHW), exactly as classify() feeds it.
  std::vector<float> preprocess(const Image& image) const;
  /// Runs the net on already preprocessed input, `batch` x 3 x height x width floats (NCHW).
  /// Returns batch x 10 probabilities, row-major. Throws std::invalid_argument on a size mismatch.
  std::vector<float> forward(const std::vector<float>& nchw, int batch);

  /// The card the model was loaded with.
  const ModelCard& card() const;
  /// The validated config.
  const LocNetConfig& config() const;

 private:
  struct Impl;
  explicit LocNet(std::unique_ptr<Impl> impl);
  std::vector<Prediction> classify(const Image* images, int n);  // n >= 1 contiguous images
  std::unique_ptr<Impl> impl_;
};

}  // namespace anv1::locnet
