// LocNet over OpenCV's DNN module: card parsing, sha256 check, preprocessing, batched forward.
#include "anv1/locnet/locnet.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "anv1/core/files.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/imageio.hpp"

namespace anv1::locnet {
namespace {

using nlohmann::json;

[[noreturn]] void card_fail(const std::filesystem::path& path, const std::string& what) {
  throw ModelError("model card '" + path.string() + "': " + what);
}

const json& field(const json& j, const char* key, const std::filesystem::path& path, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) card_fail(path, "missing field '" + where + key + "'");
  return *it;
}

std::string get_string(const json& j, const char* key, const std::filesystem::path& path, const std::string& where) {
  const json& v = field(j, key, path, where);
  if (!v.is_string()) card_fail(path, "field '" + where + key + "' must be a string");
  return v.get<std::string>();
}

double get_number(const json& j, const char* key, const std::filesystem::path& path, const std::string& where) {
  const json& v = field(j, key, path, where);
  if (!v.is_number()) card_fail(path, "field '" + where + key + "' must be a number");
  return v.get<double>();
}

std::array<float, 3> get_triple(const json& j, const char* key, const std::filesystem::path& path) {
  const json& v = field(j, key, path, "input.");
  if (!v.is_array() || v.size() != 3 || !std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); }))
    card_fail(path, std::string("field 'input.") + key + "' must be an array of 3 numbers");
  return {v[0].get<float>(), v[1].get<float>(), v[2].get<float>()};
}

// A model card is a few hundred bytes of JSON.
constexpr std::uint64_t kMaxCardBytes = 1ULL << 20;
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

ModelCard read_card(const std::filesystem::path& card_path) {
  std::string text;
  try {
    text = read_file(card_path, kMaxCardBytes);
  } catch (const FileError& e) {
    throw ModelError("model card '" + card_path.string() + "' " + e.reason());
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    card_fail(card_path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) card_fail(card_path, "not a JSON object");
  ModelCard c;
  std::string model = get_string(j, "model", card_path, "");
  if (model.empty()) card_fail(card_path, "field 'model' is empty");
  c.model_path = std::filesystem::path(model).is_absolute() ? std::filesystem::path(model)
                                                             : card_path.parent_path() / model;
  c.sha256 = get_string(j, "sha256", card_path, "");
  if (c.sha256.size() != 64 ||
      !std::all_of(c.sha256.begin(), c.sha256.end(), [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)); }))
    card_fail(card_path, "field 'sha256' must be 64 hex digits");
  std::transform(c.sha256.begin(), c.sha256.end(), c.sha256.begin(), [](char ch) { return static_cast<char>(std::tolower(ch)); });

  const json& classes = field(j, "classes", card_path, "");
  if (!classes.is_array() || classes.size() != static_cast<std::size_t>(kNumCells))
    card_fail(card_path, "field 'classes' must list " + std::to_string(kNumCells) + " names");
  for (int i = 0; i < kNumCells; ++i) {
    const json& n = classes[static_cast<std::size_t>(i)];
    if (!n.is_string() || n.get<std::string>() != kCellNames[static_cast<std::size_t>(i)])
      card_fail(card_path, "classes[" + std::to_string(i) + "] must be '" + kCellNames[static_cast<std::size_t>(i)] +
                               "' (the anv1::Cell order), got " + n.dump());
    c.classes[static_cast<std::size_t>(i)] = n.get<std::string>();
  }

  const json& input = field(j, "input", card_path, "");
  if (!input.is_object()) card_fail(card_path, "field 'input' must be an object");
  c.input_name = get_string(input, "name", card_path, "input.");
  double w = get_number(input, "width", card_path, "input."), h = get_number(input, "height", card_path, "input.");
  if (w < 8 || w > 4096 || h < 8 || h > 4096 || w != std::floor(w) || h != std::floor(h))
    card_fail(card_path, "input.width and input.height must be integers in [8, 4096]");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  if (get_number(input, "channels", card_path, "input.") != 3) card_fail(card_path, "input.channels must be 3");
  c.channel_order = get_string(input, "channel_order", card_path, "input.");
  if (c.channel_order != "RGB") card_fail(card_path, "input.channel_order must be \"RGB\", got \"" + c.channel_order + "\"");
  if (get_string(input, "layout", card_path, "input.") != "NCHW") card_fail(card_path, "input.layout must be \"NCHW\"");
  c.scale = static_cast<float>(get_number(input, "scale", card_path, "input."));
  if (!(c.scale > 0)) card_fail(card_path, "input.scale must be > 0");
  c.mean = get_triple(input, "mean", card_path);
  c.std = get_triple(input, "std", card_path);
  for (float s : c.std)
    if (!(s > 0)) card_fail(card_path, "input.std entries must be > 0");

  const json& output = field(j, "output", card_path, "");
  if (!output.is_object()) card_fail(card_path, "field 'output' must be an object");
  c.output_name = get_string(output, "name", card_path, "output.");

  // Provenance: informative, so optional.
  if (auto m = j.find("metrics"); m != j.end() && m->is_object()) {
    c.train_accuracy = m->value("train_accuracy", 0.0);
    c.val_accuracy = m->value("val_accuracy", 0.0);
    if (auto t = m->find("fresh_test"); t != m->end() && t->is_object()) c.test_accuracy = t->value("accuracy", -1.0);
  }
  if (auto d = j.find("dataset"); d != j.end() && d->is_object()) {
    c.dataset_count = d->value("count", 0L);
    if (d->contains("seed") && (*d)["seed"].is_number_integer()) c.dataset_seed = (*d)["seed"].get<std::int64_t>();
    if (d->contains("test_seed") && (*d)["test_seed"].is_number_integer())
      c.test_seed = (*d)["test_seed"].get<std::int64_t>();
  }
  return c;
}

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
