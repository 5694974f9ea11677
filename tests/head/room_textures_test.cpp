// The room patterns the library generates (src/env/head/room_textures.hpp): grey levels in range,
// seamless when repeated, distinct from each other, a pure function of their arguments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "../../src/env/head/room_textures.hpp"

using anv1::SurfaceTexture;
using anv1::head_detail::fill_room_texture;
using anv1::head_detail::generated_room_texture;

namespace {

constexpr int kSide = 128;

std::vector<std::uint8_t> pattern(SurfaceTexture t) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(kSide) * kSide * 3);
  fill_room_texture(t, kSide, kSide, rgb.data());
  return rgb;
}

int grey(const std::vector<std::uint8_t>& rgb, int i, int j) {
  return rgb[3 * (static_cast<std::size_t>(j) * kSide + static_cast<std::size_t>(i))];
}

// Mean |difference| between column a and column b (or rows, when `rows`).
double line_difference(const std::vector<std::uint8_t>& rgb, int a, int b, bool rows) {
  double sum = 0;
  for (int k = 0; k < kSide; ++k)
    sum += std::abs(rows ? grey(rgb, k, a) - grey(rgb, k, b) : grey(rgb, a, k) - grey(rgb, b, k));
  return sum / kSide;
}

std::vector<SurfaceTexture> generated() {
  std::vector<SurfaceTexture> out;
  for (int t = 1; t < anv1::kNumSurfaceTextures; ++t)
    if (generated_room_texture(static_cast<SurfaceTexture>(t))) out.push_back(static_cast<SurfaceTexture>(t));
  return out;
}

}  // namespace

TEST(RoomTextures, TheGeneratedPatternsAreWoodToPatches) {
  const std::vector<SurfaceTexture> want = {SurfaceTexture::Wood,    SurfaceTexture::Bricks, SurfaceTexture::Blobs,
                                            SurfaceTexture::Stripes, SurfaceTexture::Clouds, SurfaceTexture::Patches};
  EXPECT_EQ(generated(), want);
}

TEST(RoomTextures, EachIsGreyWithinRangeAndVaries) {
  for (SurfaceTexture t : generated()) {
    const auto rgb = pattern(t);
    int lo = 255, hi = 0;
    for (std::size_t p = 0; p < rgb.size(); p += 3) {
      ASSERT_EQ(rgb[p], rgb[p + 1]) << anv1::surface_texture_name(t);
      ASSERT_EQ(rgb[p], rgb[p + 2]) << anv1::surface_texture_name(t);
      lo = std::min<int>(lo, rgb[p]);
      hi = std::max<int>(hi, rgb[p]);
    }
    EXPECT_GE(lo, 76) << anv1::surface_texture_name(t);  // 0.3 of 255
    EXPECT_GT(hi - lo, 60) << anv1::surface_texture_name(t) << ": a pattern, not a shade";
  }
}

// Repeats tile without seams: across the wrap (last line to first) the pattern changes no more than
// between the neighbouring lines inside it.
TEST(RoomTextures, EachTilesWithoutASeam) {
  for (SurfaceTexture t : generated()) {
    const auto rgb = pattern(t);
    for (bool rows : {false, true}) {
      double inside = 0;
      for (int k = 0; k + 1 < kSide; ++k) inside = std::max(inside, line_difference(rgb, k, k + 1, rows));
      EXPECT_LE(line_difference(rgb, kSide - 1, 0, rows), inside + 1e-9)
          << anv1::surface_texture_name(t) << (rows ? " rows" : " columns");
    }
  }
}

TEST(RoomTextures, PatternsDifferAndRepeatExactly) {
  const auto all = generated();
  for (std::size_t a = 0; a < all.size(); ++a) {
    EXPECT_EQ(pattern(all[a]), pattern(all[a])) << anv1::surface_texture_name(all[a]);
    for (std::size_t b = a + 1; b < all.size(); ++b) EXPECT_NE(pattern(all[a]), pattern(all[b]));
  }
}

TEST(RoomTextures, ABuiltinPatternIsRefused) {
  std::vector<std::uint8_t> rgb(3 * 4 * 4);
  EXPECT_THROW(fill_room_texture(SurfaceTexture::Checker, 4, 4, rgb.data()), std::invalid_argument);
}
