// `anv1 locnet classify | eval`: LocNet (ONNX through OpenCV DNN) on image files or a labelled folder.
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anv1/core/validate.hpp"
#include "anv1/imageio.hpp"
#include "anv1/locnet/eval.hpp"
#include "anv1/locnet/locnet.hpp"
#include "anv1/plot.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "models.hpp"

namespace anv1::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct LocnetCommon {
  std::string model;  ///< the model card; empty = the shipped models/locnet.json
  int threads = 1;
  bool json_out = false;
  int batch = 64;
};

struct ClassifyOptions {
  LocnetCommon common;
  std::vector<std::string> images;
};

struct EvalOptions {
  LocnetCommon common;
  std::string dir;
  std::string png;  ///< confusion matrix image; empty = DIR/locnet_confusion.png
};

// Most images per forward pass: bounds the batch's memory (4096 x 3 x 64 x 64 floats is 200 MB).
constexpr int kMaxBatch = 4096;

// Library field -> flag.
const FlagNames kLocnetFlags = {{"LocNetConfig.threads", "--threads"}};

// The model's settings, validated (LocNetConfig.threads, and --batch, which only the command takes),
// before any image is read; the card is looked for by open_model.
locnet::LocNetConfig model_config(const LocnetCommon& c) {
  require_in("--batch", c.batch, 1, kMaxBatch);
  locnet::LocNetConfig cfg;
  cfg.card = c.model.empty() ? default_model_file("locnet.json") : fs::path(c.model);
  cfg.threads = resolve_threads(c.threads);
  cfg.validate();
  return cfg;
}

locnet::LocNet open_model(const locnet::LocNetConfig& cfg) {
  if (!fs::is_regular_file(cfg.card))
    throw UsageError("model card '" + cfg.card.string() + "' not found (use --model CARD)");
  return locnet::LocNet(cfg);
}

json probs_json(const locnet::Prediction& p) {
  json j = json::object();
  for (int k = 0; k < kNumCells; ++k) j[kCellNames[static_cast<std::size_t>(k)]] = p.probs[static_cast<std::size_t>(k)];
  return j;
}

json model_json(const locnet::LocNet& net) {
  return {{"card", net.config().card.string()}, {"onnx", net.card().model_path.string()}, {"sha256", net.card().sha256}};
}

void add_common(CLI::App& app, LocnetCommon& c) {
  // --help states what model_config requires of each value.
  const std::string threads = requirement_of(kLocnetFlags, "--threads", [] {
    LocnetCommon bad;
    bad.threads = std::numeric_limits<int>::max();
    (void)model_config(bad);
  });
  const std::string batch = requirement_of(kLocnetFlags, "--batch", [] {
    LocnetCommon bad;
    bad.batch = std::numeric_limits<int>::max();
    (void)model_config(bad);
  });
  app.add_option("--model", c.model, "Model card (locnet.json; its .onnx lies beside it). Default: the shipped model");
  app.add_option("--threads", c.threads, with_requirement("OpenCV threads (0 = all cores)", threads))->capture_default_str();
  app.add_option("--batch", c.batch, with_requirement("Images per forward pass", batch))->capture_default_str();
  app.add_flag("--json", c.json_out, "Print one JSON object instead of text");
}

void run_locnet_classify(const ClassifyOptions& o) {
  const locnet::LocNetConfig cfg = model_config(o.common);
  // Read every input first: a bad image stops the run before anything is printed.
  std::vector<Image> images;
  images.reserve(o.images.size());
  for (const auto& f : o.images) {
    try {
      images.push_back(read_image(f));
    } catch (const ImageError& e) {
      throw UsageError(e.what());
    }
  }
  locnet::LocNet net = open_model(cfg);
  std::vector<locnet::Prediction> preds;
  for (std::size_t i = 0; i < images.size(); i += static_cast<std::size_t>(o.common.batch)) {
    std::vector<Image> chunk(images.begin() + static_cast<std::ptrdiff_t>(i),
                             images.begin() + static_cast<std::ptrdiff_t>(std::min(images.size(), i + static_cast<std::size_t>(o.common.batch))));
    for (auto& p : net.classify(chunk)) preds.push_back(p);
  }
  if (o.common.json_out) {
    json results = json::array();
    for (std::size_t i = 0; i < preds.size(); ++i)
      results.push_back({{"file", o.images[i]},
                         {"width", images[i].width},
                         {"height", images[i].height},
                         {"channels", images[i].channels},
                         {"class_id", static_cast<int>(preds[i].cell)},
                         {"class", cell_name(static_cast<int>(preds[i].cell))},
                         {"confidence", preds[i].confidence},
                         {"probs", probs_json(preds[i])}});
    json j = {{"model", model_json(net)}, {"results", results}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  for (std::size_t i = 0; i < preds.size(); ++i)
    std::printf("%s\t%s\t%.4f\n", o.images[i].c_str(), cell_name(static_cast<int>(preds[i].cell)).c_str(),
                preds[i].confidence);
}

// The confusion matrix as plot draws it: true classes by name, predicted ones by short name, recall.
plot::ConfusionChart confusion_chart(const locnet::ClassificationReport& e) {
  plot::ConfusionChart c;
  char title[96];
  std::snprintf(title, sizeof title, "LocNet confusion  accuracy %.2f%%  (%ld images)", 100.0 * e.accuracy, e.total);
  c.title = title;
  for (int t = 0; t < kNumCells; ++t) {
    c.row_labels.push_back(kCellNames[static_cast<std::size_t>(t)]);
    c.col_labels.push_back(kCellShortNames[static_cast<std::size_t>(t)]);
    c.counts.emplace_back(e.confusion[static_cast<std::size_t>(t)].begin(), e.confusion[static_cast<std::size_t>(t)].end());
    c.row_values.push_back(e.per_class_accuracy[static_cast<std::size_t>(t)]);
  }
  return c;
}

void run_locnet_eval(const EvalOptions& o) {
  const locnet::LocNetConfig cfg = model_config(o.common);
  std::vector<locnet::LabeledImage> items;
  try {
    items = locnet::read_labels(o.dir);
  } catch (const locnet::LabelsError& e) {
    throw UsageError(e.what());
  }
  if (items.empty()) throw UsageError("'" + o.dir + "/labels.csv' lists no images");
  for (const auto& it : items)
    if (!fs::is_regular_file(it.file)) throw UsageError("'" + it.file.string() + "' (listed in labels.csv) not found");
  fs::path png = o.png.empty() ? fs::path(o.dir) / "locnet_confusion.png" : fs::path(o.png);
  // Before the evaluation, so that a path it cannot write costs nothing and the accuracy is never lost.
  check_new_file(png, "--png", ".png");

  locnet::LocNet net = open_model(cfg);
  Progress bar("locnet eval", static_cast<long>(items.size()));
  locnet::ClassificationReport e;
  try {
    e = locnet::evaluate(net, items, o.common.batch, [&bar](long done) { bar.update(done); });
  } catch (const ImageError& err) {
    throw UsageError(err.what());  // an image the user's labels.csv lists: bad input, as in classify
  }
  bar.finish();
  plot::save(confusion_chart(e), png.string());

  if (o.common.json_out) {
    json per = json::object(), support = json::object();
    for (int k = 0; k < kNumCells; ++k) {
      double a = e.per_class_accuracy[static_cast<std::size_t>(k)];
      per[kCellNames[static_cast<std::size_t>(k)]] = a < 0 ? json(nullptr) : json(a);
      support[kCellNames[static_cast<std::size_t>(k)]] = e.support[static_cast<std::size_t>(k)];
    }
    json j = {{"accuracy", e.accuracy},
              {"correct", e.correct},
              {"total", e.total},
              {"per_class_accuracy", per},
              {"support", support},
              {"classes", kCellNames},
              {"confusion", e.confusion},
              {"confusion_rows", "true class"},
              {"confusion_png", png.string()},
              {"dir", o.dir},
              {"model", model_json(net)}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%s", locnet::confusion_text(e).c_str());
  std::printf("confusion matrix image: %s\n", png.string().c_str());
}

}  // namespace

void setup_locnet(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "locnet",
      "LocNet: in which cell of the 3x3 grid (0 top-left .. 8 bottom-right) or nowhere (9) the object lies. "
      "Runs the ONNX model (default: the shipped models/locnet.json) through OpenCV DNN.");
  app->require_subcommand(1);

  auto c = std::make_shared<ClassifyOptions>();
  CLI::App* cl = app->add_subcommand(
      "classify",
      "Classify image files (any size: resized with area averaging; gray and RGBA converted to RGB). Text: "
      "file, class, confidence per line; --json: class and the 10 probabilities per image.");
  cl->add_option("images", c->images, "Image files")->required()->check(CLI::ExistingFile);
  add_common(*cl, c->common);
  cl->callback([c]() { naming_flags(kLocnetFlags, [&] { run_locnet_classify(*c); }); });

  auto e = std::make_shared<EvalOptions>();
  CLI::App* ev = app->add_subcommand(
      "eval",
      "Evaluate on a labelled folder (PNGs + labels.csv, as `anv1 dataset` writes): accuracy, per-class "
      "accuracy and the confusion matrix (rows true, columns predicted) as text and as a PNG.");
  ev->add_option("dir", e->dir, "Folder with labels.csv")->required()->check(CLI::ExistingDirectory);
  ev->add_option("--png", e->png, "Confusion matrix image to write, a new .png file (default: DIR/locnet_confusion.png)");
  add_common(*ev, e->common);
  ev->callback([e]() { naming_flags(kLocnetFlags, [&] { run_locnet_eval(*e); }); });
}

}  // namespace anv1::cli
