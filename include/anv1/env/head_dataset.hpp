#pragma once
/// \file LocNet's training images: labelled renders of the head world with domain randomisation.
///
/// Each image i is a pure function of (seed, i): its class, its look and its pose are drawn from
/// seeds derived from (seed, i) (or from (seed, i / 2) for the shared look of a pair), so the output
/// is byte-identical for any thread count.
///
/// Classes: images come in blocks of 10 holding each class once (shuffled), so the classes are
/// balanced to within one image. Class 9 (none) is an object placed fully outside the view (its whole
/// bounding box projects beyond an image edge or behind the camera), or, for `absent_fraction` of
/// them, no object at all.
///
/// Border rule: the label is the cell of the object's projected centre. A pose is re-drawn (never
/// labelled) when that centre lies within `margin` (a fraction of the image width or height) of an
/// inner cell border or an image edge, when its projected box is smaller than `min_extent` or larger
/// than `max_extent` of the image (too small to see, or covering several cells), when the object
/// would overlap the table, a wall or the floor, when a wall, the table or the floor hides its
/// centre from the camera,
/// or, for class 9, when any part of it could be in view.
///
/// Scenes: plain (one-colour walls, table and floor as in the MJCF, white key light; the generator as
/// it was before textured scenes), textured, or a mix. A textured image adds to the plain draw: room
/// patterns on walls, table and floor, a coloured key light, clutter and camera faults (white balance,
/// exposure, gamma, motion blur, sensor noise, JPEG; anv1/env/camera_faults.hpp). In a mix, an image's
/// plain-or-textured choice has its own seed and its plain draws are those of the plain dataset, so
/// a plain image of a mixed dataset equals the same index of the plain one.
///
/// Photo scenes (anv1/env/photo_library.hpp): a textured room whose walls, table and floor hold crops
/// of real photographs instead of patterns (each with its own probability), and whose object's surface
/// is, in 6 of 10 images, a photograph's brightness tinted by its colour; light, clutter and camera
/// faults as in textured rooms, and 0-3 distractors: desaturated things of the object's size anywhere
/// in view, behind the object (at least 0.12 m deeper along the camera axis) when there is one. The
/// photographs come from a folder (DatasetConfig::images), so a test set drawn from another folder
/// holds photographs that training never saw.
///
/// Clutter rule (what makes the object "the object"): the object is the one saturated thing (HSV
/// saturation >= 0.55, random_object) in front of the camera within depth_max (<= 1.4 m, 1.1 by
/// default) of it; clutter is desaturated (HSV saturation <= 0.35) and stands on the floor 1.38-1.5 m
/// from the head's axis (behind any object at the default depths), hangs flat on a wall (posters) or,
/// in photo scenes, stands behind the object as a distractor.
/// Clutter never changes the label: class 9 images may hold clutter and no object.
///
/// Texture split: training draws room patterns from {checker, gradient, noise, grid, wood, bricks,
/// stripes, clouds, patches} and free-standing clutter shapes from {box, cylinder}; the held-out test
/// split draws patterns from {cross, blobs} and clutter from {capsule, ellipsoid} only, so a test
/// score measures what training never saw.
///
/// Adversarial pairs: with probability `pair_fraction`, images 2k and 2k+1 share the same object
/// (shape, size, colour, texture), backdrop, table and light, and (their classes being two entries
/// of one shuffled block) lie in different cells, so that only the location tells them apart.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "anv1/core/cell.hpp"
#include "anv1/env/camera_faults.hpp"
#include "anv1/env/head_world.hpp"
#include "anv1/env/photo_library.hpp"
#include "anv1/core/image.hpp"

namespace anv1 {

/// Which rooms a dataset renders.
enum class DatasetScene : int { Plain = 0, Textured = 1, Mixed = 2, Photo = 3 };
/// "plain", "textured", "mixed", "photo".
const char* dataset_scene_name(DatasetScene s);
/// Parses a scene name; throws std::invalid_argument("unknown scene ...") otherwise.
DatasetScene parse_dataset_scene(const std::string& name);

/// Which texture families and clutter shapes textured images draw (see the file comment).
enum class TextureSplit : int { Train = 0, Test = 1 };
/// "train", "test".
const char* texture_split_name(TextureSplit s);
/// Parses a split name; throws std::invalid_argument("unknown texture split ...") otherwise.
TextureSplit parse_texture_split(const std::string& name);
/// The room patterns that textured images of split `s` draw from.
std::vector<SurfaceTexture> split_room_patterns(TextureSplit s);
/// The free-standing clutter shapes of split `s` (posters, flat boxes on a wall, are in both).
std::vector<ClutterShape> split_clutter_shapes(TextureSplit s);

/// Settings of a dataset; validated by render_dataset.
struct DatasetConfig {
  std::string out;                 ///< output folder (created; must not already hold labels.csv)
  long count = 1500;               ///< images, [1, 1000000]
  int size = 64;                   ///< square image side, pixels, [8, 1024]
  std::uint64_t seed = 1;          ///< fixes every image
  int threads = 1;                 ///< workers, [1, 256]; the output does not depend on it
  double margin = 0.03;            ///< border rule margin, fraction of the image, [0, 0.15]
  double pair_fraction = 0.5;      ///< probability that images 2k, 2k+1 are an adversarial pair, [0, 1]
  double absent_fraction = 0.25;   ///< of class-9 images, the share with no object at all, [0, 1]
  double depth_min = 0.35;         ///< object distance along the camera axis, m, [0.15, 1.4]
  double depth_max = 1.1;          ///< m, [depth_min, 1.4]
  double yaw_range = 1.2;          ///< head yaw drawn uniformly in +-yaw_range, rad, [0, kHeadYawMax]
  double pitch_min = -0.35;        ///< head pitch drawn in [pitch_min, pitch_max], rad, within
  double pitch_max = 0.35;         ///< [kHeadPitchMin, kHeadPitchMax] (anv1/core/nao_spec.hpp)
  double min_extent = 0.09;        ///< smallest object in view: projected box side / image side, [0, 1]
  double max_extent = 0.3;         ///< largest (about a cell), [min_extent, 1]
  int max_redraws = 500;           ///< per image; more means the settings cannot be met, [1, 100000]
  int sheet_tiles = 40;            ///< images on the contact sheet (0 = no sheet), [0, 400]
  int sheet_columns = 8;           ///< [1, 40]
  /// Plain, textured or mixed rooms. Plain here, the generator as it was; `anv1 dataset` defaults to
  /// mixed, the training set of the shipped model.
  DatasetScene scene = DatasetScene::Plain;
  double textured_fraction = 0.5;  ///< Mixed: probability that an image (a pair) is textured, [0, 1]
  /// Mixed: probability that an image (a pair) is a photo scene, [0, 1 - textured_fraction]; the rest
  /// are plain. 0 draws the mixed datasets as they were before photo scenes.
  double photo_fraction = 0.0;
  /// Folder of the photographs of photo scenes (PhotoLibrary::load); required exactly when photo
  /// scenes are drawn (scene Photo, or Mixed with photo_fraction > 0).
  std::string images;
  TextureSplit split = TextureSplit::Train;  ///< texture families and clutter of textured images
  std::string mjcf_xml;            ///< scene override (see HeadWorldConfig)
  std::string mjcf_path;           ///< scene override

  /// Throws ConfigError ("DatasetConfig.<field> must be <requirement>, got <value>") for the first
  /// field outside its range.
  void validate() const;
  /// True when the settings draw photo scenes.
  bool draws_photos() const {
    return scene == DatasetScene::Photo || (scene == DatasetScene::Mixed && photo_fraction > 0);
  }
};

/// One labelled image.
struct DatasetSample {
  long index = 0;
  std::string file;          ///< PNG name, relative to the output folder
  Cell cell = Cell::None;    ///< the label
  double u = -1.0, v = -1.0; ///< projected object centre (normalised; -1, -1 when no object)
  long pair = -1;            ///< pair id (index / 2) when the image is half of an adversarial pair
  bool has_object = true;    ///< false: class 9 with no object at all
  ObjectSpec object;         ///< the object as placed
  SceneLook look;            ///< the scene's look
  bool textured = false;     ///< a textured or photo scene (look's patterns, clutter and faults)
  bool photo = false;        ///< a photo scene (look's photos on its surfaces)
  CameraFaults faults;       ///< applied after rendering (defaults, i.e. none, in plain scenes)
  double yaw = 0.0, pitch = 0.0;  ///< head pose, rad
  int redraws = 0;           ///< poses rejected before this one
};

/// What render_dataset did.
struct DatasetSummary {
  std::array<long, kNumCells> class_counts{};  ///< images per class id
  long pairs = 0;            ///< adversarial pairs
  long textured = 0;         ///< images of textured scenes (photo scenes not counted)
  long photo = 0;            ///< images of photo scenes
  long redraws = 0;          ///< rejected poses, all images
  double seconds = 0.0;      ///< wall time
  std::vector<DatasetSample> samples;  ///< in index order
};

/// Draws image `index` of the dataset `c` in `world` (whose image size must be c.size square) and
/// renders it into `image`. Pure in (c.seed, index, photos): the same arguments give the same image.
/// `photos` is the library of c.images; throws std::invalid_argument when the image is a photo scene
/// and `photos` is null.
DatasetSample make_dataset_sample(HeadWorld& world, const DatasetConfig& c, long index, Image& image,
                                  const PhotoLibrary* photos = nullptr);

/// Renders the dataset: c.out/NNNNNN.png, c.out/labels.csv (file,class_id,class_name,u,v,pair,
/// object,texture,yaw,pitch,scene; scene plain, textured or photo), c.out/contact_sheet.png (the first
/// sheet_tiles images with their labels, "*" marking pair members; when sheet_tiles > 0) and
/// c.out/dataset.json.
/// `progress(done)` (optional) is called from worker threads, serialised. `photos`: the library of
/// c.images when the caller has loaded it already (it is loaded here otherwise). Validates everything
/// (the photo library loaded included) before writing anything.
DatasetSummary render_dataset(const DatasetConfig& c, const std::function<void(long)>& progress = {},
                              std::shared_ptr<const PhotoLibrary> photos = nullptr);

/// A grid of `images` (RGB) with their labels written under each, scale x enlarged.
Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels, int columns,
                    int scale = 2);

}  // namespace anv1
