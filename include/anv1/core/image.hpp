#pragma once
/// \file A small image type of ours, so that public headers need no OpenCV or MuJoCo type.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace anv1 {

/// An image that cannot be used, read or written: an Image that breaks its invariant, a file that is no
/// image (or cannot be read), a PNG that cannot be written.
struct ImageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An 8-bit image, rows top-down, channels interleaved. Colour images are RGB (not BGR).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<std::uint8_t> data;  ///< (height x width x channels), row-major

  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c) {
    if (w <= 0 || h <= 0 || (c != 1 && c != 3 && c != 4))
      throw std::invalid_argument("Image: width and height must be > 0 and channels 1, 3 or 4, got " +
                                  std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c));
    data.assign(static_cast<std::size_t>(w) * h * c, 0);
  }
  bool empty() const { return data.empty(); }
  /// Throws ImageError starting with `what` unless the image is non-empty, has 1, 3 or 4
  /// channels and holds exactly width x height x channels bytes: the invariant every consumer relies on,
  /// checked where an image crosses a module boundary (image I/O, LocNet, the NAO client).
  void validate(const std::string& what = "image") const {
    if (width <= 0 || height <= 0 || (channels != 1 && channels != 3 && channels != 4))
      throw ImageError(what + ": width and height must be > 0 and channels 1, 3 or 4, got " +
                                  std::to_string(width) + "x" + std::to_string(height) + "x" + std::to_string(channels));
    if (data.size() != static_cast<std::size_t>(width) * height * channels)
      throw ImageError(what + ": holds " + std::to_string(data.size()) + " bytes, " + std::to_string(width) +
                                  "x" + std::to_string(height) + "x" + std::to_string(channels) + " needs " +
                                  std::to_string(static_cast<std::size_t>(width) * height * channels));
  }
  std::uint8_t* pixel(int x, int y) { return data.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
  const std::uint8_t* pixel(int x, int y) const {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * channels;
  }
};

}  // namespace anv1
