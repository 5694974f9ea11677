// Camera faults: each one moves the image in its documented direction, the defaults change nothing,
// the noise is fixed by its seed, and bad settings are named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "anv1/core/validate.hpp"
#include "anv1/env/camera_faults.hpp"

namespace {

using anv1::CameraFaults;
using anv1::Image;

// A mid-grey image with a vertical bar pattern (columns alternate every 4 pixels) and a colour tilt.
Image test_image() {
  Image im(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      const int base = (x / 4) % 2 ? 150 : 90;
      p[0] = static_cast<std::uint8_t>(base + 10);
      p[1] = static_cast<std::uint8_t>(base);
      p[2] = static_cast<std::uint8_t>(base - 10);
    }
  return im;
}

double channel_mean(const Image& im, int c) {
  double s = 0;
  for (std::size_t i = static_cast<std::size_t>(c); i < im.data.size(); i += 3) s += im.data[i];
  return s / (im.data.size() / 3);
}

// Mean |difference| between horizontal neighbours (the bars' edges) and vertical ones.
double horizontal_activity(const Image& im) {
  double s = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 1; x < im.width; ++x) s += std::abs(im.pixel(x, y)[1] - im.pixel(x - 1, y)[1]);
  return s / (im.height * (im.width - 1));
}

Image faulted(const CameraFaults& f, Image im = test_image()) {
  anv1::apply_camera_faults(f, im);
  return im;
}

TEST(CameraFaults, DefaultsChangeNothing) { EXPECT_EQ(faulted(CameraFaults{}).data, test_image().data); }

TEST(CameraFaults, ExposureDarkensOrBrightens) {
  const double m = channel_mean(test_image(), 1);
  CameraFaults under, over;
  under.exposure = 0.5;
  over.exposure = 2.0;
  EXPECT_NEAR(channel_mean(faulted(under), 1), 0.5 * m, 1.0);
  EXPECT_GT(channel_mean(faulted(over), 1), 1.6 * m);
  // Over-exposure clips: a 4x gain saturates every pixel of this image.
  over.exposure = 4.0;
  EXPECT_EQ(channel_mean(faulted(over), 0), 255.0);
}

TEST(CameraFaults, WhiteBalanceCastsTheChannels) {
  CameraFaults f;
  f.white_balance = {1.3, 1.0, 0.7};
  const Image a = test_image(), b = faulted(f);
  EXPECT_GT(channel_mean(b, 0), channel_mean(a, 0) * 1.25);
  EXPECT_NEAR(channel_mean(b, 1), channel_mean(a, 1), 0.5);
  EXPECT_LT(channel_mean(b, 2), channel_mean(a, 2) * 0.75);
}

TEST(CameraFaults, GammaAboveOneBrightensMidTones) {
  CameraFaults up, down;
  up.gamma = 2.0;
  down.gamma = 0.5;
  const double m = channel_mean(test_image(), 1);
  EXPECT_GT(channel_mean(faulted(up), 1), m + 30);
  EXPECT_LT(channel_mean(faulted(down), 1), m - 30);
}

TEST(CameraFaults, MotionBlurSmearsAlongItsDirection) {
  CameraFaults across, along;
  across.blur_length = 9;  // horizontal: across the vertical bars
  along.blur_length = 9;
  along.blur_angle = 1.5707963267948966;  // vertical: along the bars, which it leaves alone
  const double a = horizontal_activity(test_image());
  EXPECT_LT(horizontal_activity(faulted(across)), 0.6 * a);
  EXPECT_NEAR(horizontal_activity(faulted(along)), a, 0.05 * a);
}

TEST(CameraFaults, NoiseIsSeededAndOfTheGivenSize) {
  CameraFaults f;
  f.noise_sigma = 10.0;
  f.noise_seed = 3;
  const Image a = faulted(f), b = faulted(f);
  EXPECT_EQ(a.data, b.data);
  f.noise_seed = 4;
  EXPECT_NE(faulted(f).data, a.data);
  const Image clean = test_image();
  double s2 = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) s2 += std::pow(a.data[i] - clean.data[i], 2);
  EXPECT_NEAR(std::sqrt(s2 / a.data.size()), 10.0, 1.0);
}

TEST(CameraFaults, JpegAddsArtefactsThatGrowAsQualityFalls) {
  auto error = [](int quality) {
    CameraFaults f;
    f.jpeg_quality = quality;
    const Image a = faulted(f), clean = test_image();
    double s = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) s += std::abs(a.data[i] - clean.data[i]);
    return s / a.data.size();
  };
  EXPECT_GT(error(10), 0.5);
  EXPECT_GT(error(10), 2 * error(95));
}

TEST(CameraFaults, GrayImagesTakeTheFaultsToo) {
  Image g(16, 16, 1);
  for (auto& v : g.data) v = 100;
  CameraFaults f;
  f.exposure = 0.5;
  f.white_balance = {1.5, 1.5, 1.5};  // ignored: one channel has no balance
  anv1::apply_camera_faults(f, g);
  EXPECT_EQ(g.data[0], 50);
}

TEST(CameraFaults, InvalidFieldsAreNamed) {
  CameraFaults f;
  f.gamma = 3.0;
  try {
    f.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "CameraFaults.gamma must be in [0.4, 2.5], got 3");
  }
  f = CameraFaults{};
  f.jpeg_quality = 101;
  EXPECT_THROW(f.validate(), anv1::ConfigError);
  Image im = test_image();
  EXPECT_THROW(anv1::apply_camera_faults(f, im), anv1::ConfigError);
  EXPECT_EQ(im.data, test_image().data);
}

}  // namespace
