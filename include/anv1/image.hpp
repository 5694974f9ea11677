#pragma once
/// \file A small image type of ours, so that public headers need no OpenCV or MuJoCo type.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace anv1 {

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
  std::uint8_t* pixel(int x, int y) { return data.data() + (static_cast<std::size_t>(y) * width + x) * channels; }
  const std::uint8_t* pixel(int x, int y) const {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * channels;
  }
};

}  // namespace anv1
