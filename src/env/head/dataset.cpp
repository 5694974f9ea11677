#include "anv1/env/head_dataset.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "anv1/core/files.hpp"
#include "anv1/core/nao_spec.hpp"
#include "anv1/core/rng.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/imageio.hpp"
#include "anv1/core/angles.hpp"

namespace anv1 {

namespace {


// Plain, muted colours for walls and tables: any hue, low to moderate saturation.
std::array<double, 3> muted_colour(Rng& rng, double vlo, double vhi) {
  const double base = rng.uniform(vlo, vhi), sat = rng.uniform(0.0, 0.35);
  std::array<double, 3> c{};
  const double hue = rng.uniform(0.0, 2.0 * kPi);
  for (int k = 0; k < 3; ++k)
    c[static_cast<std::size_t>(k)] = std::clamp(base * (1.0 + sat * std::cos(hue + 2.0 * kPi * k / 3.0)), 0.0, 1.0);
  return c;
}

double colour_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (a[static_cast<std::size_t>(k)] - b[static_cast<std::size_t>(k)]) *
                                   (a[static_cast<std::size_t>(k)] - b[static_cast<std::size_t>(k)]);
  return std::sqrt(s);
}

// The look shared by both images of a pair: object (shape, size, colour, texture) + scene.
struct Appearance {
  ObjectSpec object;
  SceneLook look;
};

Appearance draw_appearance(std::uint64_t seed) {
  Appearance a;
  a.object = random_object(derive_seed(seed, {1}));
  Rng rng(derive_seed(seed, {2}));
  // The backdrop must differ from the object's colour, or there would be nothing to locate.
  for (int tries = 0;; ++tries) {
    a.look.backdrop_rgb = muted_colour(rng, 0.25, 0.95);
    if (colour_distance(a.look.backdrop_rgb, a.object.rgb) >= 0.35 || tries > 50) break;
  }
  a.look.table_rgb = muted_colour(rng, 0.2, 0.8);
  a.look.light_intensity = rng.uniform(0.45, 1.0);
  a.look.ambient = rng.uniform(0.12, 0.4);
  a.look.light_azimuth = rng.uniform(-kPi, kPi);
  a.look.light_elevation = rng.uniform(0.5, 1.45);
  return a;
}

// Room patterns and free-standing clutter shapes of each texture split (see head_dataset.hpp).
constexpr std::array<SurfaceTexture, 9> kTrainPatterns = {
    SurfaceTexture::Checker, SurfaceTexture::Gradient, SurfaceTexture::Noise,  SurfaceTexture::Grid,
    SurfaceTexture::Wood,    SurfaceTexture::Bricks,   SurfaceTexture::Stripes, SurfaceTexture::Clouds,
    SurfaceTexture::Patches};
constexpr std::array<SurfaceTexture, 2> kTestPatterns = {SurfaceTexture::Cross, SurfaceTexture::Blobs};
constexpr std::array<ClutterShape, 2> kTrainClutter = {ClutterShape::Box, ClutterShape::Cylinder};
constexpr std::array<ClutterShape, 2> kTestClutter = {ClutterShape::Capsule, ClutterShape::Ellipsoid};

SurfaceTexture draw_pattern(Rng& rng, TextureSplit split) {
  if (split == TextureSplit::Train) return kTrainPatterns[static_cast<std::size_t>(rng.below(kTrainPatterns.size()))];
  return kTestPatterns[static_cast<std::size_t>(rng.below(kTestPatterns.size()))];
}

// A grey with a faint colour: HSV saturation <= 0.35 (the clutter rule), value in [vlo, vhi].
std::array<double, 3> desaturated(Rng& rng, double vlo, double vhi) {
  const double v = rng.uniform(vlo, vhi), s = rng.uniform(0.0, 0.35), hue = rng.uniform(0.0, 2.0 * kPi);
  std::array<double, 3> c{};
  // Channels between v(1 - s) and v: the spread of a saturation-s colour.
  for (int k = 0; k < 3; ++k)
    c[static_cast<std::size_t>(k)] = v * (1.0 - s * 0.5 * (1.0 + std::cos(hue + 2.0 * kPi * k / 3.0)));
  return c;
}

ClutterShape draw_clutter_shape(Rng& rng, TextureSplit split) {
  const auto& shapes = split == TextureSplit::Train ? kTrainClutter : kTestClutter;
  return shapes[static_cast<std::size_t>(rng.below(shapes.size()))];
}

// Clutter: free-standing things on the floor behind any object, or flat posters on a wall.
ClutterSpec draw_clutter(Rng& rng, TextureSplit split) {
  ClutterSpec c;
  c.rgb = desaturated(rng, 0.2, 0.95);
  if (rng.bernoulli(0.3)) {  // a poster: a thin board on one of the four walls (inner faces at 1.58 m)
    const double wall = static_cast<double>(rng.below(4)) * kPi / 2, along = rng.uniform(-1.3, 1.3);
    c.shape = ClutterShape::Box;
    c.half_size = {0.006, rng.uniform(0.08, 0.35), rng.uniform(0.08, 0.3)};
    c.position = {1.57 * std::cos(wall) - along * std::sin(wall), 1.57 * std::sin(wall) + along * std::cos(wall),
                  rng.uniform(0.45, 1.3)};
    c.yaw = wall;
    return c;
  }
  c.shape = draw_clutter_shape(rng, split);
  const double a = rng.uniform(0.03, 0.08), h = rng.uniform(0.03, 0.35);
  c.half_size = {a, rng.uniform(0.5, 1.0) * a, h};
  if (c.shape == ClutterShape::Capsule) c.half_size[2] = std::max(0.005, h - a);  // half length between the caps
  const double phi = rng.uniform(-kPi, kPi), r = rng.uniform(1.38, 1.5);
  c.position = {r * std::cos(phi), r * std::sin(phi), h};
  c.yaw = rng.uniform(-kPi, kPi);
  return c;
}

// The textured part of a look: patterns, coloured light, clutter. Drawn from its own seed, so the
// plain part (draw_appearance) is the same as in a plain dataset.
void draw_textured_look(std::uint64_t seed, TextureSplit split, SceneLook& look) {
  Rng rng(derive_seed(seed, {3}));
  look.backdrop_texture = rng.bernoulli(0.85) ? draw_pattern(rng, split) : SurfaceTexture::None;
  look.table_texture = rng.bernoulli(0.7) ? draw_pattern(rng, split) : SurfaceTexture::None;
  look.floor_texture = rng.bernoulli(0.7) ? draw_pattern(rng, split) : SurfaceTexture::None;
  look.floor_rgb = muted_colour(rng, 0.2, 0.75);
  look.texture_repeat = std::exp(rng.uniform(std::log(0.5), std::log(2.5)));
  // Warm, cool or tinted light: one channel at full, the others down to 0.6.
  const auto tint = muted_colour(rng, 0.8, 0.8);
  const double top = std::max({tint[0], tint[1], tint[2]});
  for (std::size_t k = 0; k < 3; ++k) look.light_rgb[k] = std::clamp(tint[k] / top, 0.0, 1.0);
  look.light_intensity = rng.uniform(0.35, 1.3);
  look.ambient = rng.uniform(0.05, 0.45);
  const auto n = static_cast<int>(rng.below(7));
  look.clutter.clear();
  for (int k = 0; k < n; ++k) look.clutter.push_back(draw_clutter(rng, split));
}

// The photographs of a photo scene, on top of its textured look: each surface holds a photo with its
// own probability, under a light grey (the photo carries the colour), and the object's surface a
// photo's brightness in 6 of 10 looks. A pair shares its photos as it shares its look.
void draw_photos(std::uint64_t seed, const PhotoLibrary& lib, SceneLook& look) {
  Rng rng(derive_seed(seed, {0x9407}));
  auto grey = [&rng] {
    const double v = rng.uniform(0.75, 1.0);
    return std::array<double, 3>{v, v, v};
  };
  if (rng.bernoulli(0.9)) {
    look.photos.backdrop = photo_texture(lib, rng, PhotoUse::Surface);
    look.backdrop_rgb = grey();
  }
  if (rng.bernoulli(0.8)) {
    look.photos.table = photo_texture(lib, rng, PhotoUse::Surface);
    look.table_rgb = grey();
  }
  if (rng.bernoulli(0.8)) {
    look.photos.floor = photo_texture(lib, rng, PhotoUse::Surface);
    look.floor_rgb = grey();
  }
  if (rng.bernoulli(0.6)) look.photos.object = photo_texture(lib, rng, PhotoUse::Object);
}

// Distractors of photo scenes: up to three desaturated things of the object's size (random_object's
// sizes, the split's clutter shapes) anywhere in view, always behind the object when there is one (at
// least 0.12 m deeper along the camera axis, so none can hide it) and no deeper than 1.4 m, and from
// 0.35 to 1.4 m in an empty view. Real rooms hold such things beside the object; the textured rooms' clutter
// (far on the floor, flat on a wall) does not teach that a thing of the object's size is not the object
// unless it is saturated.
void add_distractors(std::uint64_t seed, HeadWorld& world, TextureSplit split, double object_depth, SceneLook& look) {
  Rng rng(seed);
  constexpr double kDeepest = 1.4, kBehind = 0.12;
  const double nearest = object_depth > 0 ? object_depth + kBehind : 0.35;
  if (nearest >= kDeepest) return;
  const int room = kMaxClutter - static_cast<int>(look.clutter.size());
  const int n = std::min(room, static_cast<int>(rng.below(4)));
  for (int k = 0; k < n; ++k) {
    ClutterSpec c;
    c.shape = draw_clutter_shape(rng, split);
    const double a = rng.uniform(0.025, 0.065);
    c.half_size = {a, rng.uniform(0.6, 1.4) * a, rng.uniform(0.6, 1.6) * a};
    if (c.shape == ClutterShape::Capsule) c.half_size[2] = std::max(0.005, c.half_size[2] - a);
    c.rgb = desaturated(rng, 0.2, 0.95);
    c.position = world.unproject(rng.uniform(0.05, 0.95), rng.uniform(0.05, 0.95), rng.uniform(nearest, kDeepest));
    c.yaw = rng.uniform(-kPi, kPi);
    look.clutter.push_back(c);
  }
}

// A NAO camera's faults, each present with its own probability.
CameraFaults draw_faults(std::uint64_t seed, int size) {
  Rng rng(derive_seed(seed, {0xfa17}));
  CameraFaults f;
  if (rng.bernoulli(0.6))
    for (auto& g : f.white_balance) g = rng.uniform(0.75, 1.25);
  if (rng.bernoulli(0.5)) f.exposure = std::exp(rng.uniform(std::log(0.45), std::log(2.0)));
  if (rng.bernoulli(0.5)) f.gamma = std::exp(rng.uniform(std::log(0.6), std::log(1.8)));
  if (rng.bernoulli(0.35)) {
    // Up to a tenth of the image, within the fault's bound (every image up to 300 px draws as before).
    const int longest = std::clamp(size / 10, 1, kMaxBlurLength - 1);
    f.blur_length = 2 + static_cast<int>(rng.below(static_cast<std::uint64_t>(longest)));
    f.blur_angle = rng.uniform(0.0, kPi);
  }
  if (rng.bernoulli(0.5)) f.noise_sigma = rng.uniform(2.0, 14.0);
  f.noise_seed = derive_seed(seed, {0x5e});
  if (rng.bernoulli(0.5)) f.jpeg_quality = 15 + static_cast<int>(rng.below(76));
  return f;
}

// Block of 10 images -> a shuffled permutation of the 10 classes.
Cell class_of(std::uint64_t seed, long index) {
  const long block = index / kNumCells;
  Rng rng(derive_seed(seed, {0xc1a55, static_cast<std::uint64_t>(block)}));
  std::array<int, kNumCells> perm{};
  for (int k = 0; k < kNumCells; ++k) perm[static_cast<std::size_t>(k)] = k;
  for (int k = kNumCells - 1; k > 0; --k) {
    const auto j = static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(k + 1)));
    std::swap(perm[static_cast<std::size_t>(k)], perm[j]);
  }
  return static_cast<Cell>(perm[static_cast<std::size_t>(index % kNumCells)]);
}

bool near_border(double x, double margin) {
  for (double b : {0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0})
    if (std::fabs(x - b) < margin) return true;
  return false;
}

std::string csv_double(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.5f", x);
  return buf;
}

std::string sample_file(long index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06ld.png", index);
  return buf;
}

// The index of a sample image's name (sample_file), or -1 for any other name.
long sample_index(const std::string& name) {
  if (name.size() < 10 || name.compare(name.size() - 4, 4, ".png") != 0) return -1;
  const std::string digits = name.substr(0, name.size() - 4);
  if (digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stol(digits);
}

// A folder without labels.csv holds, at most, an unfinished dataset (a killed run). Its rerun rewrites
// images 0..count-1; the killed run's images past `count`, and the temporaries its writers left, would
// stay mixed in: remove them.
void remove_unfinished_dataset(const std::filesystem::path& out, long count) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(out, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code rm;
    if (sample_index(it->path().filename().string()) >= count) fs::remove(it->path(), rm);
  }
  remove_stale_temporaries(out);
}

}  // namespace

const char* dataset_scene_name(DatasetScene s) {
  switch (s) {
    case DatasetScene::Plain: return "plain";
    case DatasetScene::Textured: return "textured";
    case DatasetScene::Mixed: return "mixed";
    case DatasetScene::Photo: return "photo";
  }
  return "?";
}

DatasetScene parse_dataset_scene(const std::string& name) {
  for (DatasetScene s : {DatasetScene::Plain, DatasetScene::Textured, DatasetScene::Mixed, DatasetScene::Photo})
    if (name == dataset_scene_name(s)) return s;
  throw std::invalid_argument("unknown scene '" + name + "' (known: plain, textured, mixed, photo)");
}

std::vector<SurfaceTexture> split_room_patterns(TextureSplit s) {
  if (s == TextureSplit::Train) return {kTrainPatterns.begin(), kTrainPatterns.end()};
  return {kTestPatterns.begin(), kTestPatterns.end()};
}

std::vector<ClutterShape> split_clutter_shapes(TextureSplit s) {
  if (s == TextureSplit::Train) return {kTrainClutter.begin(), kTrainClutter.end()};
  return {kTestClutter.begin(), kTestClutter.end()};
}

const char* texture_split_name(TextureSplit s) { return s == TextureSplit::Train ? "train" : "test"; }

TextureSplit parse_texture_split(const std::string& name) {
  for (TextureSplit s : {TextureSplit::Train, TextureSplit::Test})
    if (name == texture_split_name(s)) return s;
  throw std::invalid_argument("unknown texture split '" + name + "' (known: train, test)");
}

namespace {

std::string field(const char* name) { return std::string("DatasetConfig.") + name; }

// lo <= x <= hi where lo is another field: "in [<lo_name>, hi] = [lo, hi]".
void require_from(const char* name, double x, const char* lo_name, double lo, double hi) {
  require(x >= lo && x <= hi, field(name),
          std::string("in [") + lo_name + ", " + format_number(hi) + "] = [" + format_number(lo) + ", " +
              format_number(hi) + "]",
          format_number(x));
}

}  // namespace

void DatasetConfig::validate() const {
  require(!out.empty(), field("out"), "a folder name", "\"\"");
  require_in(field("count"), count, 1L, 1000000L);
  require_in(field("size"), size, 8, 1024);
  require_in(field("threads"), threads, 1, 256);
  require_in(field("margin"), margin, 0.0, 0.15);
  require_in(field("pair_fraction"), pair_fraction, 0.0, 1.0);
  require_in(field("absent_fraction"), absent_fraction, 0.0, 1.0);
  require_in(field("depth_min"), depth_min, 0.15, 1.4);
  require_from("depth_max", depth_max, "depth_min", depth_min, 1.4);
  require_in(field("yaw_range"), yaw_range, 0.0, nao_spec::kHeadYawMax);
  require_in(field("pitch_min"), pitch_min, nao_spec::kHeadPitchMin, nao_spec::kHeadPitchMax);
  require_from("pitch_max", pitch_max, "pitch_min", pitch_min, nao_spec::kHeadPitchMax);
  require_in(field("min_extent"), min_extent, 0.0, 1.0);
  require_from("max_extent", max_extent, "min_extent", min_extent, 1.0);
  require_in(field("max_redraws"), max_redraws, 1, 100000);
  require_in(field("sheet_tiles"), sheet_tiles, 0, 400);
  require_in(field("sheet_columns"), sheet_columns, 1, 40);
  const int sc = static_cast<int>(scene);
  require(sc >= 0 && sc <= 3, field("scene"), "plain (0), textured (1), mixed (2) or photo (3)", std::to_string(sc));
  require_in(field("textured_fraction"), textured_fraction, 0.0, 1.0);
  require(photo_fraction >= 0.0 && photo_fraction <= 1.0 - textured_fraction + 1e-12, field("photo_fraction"),
          "in [0, 1 - textured_fraction] = [0, " + format_number(1.0 - textured_fraction) + "]",
          format_number(photo_fraction));
  if (draws_photos())
    require(!images.empty(), field("images"), "a folder of photographs when photo scenes are drawn", "\"\"");
  else
    require(images.empty(), field("images"), "empty when no photo scene is drawn", "'" + images + "'");
  const int sp = static_cast<int>(split);
  require(sp == 0 || sp == 1, field("split"), "train (0) or test (1)", std::to_string(sp));
}


DatasetSample make_dataset_sample(HeadWorld& world, const DatasetConfig& c, long index, Image& image,
                                  const PhotoLibrary* photos) {
  if (world.config().width != c.size || world.config().height != c.size)
    throw std::invalid_argument("make_dataset_sample: the world's image size must be size x size = " +
                                std::to_string(c.size));
  DatasetSample s;
  s.index = index;
  s.file = sample_file(index);
  s.cell = class_of(c.seed, index);
  const auto idx = static_cast<std::uint64_t>(index);
  const long pair = index / 2;
  Rng pair_rng(derive_seed(c.seed, {0x9a1, static_cast<std::uint64_t>(pair)}));
  // The pair's partner must exist for the pair to count.
  const bool paired = pair_rng.bernoulli(c.pair_fraction) && (pair * 2 + 1) < c.count;
  if (paired) s.pair = pair;
  const std::uint64_t look_seed = paired ? derive_seed(c.seed, {0xa99, static_cast<std::uint64_t>(pair)})
                                         : derive_seed(c.seed, {0xa9e, idx});
  Appearance app = draw_appearance(look_seed);
  // A pair shares its room as it shares its look.
  Rng scene_rng(derive_seed(look_seed, {0x5ce}));
  // One draw picks the room of a mixed image: textured below textured_fraction, a photo scene in the
  // next photo_fraction, plain above (so photo_fraction 0 draws the mixed datasets of before).
  const double room = c.scene == DatasetScene::Mixed ? scene_rng.uniform() : 0.0;
  s.photo = c.scene == DatasetScene::Photo ||
            (c.scene == DatasetScene::Mixed && room >= c.textured_fraction &&
             room < c.textured_fraction + c.photo_fraction);
  s.textured = s.photo || c.scene == DatasetScene::Textured ||
               (c.scene == DatasetScene::Mixed && room < c.textured_fraction);
  if (s.textured) {
    draw_textured_look(look_seed, c.split, app.look);
    s.faults = draw_faults(derive_seed(c.seed, {0xfa, idx}), c.size);
  }
  if (s.photo) {
    if (!photos)
      throw std::invalid_argument("make_dataset_sample: image " + std::to_string(index) +
                                  " is a photo scene and no photo library is given (DatasetConfig.images)");
    draw_photos(look_seed, *photos, app.look);
  }
  world.set_look(app.look);
  s.look = app.look;
  Rng rng(derive_seed(c.seed, {0x905e, idx}));
  s.has_object = !(s.cell == Cell::None && rng.bernoulli(c.absent_fraction));
  double object_depth = 0.0;

  for (int attempt = 0;; ++attempt) {
    if (attempt >= c.max_redraws)
      throw std::runtime_error("dataset image " + std::to_string(index) + ": no valid pose for class '" +
                               cell_name(static_cast<int>(s.cell)) + "' after " + std::to_string(c.max_redraws) +
                               " draws (margin, depth or pitch settings too tight)");
    s.redraws = attempt;
    s.yaw = rng.uniform(-c.yaw_range, c.yaw_range);
    s.pitch = rng.uniform(c.pitch_min, c.pitch_max);
    world.set_pose(s.yaw, s.pitch);
    ObjectSpec o = app.object;
    const double depth = rng.uniform(c.depth_min, c.depth_max);
    double u = 0, v = 0;
    if (s.cell != Cell::None) {
      const int col = *cell_column(s.cell), row = static_cast<int>(s.cell) / 3;
      const double w = 1.0 / 3.0 - 2.0 * c.margin;
      u = col / 3.0 + c.margin + rng.uniform() * w;
      v = row / 3.0 + c.margin + rng.uniform() * w;
    } else {
      // Beyond one image edge, far enough that the whole object is out of view (checked below).
      const auto side = rng.below(4);
      const double along = rng.uniform(-0.2, 1.2), out = rng.uniform(0.15, 0.9);
      if (side == 0) { u = -out; v = along; }
      else if (side == 1) { u = 1.0 + out; v = along; }
      else if (side == 2) { u = along; v = -out; }
      else { u = along; v = 1.0 + out; }
    }
    o.position = world.unproject(u, v, depth);
    const auto cp = world.camera_position();
    const double facing = std::atan2(o.position[1] - cp[1], o.position[0] - cp[0]);
    o.yaw = o.shape == ObjectShape::Sign ? facing + rng.uniform(-0.4, 0.4) : rng.uniform(-kPi, kPi);
    o.visible = s.has_object;
    world.place_object(o);
    if (s.has_object && s.cell != Cell::None && (world.object_collides() || world.object_occluded())) continue;
    if (s.has_object && s.cell == Cell::None && world.object_collides()) continue;
    const ObjectProjection p = world.project_object();
    if (s.cell != Cell::None) {
      if (p.centre.cell != s.cell) continue;
      if (near_border(p.centre.u, c.margin) || near_border(p.centre.v, c.margin)) continue;
      if (!p.all_in_front) continue;
      const double extent = std::max(p.u_max - p.u_min, p.v_max - p.v_min);
      if (extent < c.min_extent || extent > c.max_extent) continue;
    } else if (s.has_object && !p.fully_out_of_view) {
      continue;
    }
    s.object = o;
    if (s.has_object) {
      s.u = p.centre.u;
      s.v = p.centre.v;
    }
    object_depth = depth;
    break;
  }
  if (s.photo) {
    add_distractors(derive_seed(c.seed, {0xd157, idx}), world, c.split,
                    s.has_object && s.cell != Cell::None ? object_depth : -1.0, app.look);
    world.set_look(app.look);
    s.look = app.look;
  }
  world.render_into(image);
  if (s.textured) apply_camera_faults(s.faults, image);
  return s;
}

DatasetSummary render_dataset(const DatasetConfig& c, const std::function<void(long)>& progress,
                              std::shared_ptr<const PhotoLibrary> photos) {
  namespace fs = std::filesystem;
  c.validate();
  const fs::path out(c.out);
  if (fs::exists(out / "labels.csv"))
    throw std::invalid_argument("out: '" + c.out + "' already holds a dataset (labels.csv); choose another folder");
  if (fs::exists(out) && !fs::is_directory(out))
    throw std::invalid_argument("out: '" + c.out + "' exists and is not a folder");
  // Load the scene (fails early on bad MJCF) and the photographs before creating anything on disk.
  const auto model = HeadModel::load(c.mjcf_xml, c.mjcf_path);
  if (!c.draws_photos()) photos = nullptr;
  else if (!photos) photos = PhotoLibrary::load(c.images);
  HeadWorldConfig wc;
  wc.width = wc.height = c.size;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create '" + c.out + "': " + ec.message());
  remove_unfinished_dataset(out, c.count);

  const auto t0 = std::chrono::steady_clock::now();
  DatasetSummary sum;
  sum.samples.resize(static_cast<std::size_t>(c.count));
  const long n_sheet = std::min<long>(c.sheet_tiles, c.count);
  std::vector<Image> sheet_images(static_cast<std::size_t>(n_sheet));
  // One HeadWorld (and its GL context) per worker, made on the worker's thread at its first image
  // and reused: a world costs tens of milliseconds, an image a fraction of one.
  ThreadPool pool(static_cast<int>(std::min<long>(c.threads, c.count)));
  std::vector<std::unique_ptr<HeadWorld>> worlds(static_cast<std::size_t>(pool.size()));
  std::vector<Image> images(static_cast<std::size_t>(pool.size()));
  std::atomic<long> done{0};
  std::mutex progress_mutex;
  pool.parallel_for_worker(static_cast<int>(c.count), [&](int item, int worker) {
    const auto w = static_cast<std::size_t>(worker);
    if (!worlds[w]) worlds[w] = std::make_unique<HeadWorld>(wc, model);
    Image& img = images[w];
    const long i = item;
    DatasetSample s = make_dataset_sample(*worlds[w], c, i, img, photos.get());
    write_png(img, out / s.file);
    if (i < n_sheet) sheet_images[static_cast<std::size_t>(i)] = img;
    sum.samples[static_cast<std::size_t>(i)] = std::move(s);
    const long d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(d);
    }
  });

  std::string csv = "file,class_id,class_name,u,v,pair,object,texture,yaw,pitch,scene\n";
  for (const auto& s : sum.samples) {
    const int id = static_cast<int>(s.cell);
    ++sum.class_counts[static_cast<std::size_t>(id)];
    sum.redraws += s.redraws;
    if (s.pair >= 0 && s.index % 2 == 0) ++sum.pairs;
    csv += s.file + "," + std::to_string(id) + "," + cell_name(id) + "," + csv_double(s.u) + "," + csv_double(s.v) +
           "," + std::to_string(s.pair) + "," + (s.has_object ? object_shape_name(s.object.shape) : "absent") + "," +
           (s.has_object ? object_texture_name(s.object.texture) : "none") + "," + csv_double(s.yaw) + "," +
           csv_double(s.pitch) + "," + (s.photo ? "photo" : s.textured ? "textured" : "plain") + "\n";
    sum.textured += s.textured && !s.photo ? 1 : 0;
    sum.photo += s.photo ? 1 : 0;
  }
  atomic_write_file(out / "labels.csv", csv);
  if (n_sheet > 0) {
    std::vector<std::string> labels;
    for (long i = 0; i < n_sheet; ++i) {
      const auto& s = sum.samples[static_cast<std::size_t>(i)];
      // "*": half of an adversarial pair (its neighbour shares the object and backdrop).
      labels.push_back(std::to_string(static_cast<int>(s.cell)) + " " + cell_name(static_cast<int>(s.cell)) +
                       (s.pair >= 0 ? " *" : ""));
    }
    write_png(contact_sheet(sheet_images, labels, c.sheet_columns, c.size < 96 ? 2 : 1), out / "contact_sheet.png");
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream js;
  js << "{\n  \"count\": " << c.count << ",\n  \"size\": " << c.size << ",\n  \"seed\": " << c.seed
     << ",\n  \"threads\": " << c.threads << ",\n  \"margin\": " << c.margin << ",\n  \"pair_fraction\": "
     << c.pair_fraction << ",\n  \"absent_fraction\": " << c.absent_fraction << ",\n  \"depth\": [" << c.depth_min
     << ", " << c.depth_max << "],\n  \"yaw_range\": " << c.yaw_range << ",\n  \"pitch\": [" << c.pitch_min << ", "
     << c.pitch_max << "],\n  \"scene\": \"" << dataset_scene_name(c.scene) << "\",\n  \"textured_fraction\": "
     << c.textured_fraction << ",\n  \"photo_fraction\": " << c.photo_fraction << ",\n  \"split\": \""
     << texture_split_name(c.split) << "\",\n  \"textured\": " << sum.textured << ",\n  \"photo\": " << sum.photo;
  if (photos) js << ",\n  \"images\": " << nlohmann::json(c.images).dump() << ",\n  \"photos_in_library\": " << photos->size();
  js << ",\n  \"pairs\": " << sum.pairs << ",\n  \"redraws\": " << sum.redraws
     << ",\n  \"class_counts\": {";
  for (int k = 0; k < kNumCells; ++k)
    js << (k ? ", " : "") << "\"" << kCellNames[static_cast<std::size_t>(k)] << "\": "
       << sum.class_counts[static_cast<std::size_t>(k)];
  js << "}\n}\n";
  atomic_write_file(out / "dataset.json", js.str());
  return sum;
}

}  // namespace anv1
