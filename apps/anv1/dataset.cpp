// `anv1 dataset`: renders LocNet's labelled training images from the MuJoCo head world.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <nlohmann/json.hpp>
#include <string>

#include "anv1/env/head_dataset.hpp"
#include "anv1/env/head_world.hpp"
#include "cli.hpp"
#include "folder_lock.hpp"
#include "commands.hpp"
#include "option_table.hpp"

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
  double photo = 0.0;
  std::string images;
  std::string split = "train";
  bool quiet = false;
  std::set<std::string> given;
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
  c.photo_fraction = o.photo;
  c.images = o.images;
  c.split = parse_name("--split", o.split, parse_texture_split);
  // A flag the scene ignores would be a dataset other than the one asked for: refused, not dropped.
  if (o.given.count("--textured") && c.scene != DatasetScene::Mixed)
    throw UsageError("--textured sets the share of textured images of --scene mixed; --scene " + o.scene +
                     " has no share to set");
  if (o.given.count("--split") && c.scene == DatasetScene::Plain)
    throw UsageError("--split picks the textures of textured rooms; --scene plain has none");
  if (o.given.count("--photo") && c.scene != DatasetScene::Mixed)
    throw UsageError("--photo sets the share of photo scenes of --scene mixed; --scene " + o.scene +
                     " has no share to set");
  if (c.draws_photos() && c.images.empty())
    throw UsageError("--images FOLDER is required: --scene " + o.scene +
                     (c.scene == DatasetScene::Mixed ? " with --photo above 0" : "") + " draws photo scenes");
  if (!c.images.empty() && !c.draws_photos())
    throw UsageError("--images gives the photographs of photo scenes; --scene " + o.scene +
                     (c.scene == DatasetScene::Mixed ? " with --photo 0" : "") + " draws none");
  c.validate();
  return c;
}

// "checker, gradient, ...; box, cylinder": a split's room patterns, then its clutter shapes.
std::string split_contents(TextureSplit split) {
  std::string patterns, shapes;
  for (SurfaceTexture t : split_room_patterns(split))
    patterns += (patterns.empty() ? "" : ", ") + std::string(surface_texture_name(t));
  for (ClutterShape c : split_clutter_shapes(split))
    shapes += (shapes.empty() ? "" : ", ") + std::string(clutter_shape_name(c));
  return patterns + "; " + shapes;
}

void run_dataset(const DatasetOptions& o) {
  const DatasetConfig c = dataset_config(o);
  // The images, labels.csv, the contact sheet and dataset.json: none may replace a file of the user's.
  // The user's scene first: a malformed one is bad input (exit 2), refused before the folder is made.
  if (!c.mjcf_path.empty()) {
    try {
      (void)HeadModel::load("", c.mjcf_path);
    } catch (const MujocoError& e) {
      throw UsageError("--mjcf: " + std::string(e.what()));
    }
  }
  // The photographs next, loaded once for the run: one that does not decode is bad input, named
  // before anything is written.
  std::shared_ptr<const PhotoLibrary> photos;
  if (c.draws_photos()) {
    try {
      photos = PhotoLibrary::load(c.images);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--") + e.what());
    }
  }
  const auto lock = lock_new_folder(c.out, "--out");
  Progress bar("dataset", c.count);
  const DatasetSummary s = render_dataset(c, [&](long done) { bar.update(done); }, photos);
  bar.finish();
  nlohmann::json j;
  j["out"] = c.out;
  j["count"] = c.count;
  j["image_size"] = c.size;
  j["seed"] = c.seed;
  j["threads"] = c.threads;
  j["seconds"] = s.seconds;
  j["images_per_second"] = s.seconds > 0 ? static_cast<double>(c.count) / s.seconds : 0.0;
  j["scene"] = dataset_scene_name(c.scene);
  j["split"] = texture_split_name(c.split);
  j["textured"] = s.textured;
  j["photo"] = s.photo;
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
  print_result(o.quiet, j);
}

const OptionTable<DatasetOptions>& dataset_table() {
  using O = DatasetOptions;
  static const OptionTable<O> table(
      {option<O>("--out", "", &O::out, "Output folder: new or empty (nothing in it is overwritten)")
           .field("DatasetConfig.out")
           .require(),
       option<O>("--count", "", &O::count, "Number of images").field("DatasetConfig.count"),
       option<O>("--image-size", "", &O::size, "Image side in pixels (square)").field("DatasetConfig.size").alias("--size"),
       option<O>("--seed", "", &O::seed, "Random seed; the same seed gives the same images"),
       threads_option<O>(&O::threads).field("DatasetConfig.threads").probe([](O& x) {
         x.threads = std::numeric_limits<int>::max();
       }),
       option<O>("--margin", "", &O::margin,
                 "Border rule: re-draw a pose whose projected centre is within this fraction of the image of a cell "
                 "border or edge")
           .field("DatasetConfig.margin"),
       option<O>("--pairs", "", &O::pairs,
                 "Probability that images 2k and 2k+1 are an adversarial pair (same object and backdrop, other cell)")
           .field("DatasetConfig.pair_fraction"),
       option<O>("--absent", "", &O::absent, "Share of class-9 images with no object at all (else: object out of view)")
           .field("DatasetConfig.absent_fraction"),
       option<O>("--sheet", "", &O::sheet, "Images on contact_sheet.png (0 = none)").field("DatasetConfig.sheet_tiles"),
       option<O>("--scene", "", &O::scene,
                 "Rooms: plain (one-colour walls, as the paper), textured (patterned walls, table and floor, "
                 "coloured light, clutter, camera faults), photo (a textured room with real photographs from "
                 "--images on its surfaces and the object) or mixed (each image or pair one of these, see "
                 "--textured and --photo)"),
       option<O>("--textured", "", &O::textured, "With --scene mixed: the share of textured images")
           .field("DatasetConfig.textured_fraction"),
       option<O>("--photo", "", &O::photo,
                 "With --scene mixed: the share of photo scenes (the rest, after --textured, are plain)")
           .field("DatasetConfig.photo_fraction"),
       option<O>("--images", "", &O::images,
                 "Folder of photographs (.png, .jpg; searched recursively) for photo scenes; "
                 "tools/locnet/setup_images.sh makes a training and a held-out one")
           .field("DatasetConfig.images"),
       option<O>("--split", "", &O::split,
                 "Texture families and clutter shapes of textured images: train (" +
                     split_contents(TextureSplit::Train) + ") or test (held out: " +
                     split_contents(TextureSplit::Test) + ")"),
       option<O>("--mjcf", "", &O::mjcf, "MJCF scene to use instead of the built-in one").field("DatasetConfig.mjcf_path"),
       quiet_option<O>(&O::quiet)},
      [](const O& o) {
        O probe = o;
        if (probe.out.empty()) probe.out = "probe";  // --help probes the other values
        (void)dataset_config(probe);
      });
  return table;
}

}  // namespace

void setup_dataset(CLI::App& root) {
  CLI::App* app = add_table_command<DatasetOptions>(
      root, "dataset",
      "Render LocNet training images from the simulated NAO head: PNGs + labels.csv (file, class id, "
      "class name, projected centre u v, ...), a contact sheet and dataset.json. Classes 0..8 = 3x3 cell of "
      "the object's projected centre (row-major from top-left), 9 = none. Poses whose centre lies within "
      "--margin of a cell border are re-drawn, never labelled. Prints a JSON summary with the class balance.",
      dataset_table(), run_dataset);
  app->get_option("--mjcf")->check(CLI::ExistingFile);
}

}  // namespace anv1::cli
