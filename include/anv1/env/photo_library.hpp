#pragma once
/// \file Real photographs for LocNet's photo scenes (anv1/env/head_dataset.hpp, DatasetScene::Photo).
///
/// Renders alone do not teach a network what real walls, floors and surfaces look like: their patterns
/// are a few formulas. A photo scene puts crops of real photographs on the room's walls, table and
/// floor and on the object, drawn from a folder of images the user gives (tools/locnet/setup_images.sh
/// fills one from Debian's packages, with a training split and a split that training never draws).
///
/// The clutter rule holds in photo scenes too: room surfaces are desaturated to HSV saturation <= 0.35
/// (kSurfaceSaturationCap), and the object's photo is its brightness alone, tinted by the object's
/// saturated colour, so the object stays the one saturated thing in view.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "anv1/core/image.hpp"
#include "anv1/core/rng.hpp"

namespace anv1 {

/// Most images a library holds, and the longest side each is kept at (larger ones are downscaled by
/// area on loading): together they bound its memory (about 0.8 GB).
inline constexpr std::size_t kMaxLibraryPhotos = 1000;
inline constexpr int kMaxLibraryPhotoSide = 512;
/// Room surfaces in photo scenes: HSV saturation at most this (the clutter rule's bound for clutter).
inline constexpr double kSurfaceSaturationCap = 0.35;

/// The images of a folder, decoded once and shared read-only by every rendering thread.
class PhotoLibrary {
 public:
  /// Every .png, .jpg and .jpeg file (any letter case) under `folder`, recursively, in sorted path
  /// order, as RGB with its longest side at most kMaxLibraryPhotoSide. Throws std::invalid_argument
  /// ("images: ...") when `folder` is not a folder, holds no such file or more than kMaxLibraryPhotos,
  /// or one of them does not decode (ImageError's text, naming the file), or is smaller than 16 pixels
  /// on a side.
  static std::shared_ptr<const PhotoLibrary> load(const std::filesystem::path& folder);

  std::size_t size() const { return photos_.size(); }
  /// The image's path relative to the folder, '/'-separated.
  const std::string& name(std::size_t i) const { return names_.at(i); }
  const Image& photo(std::size_t i) const { return photos_.at(i); }

 private:
  PhotoLibrary() = default;
  std::vector<std::string> names_;
  std::vector<Image> photos_;
};

/// What a photo texture covers.
enum class PhotoUse : int {
  Surface = 0,  ///< a wall, the table or the floor: colours kept, saturation capped at kSurfaceSaturationCap
  Object = 1,   ///< the object: brightness alone, in [0.55, 1], which the object's colour tints
};

/// A kPhotoTextureSide-square texture cut from a photo of `lib` drawn with `rng`: a square crop from
/// 0.35 to 1 of the photo's shorter side at a random place, mirrored with probability 1/2, resized by
/// area (bilinear when enlarging). A pure function of the library and the rng's state.
std::shared_ptr<const Image> photo_texture(const PhotoLibrary& lib, Rng& rng, PhotoUse use);

}  // namespace anv1
