#pragma once
/// \file What the head world's scene holds besides the robot: the one object (shape, size, colour,
/// texture, pose) and the look of the room (backdrop, table, light). Plain values without MuJoCo, so
/// the dataset and the tests can draw, keep and compare them.

#include <array>
#include <cstdint>
#include <string>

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

/// Scene appearance that the dataset randomises: backdrop, table and light.
struct SceneLook {
  std::array<double, 3> backdrop_rgb{0.78, 0.80, 0.82};  ///< walls, each in [0,1]
  std::array<double, 3> table_rgb{0.55, 0.42, 0.30};     ///< table top, each in [0,1]
  double light_intensity = 0.7;     ///< diffuse of the key light, [0, 1.5]
  double ambient = 0.25;            ///< ambient of the key light, [0, 1]
  /// Key light: the azimuth (about z, from +x) of the direction it shines toward, radians; 0 shines
  /// forward from behind the head, onto the front wall.
  double light_azimuth = 0.3;
  double light_elevation = 1.0;     ///< key light: its angle below the horizon, radians (0, pi/2]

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
