// LocNet over OpenCV's DNN module: sha256 check, preprocessing, batched forward (the card: model_card.cpp).
#include "anv1/locnet/locnet.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "anv1/core/files.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/imageio.hpp"

namespace anv1::locnet {
namespace {

// Model files above this are refused before reading: the shipped LocNet is about 1 MB.
constexpr std::uint64_t kMaxModelBytes = 512ULL << 20;

std::vector<char> read_bytes(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = read_file(path, kMaxModelBytes);
  } catch (const FileError& e) {
    throw ModelError("model file '" + path.string() + "' " + e.reason());
  }
  if (bytes.empty()) throw ModelError("model file '" + path.string() + "' is empty");
  return std::vector<char>(bytes.begin(), bytes.end());
}

// cv::setNumThreads is process-wide and not meant to race with itself.
std::mutex& threads_mutex() {
  static std::mutex m;
  return m;
}

// OpenCV's model importers share state and have been seen to race when two threads import at once
// (opencv/opencv#15757, readNetFromCaffe); imports are rare (one per worker), so they take turns.
std::mutex& import_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace


struct LocNet::Impl {
  LocNetConfig config;
  ModelCard card;
  std::shared_ptr<const std::vector<char>> bytes;  // the verified .onnx, shared by clones
  cv::dnn::Net net;
  cv::Mat blob;  // reused input buffer (N x 3 x H x W)

  Impl(LocNetConfig cfg, ModelCard c, std::shared_ptr<const std::vector<char>> b)
      : config(std::move(cfg)), card(std::move(c)), bytes(std::move(b)) {
    const std::string where = "model '" + card.model_path.string() + "'";
    try {
      std::lock_guard<std::mutex> lock(import_mutex());
      net = cv::dnn::readNetFromONNX(bytes->data(), bytes->size());
    } catch (const cv::Exception& e) {
      throw ModelError(where + " is not a readable ONNX network: " + e.msg);
    }
    if (net.empty()) throw ModelError(where + " holds no layers");
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    // One dry forward: the input must take 1 x 3 x H x W and the output be 10 probabilities.
    cv::Mat out;
    try {
      const int sizes[4] = {1, 3, card.height, card.width};
      cv::Mat zero(4, sizes, CV_32F, cv::Scalar(0));
      net.setInput(zero, card.input_name);
      out = net.forward(card.output_name);
    } catch (const cv::Exception& e) {
      throw ModelError(where + " does not take a 1x3x" + std::to_string(card.height) + "x" +
                       std::to_string(card.width) + " input named '" + card.input_name + "' or has no output '" +
                       card.output_name + "': " + e.msg);
    }
    if (out.dims != 2 || out.size[0] != 1 || out.size[1] != kNumCells || out.type() != CV_32F)
      throw ModelError(where + " output '" + card.output_name + "' is not 1x" + std::to_string(kNumCells) + " float");
    const float* p = out.ptr<float>(0);
    float sum = 0;
    for (int i = 0; i < kNumCells; ++i) {
      if (!(p[i] >= 0 && p[i] <= 1)) throw ModelError(where + " output is not a probability vector");
      sum += p[i];
    }
    if (std::abs(sum - 1.0f) > 1e-3f) throw ModelError(where + " output does not sum to 1 (softmax missing?)");
  }

  // Writes the 3 x H x W network input of `image` at dst.
  void preprocess_into(const Image& image, float* dst) const {
    image.validate("LocNet input image");
    // The common case, an RGB frame of the network's size, is read in place; anything else is
    // converted and resized by imageio first.
    Image converted;
    const Image* rgb = &image;
    if (image.channels != 3) {
      converted = to_rgb(image);
      rgb = &converted;
    }
    if (rgb->width != card.width || rgb->height != card.height) {
      converted = resize_area(*rgb, card.width, card.height);
      rgb = &converted;
    }
    const std::size_t plane = static_cast<std::size_t>(card.width) * card.height;
    float mul[3], add[3];
    for (int c = 0; c < 3; ++c) {
      mul[c] = card.scale / card.std[static_cast<std::size_t>(c)];
      add[c] = -card.mean[static_cast<std::size_t>(c)] / card.std[static_cast<std::size_t>(c)];
    }
    for (int y = 0; y < card.height; ++y) {
      const std::uint8_t* row = rgb->pixel(0, y);
      for (int x = 0; x < card.width; ++x) {
        std::size_t o = static_cast<std::size_t>(y) * card.width + x;
        for (int c = 0; c < 3; ++c) dst[c * plane + o] = row[3 * x + c] * mul[c] + add[c];
      }
    }
  }

  // Forward of the current blob; returns the N x 10 output.
  cv::Mat run(int batch) {
    try {
      net.setInput(blob, card.input_name);
      cv::Mat out = net.forward(card.output_name);
      if (out.dims != 2 || out.size[0] != batch || out.size[1] != kNumCells)
        throw ModelError("model output has an unexpected shape for a batch of " + std::to_string(batch));
      return out;
    } catch (const cv::Exception& e) {
      throw ModelError("forward failed: " + e.msg);
    }
  }

  void make_blob(int batch) {
    const int sizes[4] = {batch, 3, card.height, card.width};
    blob.create(4, sizes, CV_32F);
  }
};

void LocNetConfig::validate() const {
  require(!card.empty(), "LocNetConfig.card", "a model card path", "an empty path");
  require_in("LocNetConfig.threads", threads, 0, 256);
}

LocNet::LocNet(const LocNetConfig& config) {
  config.validate();
  ModelCard card = read_card(config.card);
  auto bytes = std::make_shared<const std::vector<char>>(read_bytes(card.model_path));
  if (config.verify_sha256) {
    std::string got = sha256_hex(bytes->data(), bytes->size());
    if (got != card.sha256)
      throw ModelError("model '" + card.model_path.string() + "' has sha256 " + got + " but its card '" +
                       config.card.string() + "' says " + card.sha256 + " (a different or damaged file)");
  }
  if (config.threads > 0) {
    std::lock_guard<std::mutex> lock(threads_mutex());
    if (cv::getNumThreads() != config.threads) cv::setNumThreads(config.threads);
  }
  impl_ = std::make_unique<Impl>(config, std::move(card), std::move(bytes));
}

LocNet::LocNet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LocNet::~LocNet() = default;
LocNet::LocNet(LocNet&&) noexcept = default;
LocNet& LocNet::operator=(LocNet&&) noexcept = default;

LocNet LocNet::clone() const {
  return LocNet(std::make_unique<Impl>(impl_->config, impl_->card, impl_->bytes));
}

std::vector<float> LocNet::preprocess(const Image& image) const {
  std::vector<float> out(static_cast<std::size_t>(3) * impl_->card.width * impl_->card.height);
  impl_->preprocess_into(image, out.data());
  return out;
}

Prediction LocNet::classify(const Image& image) { return classify(&image, 1).front(); }

std::vector<Prediction> LocNet::classify(const std::vector<Image>& images) {
  if (images.empty()) return {};
  return classify(images.data(), static_cast<int>(images.size()));
}

std::vector<Prediction> LocNet::classify(const Image* images, int n) {
  impl_->make_blob(n);
  const std::size_t per = static_cast<std::size_t>(3) * impl_->card.width * impl_->card.height;
  float* base = impl_->blob.ptr<float>();
  for (int i = 0; i < n; ++i) {
    try {
      impl_->preprocess_into(images[i], base + per * i);
    } catch (const ImageError& e) {
      throw ImageError("image " + std::to_string(i) + ": " + e.what());
    }
  }
  cv::Mat out = impl_->run(n);
  std::vector<Prediction> result(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Prediction& p = result[static_cast<std::size_t>(i)];
    const float* row = out.ptr<float>(i);
    std::copy(row, row + kNumCells, p.probs.begin());
    int best = static_cast<int>(std::max_element(p.probs.begin(), p.probs.end()) - p.probs.begin());
    p.cell = static_cast<Cell>(best);
    p.confidence = p.probs[static_cast<std::size_t>(best)];
  }
  return result;
}

std::vector<float> LocNet::forward(const std::vector<float>& nchw, int batch) {
  const std::size_t per = static_cast<std::size_t>(3) * impl_->card.width * impl_->card.height;
  if (batch < 1 || nchw.size() != per * static_cast<std::size_t>(batch))
    throw std::invalid_argument("LocNet::forward: " + std::to_string(nchw.size()) + " floats for batch " +
                                std::to_string(batch) + ", expected batch x " + std::to_string(per));
  impl_->make_blob(batch);
  std::copy(nchw.begin(), nchw.end(), impl_->blob.ptr<float>());
  cv::Mat out = impl_->run(batch);
  std::vector<float> result(static_cast<std::size_t>(batch) * kNumCells);
  for (int i = 0; i < batch; ++i) std::copy(out.ptr<float>(i), out.ptr<float>(i) + kNumCells, result.begin() + i * kNumCells);
  return result;
}

const ModelCard& LocNet::card() const { return impl_->card; }
const LocNetConfig& LocNet::config() const { return impl_->config; }

}  // namespace anv1::locnet
