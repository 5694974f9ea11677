// Generated room patterns (see room_textures.hpp).
#include "room_textures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "pi.hpp"

namespace anv1::head_detail {

namespace {

// A fixed hash of integer coordinates to [0, 1): the patterns must not change between runs.
double hash01(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull);
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 29;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

// Wood grain: rings bent by two slow waves, with a fine random streak per column band.
double wood(double x, double y) {
  const double bend = 0.45 * std::sin(2 * kPi * y) + 0.2 * std::sin(2 * kPi * (2 * y + x));
  const double ring = 0.5 + 0.5 * std::sin(2 * kPi * (5 * x + bend));
  const double streak = hash01(static_cast<std::uint64_t>(x * 64), 7) * 0.12;
  return 0.55 + 0.35 * std::pow(ring, 3.0) + streak;
}

// Bricks: 4 rows of 2 bricks, alternate rows shifted half a brick, darker mortar, each brick its own shade.
double bricks(double x, double y) {
  const int row = static_cast<int>(y * 4);
  const double shifted = x + (row % 2 ? 0.25 : 0.0);
  const double bx = shifted * 2 - std::floor(shifted * 2), by = y * 4 - row;
  if (bx < 0.04 || by < 0.08) return 0.35;
  const auto brick = static_cast<std::uint64_t>(std::floor(shifted * 2)) % 2;
  return 0.65 + 0.3 * hash01(static_cast<std::uint64_t>(row), brick);
}

// Poster-like blobs: a few hard-edged discs and one soft spot of different shades on a light ground;
// distances wrap around, so the pattern tiles.
double blobs(double x, double y) {
  double v = 0.92;
  for (std::uint64_t k = 0; k < 7; ++k) {
    const double cx = hash01(k, 1), cy = hash01(k, 2), r = 0.08 + 0.14 * hash01(k, 3);
    double dx = std::fabs(x - cx), dy = std::fabs(y - cy);
    dx = std::min(dx, 1 - dx);
    dy = std::min(dy, 1 - dy);
    const double d = std::sqrt(dx * dx + dy * dy);
    if (k == 6) v *= 1.0 - 0.4 * std::exp(-d * d / (2 * r * r));
    else if (d < r) v = 0.3 + 0.6 * hash01(k, 4);
  }
  return v;
}

}  // namespace

bool generated_room_texture(SurfaceTexture t) {
  return t == SurfaceTexture::Wood || t == SurfaceTexture::Bricks || t == SurfaceTexture::Blobs;
}

void fill_room_texture(SurfaceTexture t, int width, int height, std::uint8_t* rgb) {
  if (!generated_room_texture(t)) throw std::invalid_argument("fill_room_texture: not a generated pattern");
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = (i + 0.5) / width, y = (j + 0.5) / height;
      const double g = t == SurfaceTexture::Wood ? wood(x, y) : t == SurfaceTexture::Bricks ? bricks(x, y) : blobs(x, y);
      const auto b = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(g, 0.3, 1.0)));
      std::uint8_t* p = rgb + 3 * (static_cast<std::size_t>(j) * width + i);
      p[0] = p[1] = p[2] = b;
    }
}

}  // namespace anv1::head_detail
