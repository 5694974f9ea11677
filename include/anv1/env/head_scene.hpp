#pragma once
/// \file What the head world's scene holds besides the robot: the one object (shape, size, colour,
/// texture, pose) and the look of the room (backdrop, table, floor, light, drawn-only clutter). Plain
/// values without MuJoCo, so the dataset and the tests can draw, keep and compare them.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "anv1/core/image.hpp"
#include "anv1/core/validate.hpp"

namespace anv1 {

/// The object's shape. A Sign is a flat rectangular board (thin box) facing the head.
enum class ObjectShape : int { Box = 0, Cylinder = 1, Sphere = 2, Sign = 3 };
/// Number of object shapes.
inline constexpr int kNumObjectShapes = 4;
/// "box", "cylinder", "sphere", "sign".
const char* object_shape_name(ObjectShape s);
/// Parses a shape name; throws std::invalid_argument("unknown object type ...") otherwise.
ObjectShape parse_object_shape(const std::string& name);

/// A surface pattern, multiplied by the object's colour. The textures live in the MJCF.
enum class ObjectTexture : int { None = 0, Checker = 1, Gradient = 2, Noise = 3 };
/// Number of textures (None included).
inline constexpr int kNumObjectTextures = 4;
/// "none", "checker", "gradient", "noise".
const char* object_texture_name(ObjectTexture t);
/// Parses a texture name; throws std::invalid_argument otherwise.
ObjectTexture parse_object_texture(const std::string& name);

/// One object, placed explicitly (tests, the dataset) or drawn by HeadWorld::reset().
struct ObjectSpec {
  ObjectShape shape = ObjectShape::Box;  ///< a known shape
  /// Half extents in metres, each in [0.001, 1]. Box: x, y, z. Cylinder: radius, (unused), half height.
  /// Sphere: radius, (unused), (unused). Sign: half thickness (along its face normal, the local x
  /// axis, so a Sign with yaw = bearing from the camera faces it), half width, half height.
  std::array<double, 3> half_size{0.04, 0.04, 0.04};
  std::array<double, 3> position{0.7, 0.0, 0.52};  ///< centre in world coordinates, metres, finite
  double yaw = 0.0;                                ///< rotation about the world z axis, radians, finite
  std::array<double, 3> rgb{0.85, 0.12, 0.10};     ///< colour, each in [0,1]
  ObjectTexture texture = ObjectTexture::None;     ///< a known texture
  bool visible = true;  ///< false: the object is not drawn at all (an empty scene)

  /// Throws ConfigError ("ObjectSpec.<field> must be <requirement>, got <value>") for the first
  /// field outside its range.
  void validate() const;
};

/// A pattern on a room surface (walls, table, floor), multiplied by the surface's colour. Checker to
/// Cross are MuJoCo builtin textures of the MJCF; Wood to Patches are images the library
/// generates (room_textures.cpp) into the MJCF's placeholders of those names.
enum class SurfaceTexture : int {
  None = 0, Checker, Gradient, Noise, Grid, Cross, Wood, Bricks, Blobs, Stripes, Clouds, Patches
};
/// Number of surface textures (None included).
inline constexpr int kNumSurfaceTextures = 12;
/// "none", "checker", "gradient", "noise", "grid", "cross", "wood", "bricks", "blobs", "stripes",
/// "clouds", "patches".
const char* surface_texture_name(SurfaceTexture t);

/// The shape of a clutter object.
enum class ClutterShape : int { Box = 0, Cylinder = 1, Capsule = 2, Ellipsoid = 3 };
/// Number of clutter shapes.
inline constexpr int kNumClutterShapes = 4;
/// "box", "cylinder", "capsule", "ellipsoid".
const char* clutter_shape_name(ClutterShape s);

/// Something in the room that is not the object: drawn only. It has no body in the physics, so it
/// never counts for the object's overlap and line-of-sight checks, nor for the label.
struct ClutterSpec {
  ClutterShape shape = ClutterShape::Box;
  /// Half extents, m, each in [0.005, 1]: box x, y, z; cylinder and capsule radius, (unused), half
  /// length; ellipsoid x, y, z.
  std::array<double, 3> half_size{0.05, 0.05, 0.05};
  std::array<double, 3> position{1.4, 0.0, 0.05};  ///< centre, world frame, m, finite
  double yaw = 0.0;                                ///< about z, rad, finite
  std::array<double, 3> rgb{0.5, 0.5, 0.5};        ///< each in [0,1]
};
/// Most clutter objects in one look.
inline constexpr int kMaxClutter = 8;

/// Side of a photo texture (SceneLook's photos), pixels: the MJCF's photo_ placeholders are this size.
inline constexpr int kPhotoTextureSide = 256;

/// Real photographs on the room's surfaces and the object (photo scenes, anv1/env/photo_library.hpp).
/// Each set one is a kPhotoTextureSide-square RGB image; it replaces that surface's pattern and is
/// multiplied by the surface's colour (the object's: by its rgb, so a grey photo keeps the object's
/// hue). Held by pointer: a look is copied per image, the pixels are not, and the renderer uploads a
/// photo again only when the pointer changes.
struct SurfacePhotos {
  std::shared_ptr<const Image> backdrop, table, floor, object;
};

/// Scene appearance that the dataset randomises: backdrop, table, floor, light and clutter. The
/// defaults (no surface texture, white light, no clutter, floor as in the MJCF) draw the plain room
/// exactly as before these fields existed.
struct SceneLook {
  std::array<double, 3> backdrop_rgb{0.78, 0.80, 0.82};  ///< walls, each in [0,1]
  std::array<double, 3> table_rgb{0.55, 0.42, 0.30};     ///< table top, each in [0,1]
  double light_intensity = 0.7;     ///< diffuse of the key light, [0, 1.5]
  double ambient = 0.25;            ///< ambient of the key light, [0, 1]
  /// Key light: the azimuth (about z, from +x) of the direction it shines toward, radians; 0 shines
  /// forward from behind the head, onto the front wall.
  double light_azimuth = 0.3;
  double light_elevation = 1.0;     ///< key light: its angle below the horizon, radians (0, pi/2]
  std::array<double, 3> light_rgb{1.0, 1.0, 1.0};  ///< key light colour, multiplies its diffuse, each in [0,1]

  SurfaceTexture backdrop_texture = SurfaceTexture::None;  ///< pattern on the four walls
  SurfaceTexture table_texture = SurfaceTexture::None;     ///< pattern on the table top
  /// None: the floor keeps the MJCF's colour (and floor_rgb is unused); else floor_rgb with this pattern.
  SurfaceTexture floor_texture = SurfaceTexture::None;
  std::array<double, 3> floor_rgb{0.45, 0.45, 0.47};       ///< each in [0,1]
  double texture_repeat = 1.0;   ///< scales every surface pattern's repeat, [0.25, 8]
  std::vector<ClutterSpec> clutter;  ///< at most kMaxClutter, each valid
  SurfacePhotos photos;              ///< none by default; a set photo overrides the surface's pattern

  /// Throws ConfigError ("SceneLook.<field> must be <requirement>, got <value>") for the first
  /// field outside its range.
  void validate() const;
};

/// A random object look (shape, size, colour, texture, yaw) drawn from `seed`; position (0.7, 0, 0.52).
ObjectSpec random_object(std::uint64_t seed);

/// Half extents of the object's bounding box in its own frame: the half_size of a box or sign, and
/// the box that holds a cylinder or a sphere.
std::array<double, 3> object_box_half_size(const ObjectSpec& o);

/// The eight corners of that box in world coordinates (turned by o.yaw about z); corner k lies on the
/// + side of local axis j where bit j of k is set.
std::array<std::array<double, 3>, 8> object_box_corners(const ObjectSpec& o);

}  // namespace anv1
