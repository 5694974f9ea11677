#pragma once
/// \file ALVideoDevice's data (docs/naoqi_protocol.md, "ALVideoDevice"): the resolution and colour
/// space codes, what subscribeCamera asks for, and the image array getImageRemote returns, with the
/// conversions to and from an RGB Image. Plain data and pure functions, no sockets.

#include <cstdint>
#include <string>
#include <utility>

#include "anv1/core/image.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// NAOqi camera resolutions: the codes subscribeCamera takes.
enum class Resolution : int {
  QQQQVGA = 8,  ///< 40x30
  QQQVGA = 7,   ///< 80x60
  QQVGA = 0,    ///< 160x120
  QVGA = 1,     ///< 320x240
  VGA = 2       ///< 640x480
};
/// NAOqi colour spaces this library converts: the codes subscribeCamera takes and the image array
/// carries.
enum class ColorSpace : int {
  Y = 0,       ///< grey, 1 byte per pixel
  YUV422 = 9,  ///< YUYV, 2 bytes per pixel
  RGB = 11,    ///< 3 bytes per pixel
  BGR = 13     ///< 3 bytes per pixel
};

/// True when `r` is one of Resolution's codes (an enum may hold any int, e.g. a CLI's number).
bool is_known(Resolution r);
/// True when `c` is one of ColorSpace's codes.
bool is_known(ColorSpace c);
/// Width and height of a resolution; throws std::invalid_argument for an unknown code.
std::pair<int, int> resolution_size(Resolution r);

/// What subscribeCamera asks for. Validated by VideoDevice::subscribe_camera.
struct CameraSettings {
  std::string name = "anv1";                  ///< subscriber name (the robot appends a suffix), non-empty
  int camera = 0;                             ///< 0 top, 1 bottom
  Resolution resolution = Resolution::QVGA;   ///< default 320x240
  ColorSpace color_space = ColorSpace::RGB;   ///< what the robot sends; converted to RGB here
  int fps = 5;                                ///< 1 .. 30
  /// Throws ConfigError naming `prefix`.<field> and the allowed values.
  void validate(const std::string& prefix = "CameraSettings") const;
};

/// A camera's field of view as the image array reports it: the angles of the image's edges from
/// the optical axis, rad (left and top positive).
struct ImageFov {
  float left = 0.0f;    ///< rad, > 0
  float top = 0.0f;     ///< rad, > 0
  float right = 0.0f;   ///< rad, < 0
  float bottom = 0.0f;  ///< rad, < 0
};

/// The array getImageRemote returns for `rgb` sent in `color_space`: width, height, layers, colour
/// space, timestamp seconds, microseconds, pixels, camera, then the four field-of-view angles, each
/// inside a dynamic as NAOqi sends them. Throws std::invalid_argument for an unknown colour space
/// or a YUV422 image of odd width, ImageError for an image that breaks its invariant.
Value alimage_value(const Image& rgb, ColorSpace color_space, int camera, std::int64_t timestamp_us,
                    const ImageFov& fov);
/// Converts an image array (getImageRemote's, 7 fields or more, numbers of any width) into an RGB
/// Image: RGB is copied, BGR swapped, YUV422 (YUYV) and Y (grey) converted. Throws ProtocolError
/// on a malformed array: under 7 fields, a size outside 1..8192, pixels of the wrong length.
Image image_from_alimage(const Value& alimage);
/// Packs an RGB image into a colour space's bytes; returns the layer count through `layers`.
/// Throws as alimage_value.
std::string pack_image(const Image& rgb, ColorSpace color_space, int& layers);

}  // namespace anv1::nao
