// Generated room patterns (see room_textures.hpp).
#include "room_textures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "anv1/core/angles.hpp"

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

// Diagonal stripes: the unit square crossed 3 times along (3, 1), cut into 7 bands of their own
// widths and shades; integer frequencies keep the pattern periodic.
double stripes(double x, double y) {
  const double s = 3 * x + y;
  const double t = s - std::floor(s);
  double edge = 0.0, total = 0.0;
  std::array<double, 7> width{};
  for (std::uint64_t k = 0; k < width.size(); ++k) total += width[k] = 0.4 + hash01(k, 11);
  for (std::uint64_t k = 0; k < width.size(); ++k) {
    edge += width[k] / total;
    if (t < edge) return 0.4 + 0.55 * hash01(k, 12);
  }
  return 0.4 + 0.55 * hash01(width.size() - 1, 12);
}

// Periodic value noise on an n x n lattice, smoothly interpolated.
double value_noise(double x, double y, int n, std::uint64_t salt) {
  const double fx = x * n, fy = y * n;
  const int i0 = static_cast<int>(std::floor(fx)), j0 = static_cast<int>(std::floor(fy));
  const double tx = fx - i0, ty = fy - j0;
  auto at = [&](int i, int j) {
    return hash01(static_cast<std::uint64_t>(((i % n) + n) % n) + salt * 1000,
                  static_cast<std::uint64_t>(((j % n) + n) % n));
  };
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const double a = at(i0, j0) + sx * (at(i0 + 1, j0) - at(i0, j0));
  const double b = at(i0, j0 + 1) + sx * (at(i0 + 1, j0 + 1) - at(i0, j0 + 1));
  return a + sy * (b - a);
}

// Clouds (stains, plaster): three octaves of value noise, soft dark and light regions, no edges.
double clouds(double x, double y) {
  const double v = 0.55 * value_noise(x, y, 3, 1) + 0.3 * value_noise(x, y, 6, 2) + 0.15 * value_noise(x, y, 12, 3);
  return 0.3 + 0.75 * v;
}

// Patches: framed rectangles of their own shades (pictures, cabinet doors, notice boards) on a light
// ground; a rectangle is tested at its wrapped offsets, so the pattern tiles.
double patches(double x, double y) {
  double v = 0.9;
  for (std::uint64_t k = 0; k < 6; ++k) {
    const double cx = hash01(k, 21), cy = hash01(k, 22);
    const double hw = 0.05 + 0.15 * hash01(k, 23), hh = 0.05 + 0.15 * hash01(k, 24);
    double dx = std::fabs(x - cx), dy = std::fabs(y - cy);
    dx = std::min(dx, 1 - dx);
    dy = std::min(dy, 1 - dy);
    if (dx > hw || dy > hh) continue;
    const bool frame = dx > hw - 0.015 || dy > hh - 0.015;
    v = frame ? 0.35 : 0.45 + 0.5 * hash01(k, 25);
  }
  return v;
}

// The generator of each generated pattern; null for MuJoCo's builtin ones and None. The one list of
// which patterns the library draws.
using Pattern = double (*)(double x, double y);
Pattern pattern_of(SurfaceTexture t) {
  switch (t) {
    case SurfaceTexture::Wood: return wood;
    case SurfaceTexture::Bricks: return bricks;
    case SurfaceTexture::Blobs: return blobs;
    case SurfaceTexture::Stripes: return stripes;
    case SurfaceTexture::Clouds: return clouds;
    case SurfaceTexture::Patches: return patches;
    default: return nullptr;
  }
}

}  // namespace

bool generated_room_texture(SurfaceTexture t) { return pattern_of(t) != nullptr; }

void fill_room_texture(SurfaceTexture t, int width, int height, std::uint8_t* rgb) {
  const Pattern pattern = pattern_of(t);
  if (!pattern) throw std::invalid_argument("fill_room_texture: not a generated pattern");
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = (i + 0.5) / width, y = (j + 0.5) / height;
      const auto b = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(pattern(x, y), 0.3, 1.0)));
      std::uint8_t* p = rgb + 3 * (static_cast<std::size_t>(j) * width + i);
      p[0] = p[1] = p[2] = b;
    }
}

}  // namespace anv1::head_detail
