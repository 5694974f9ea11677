// `anv1 locnet classify | eval`: LocNet (ONNX through OpenCV DNN) on image files or a labelled folder.
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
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
#include "option_table.hpp"

namespace anv1::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct LocnetCommon {
  std::string model;  ///< the model card; empty = the shipped models/locnet.json
  int threads = 1;
  bool json_out = false;  ///< --json: the old switch to JSON, kept hidden for one release (the result is JSON)
  bool quiet = false;
  int batch = 64;
  std::set<std::string> given;
};

struct ClassifyOptions : LocnetCommon {
  std::vector<std::string> images;
};

struct EvalOptions : LocnetCommon {
  std::string dir;
  std::string png;  ///< confusion matrix image; empty = DIR/locnet_confusion.png
};

// Most images per forward pass: bounds the batch's memory (4096 x 3 x 64 x 64 floats is 200 MB).
constexpr int kMaxBatch = 4096;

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

// The options both subcommands have, after their own.
template <class O>
std::vector<OptionSpec<O>> common_specs() {
  return {option<O>("--model", "", &LocnetCommon::model,
                    "Model card (locnet.json; its .onnx lies beside it). Default: the shipped model"),
          option<O>("--threads", "", &LocnetCommon::threads, "OpenCV threads (0 = all cores)")
              .field("LocNetConfig.threads")
              .probe([](O& o) { o.threads = std::numeric_limits<int>::max(); }),
          option<O>("--batch", "", &LocnetCommon::batch, "Images per forward pass")
              .probe([](O& o) { o.batch = std::numeric_limits<int>::max(); }),
          option<O>("--json", "", &LocnetCommon::json_out, "").hide(), quiet_option<O>(&LocnetCommon::quiet)};
}

template <class O>
std::vector<OptionSpec<O>> with_common(std::vector<OptionSpec<O>> own) {
  for (OptionSpec<O>& s : common_specs<O>()) own.push_back(std::move(s));
  return own;
}

void run_locnet_classify(const ClassifyOptions& o) {
  const locnet::LocNetConfig cfg = model_config(o);
  locnet::LocNet net = open_model(cfg);
  // One batch of decoded images at a time (400 1080p photos would be 3 GB at once); a bad image stops
  // the run before anything is printed, since the results are printed together at the end.
  struct Seen {
    int width, height, channels;
  };
  std::vector<Seen> seen;
  std::vector<locnet::Prediction> preds;
  std::vector<Image> chunk;
  for (std::size_t i = 0; i < o.images.size(); i += static_cast<std::size_t>(o.batch)) {
    chunk.clear();
    for (std::size_t k = i; k < std::min(o.images.size(), i + static_cast<std::size_t>(o.batch)); ++k) {
      try {
        chunk.push_back(read_image(o.images[k]));
      } catch (const ImageError& e) {
        throw UsageError(e.what());
      }
      seen.push_back({chunk.back().width, chunk.back().height, chunk.back().channels});
    }
    for (auto& p : net.classify(chunk)) preds.push_back(p);
  }
  {
    json results = json::array();
    for (std::size_t i = 0; i < preds.size(); ++i)
      results.push_back({{"file", o.images[i]},
                         {"width", seen[i].width},
                         {"height", seen[i].height},
                         {"channels", seen[i].channels},
                         {"class_id", static_cast<int>(preds[i].cell)},
                         {"class", cell_name(static_cast<int>(preds[i].cell))},
                         {"confidence", preds[i].confidence},
                         {"probs", probs_json(preds[i])}});
    print_result(o.quiet, {{"model", model_json(net)}, {"results", results}});
  }
  for (std::size_t i = 0; i < preds.size(); ++i)
    std::fprintf(stderr, "%s\t%s\t%.4f\n", o.images[i].c_str(), cell_name(static_cast<int>(preds[i].cell)).c_str(),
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
  const locnet::LocNetConfig cfg = model_config(o);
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
    e = locnet::evaluate(net, items, o.batch, [&bar](long done) { bar.update(done); });
  } catch (const ImageError& err) {
    throw UsageError(err.what());  // an image the user's labels.csv lists: bad input, as in classify
  }
  bar.finish();
  plot::save(confusion_chart(e), png.string());

  {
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
    print_result(o.quiet, j);
  }
  std::fprintf(stderr, "%sconfusion matrix image: %s\n", locnet::confusion_text(e).c_str(), png.string().c_str());
}


const OptionTable<ClassifyOptions>& classify_table() {
  using O = ClassifyOptions;
  static const OptionTable<O> table(
      with_common<O>({option<O>("images", "", &O::images, "Image files").require()}),
      [](const O& o) { (void)model_config(o); });
  return table;
}

const OptionTable<EvalOptions>& eval_table() {
  using O = EvalOptions;
  static const OptionTable<O> table(
      with_common<O>(
          {option<O>("dir", "", &O::dir, "Folder with labels.csv").require(),
           option<O>("--png", "", &O::png,
                     "Confusion matrix image to write, a new .png file (default: DIR/locnet_confusion.png)")}),
      [](const O& o) { (void)model_config(o); });
  return table;
}

}  // namespace

void setup_locnet(CLI::App& root) {
  CLI::App* app = root.add_subcommand(
      "locnet",
      "LocNet: in which cell of the 3x3 grid (0 top-left .. 8 bottom-right) or nowhere (9) the object lies. "
      "Runs the ONNX model (default: the shipped models/locnet.json) through OpenCV DNN.");
  app->require_subcommand(1);
  add_table_command<ClassifyOptions>(
      *app, "classify",
      "Classify image files (any size: resized with area averaging; gray and RGBA converted to RGB). Prints "
      "one JSON line (class and the 10 probabilities per image); file, class and confidence per line on stderr.",
      classify_table(), run_locnet_classify)
      ->get_option("images")
      ->check(CLI::ExistingFile);
  add_table_command<EvalOptions>(
      *app, "eval",
      "Evaluate on a labelled folder (PNGs + labels.csv, as `anv1 dataset` writes): accuracy, per-class "
      "accuracy and the confusion matrix (rows true, columns predicted): one JSON line on stdout, the table "
      "on stderr, the matrix as a PNG.",
      eval_table(), run_locnet_eval)
      ->get_option("dir")
      ->check(CLI::ExistingDirectory);
}

}  // namespace anv1::cli
