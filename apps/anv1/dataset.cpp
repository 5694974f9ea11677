// `anv1 dataset`: renders LocNet's labelled training images from the MuJoCo head world.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "anv1/env/head_dataset.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace anv1::cli {

namespace {

struct DatasetOptions {
  std::string out;
  long count = 1500;
  int size = 64;
  std::uint64_t seed = 1;
  int threads = 0;
  double margin = 0.03;
  double pairs = 0.5;
  double absent = 0.25;
  int sheet = 40;
  std::string mjcf;
  std::string scene = "mixed";
  double textured = 0.5;
  std::string split = "train";
};

// Library field -> flag.
const FlagNames kDatasetFlags = {
    {"DatasetConfig.out", "--out"},
    {"DatasetConfig.count", "--count"},
    {"DatasetConfig.size", "--size"},
    {"DatasetConfig.threads", "--threads"},
    {"DatasetConfig.margin", "--margin"},
    {"DatasetConfig.pair_fraction", "--pairs"},
    {"DatasetConfig.absent_fraction", "--absent"},
    {"DatasetConfig.sheet_tiles", "--sheet"},
    {"DatasetConfig.mjcf_path", "--mjcf"},
    {"DatasetConfig.textured_fraction", "--textured"},
};

// A name flag's value through the library's parser: an unknown name is bad usage (exit 2).
template <class Parse>
auto parse_name(const std::string& flag, const std::string& value, Parse parse) {
  try {
    return parse(value);
  } catch (const std::invalid_argument& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

// The generator's settings, validated (bad values exit 2 before anything is written).
DatasetConfig dataset_config(const DatasetOptions& o) {
  DatasetConfig c;
  c.out = o.out;
  c.count = o.count;
  c.size = o.size;
  c.seed = o.seed;
  c.threads = resolve_threads(o.threads);
  c.margin = o.margin;
  c.pair_fraction = o.pairs;
  c.absent_fraction = o.absent;
  c.sheet_tiles = o.sheet;
  c.mjcf_path = o.mjcf;
  c.scene = parse_name("--scene", o.scene, parse_dataset_scene);
  c.textured_fraction = o.textured;
  c.split = parse_name("--split", o.split, parse_texture_split);
  c.validate();
  return c;
}

// `help` with what DatasetConfig requires of `flag` (set to a bad value by `spoil`).
// "checker, gradient, ...; box, cylinder": a split's room patterns, then its clutter shapes.
std::string split_contents(TextureSplit split) {
  std::string patterns, shapes;
  for (SurfaceTexture t : split_room_patterns(split))
    patterns += (patterns.empty() ? "" : ", ") + std::string(surface_texture_name(t));
  for (ClutterShape c : split_clutter_shapes(split))
    shapes += (shapes.empty() ? "" : ", ") + std::string(clutter_shape_name(c));
  return patterns + "; " + shapes;
}

std::string dataset_help(const std::string& flag, const std::string& help,
                         const std::function<void(DatasetOptions&)>& spoil) {
  return with_requirement(help, requirement_of(kDatasetFlags, flag, [&] {
                            DatasetOptions o;
                            o.out = "probe";
                            spoil(o);
                            (void)dataset_config(o);
                          }));
}

void run_dataset(const DatasetOptions& o) {
  const DatasetConfig c = dataset_config(o);
  // The images, labels.csv, the contact sheet and dataset.json: none may replace a file of the user's.
  check_new_folder(c.out, "--out");
  Progress bar("dataset", c.count);
  const DatasetSummary s = render_dataset(c, [&](long done) { bar.update(done); });
  bar.finish();
  nlohmann::json j;
  j["out"] = c.out;
  j["count"] = c.count;
  j["size"] = c.size;
  j["seed"] = c.seed;
  j["threads"] = c.threads;
  j["seconds"] = s.seconds;
  j["images_per_second"] = s.seconds > 0 ? static_cast<double>(c.count) / s.seconds : 0.0;
  j["scene"] = dataset_scene_name(c.scene);
  j["split"] = texture_split_name(c.split);
  j["textured"] = s.textured;
  j["pairs"] = s.pairs;
  j["redraws"] = s.redraws;
  nlohmann::json counts = nlohmann::json::object();
  long lo = c.count, hi = 0;
  for (int k = 0; k < kNumCells; ++k) {
    counts[kCellNames[static_cast<std::size_t>(k)]] = s.class_counts[static_cast<std::size_t>(k)];
    lo = std::min(lo, s.class_counts[static_cast<std::size_t>(k)]);
    hi = std::max(hi, s.class_counts[static_cast<std::size_t>(k)]);
  }
  j["class_counts"] = counts;
  j["class_balance_min_max"] = {lo, hi};
  std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

void setup_dataset(CLI::App& root) {
  auto opts = std::make_shared<DatasetOptions>();
  CLI::App* app = root.add_subcommand(
      "dataset",
      "Render LocNet training images from the simulated NAO head: PNGs + labels.csv (file, class id, "
      "class name, projected centre u v, ...), a contact sheet and dataset.json. Classes 0..8 = 3x3 cell of "
      "the object's projected centre (row-major from top-left), 9 = none. Poses whose centre lies within "
      "--margin of a cell border are re-drawn, never labelled. Prints a JSON summary with the class balance.");
  add_out(*app, opts->out, true, "Output folder: new or empty (nothing in it is overwritten)");
  constexpr long kBadLong = std::numeric_limits<long>::min();
  constexpr int kBadInt = std::numeric_limits<int>::min();
  const double bad = std::numeric_limits<double>::quiet_NaN();
  app->add_option("--count", opts->count, dataset_help("--count", "Number of images", [](auto& o) { o.count = kBadLong; }))
      ->capture_default_str();
  app->add_option("--size", opts->size,
                  dataset_help("--size", "Image side in pixels (square)", [](auto& o) { o.size = kBadInt; }))
      ->capture_default_str();
  add_seed(*app, opts->seed);
  add_threads(*app, opts->threads,
              requirement_of(kDatasetFlags, "--threads", [] {
                DatasetOptions o;
                o.out = "probe";
                o.threads = std::numeric_limits<int>::max();
                (void)dataset_config(o);
              }));
  app->add_option("--margin", opts->margin,
                  dataset_help("--margin",
                               "Border rule: re-draw a pose whose projected centre is within this fraction of the "
                               "image of a cell border or edge",
                               [bad](auto& o) { o.margin = bad; }))
      ->capture_default_str();
  app->add_option("--pairs", opts->pairs,
                  dataset_help("--pairs",
                               "Probability that images 2k and 2k+1 are an adversarial pair (same object and "
                               "backdrop, other cell)",
                               [bad](auto& o) { o.pairs = bad; }))
      ->capture_default_str();
  app->add_option("--absent", opts->absent,
                  dataset_help("--absent", "Share of class-9 images with no object at all (else: object out of view)",
                               [bad](auto& o) { o.absent = bad; }))
      ->capture_default_str();
  app->add_option("--sheet", opts->sheet,
                  dataset_help("--sheet", "Images on contact_sheet.png (0 = none)", [](auto& o) { o.sheet = kBadInt; }))
      ->capture_default_str();
  app->add_option("--scene", opts->scene,
                  "Rooms: plain (one-colour walls, as the paper), textured (patterned walls, table and floor, "
                  "coloured light, clutter, camera faults) or mixed (each image or pair either, see --textured)")
      ->capture_default_str();
  app->add_option("--textured", opts->textured,
                  dataset_help("--textured", "With --scene mixed: the share of textured images",
                               [bad](auto& o) { o.textured = bad; }))
      ->capture_default_str();
  app->add_option("--split", opts->split,
                  "Texture families and clutter shapes of textured images: train (" +
                      split_contents(TextureSplit::Train) + ") or test (held out: " + split_contents(TextureSplit::Test) +
                      ")")
      ->capture_default_str();
  app->add_option("--mjcf", opts->mjcf, "MJCF scene to use instead of the built-in one")->check(CLI::ExistingFile);
  app->callback([opts]() { naming_flags(kDatasetFlags, [&] { run_dataset(*opts); }); });
}

}  // namespace anv1::cli
