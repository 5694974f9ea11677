// anv1::imageio: PNG round trips, what read_image refuses, and the one resize.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>
#include <string>

#include "anv1/core/files.hpp"
#include "anv1/imageio.hpp"
#include "support/temp_dir.hpp"

using anv1::Image;
using anv1::ImageError;
using anv1::test::TempDir;

namespace {

Image gradient(int w, int h, int c) {
  Image im(w, h, c);
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>((i * 37) % 251);
  return im;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ImageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageIo, PngRoundTripKeepsEveryPixelForOneThreeAndFourChannels) {
  TempDir t;
  for (int c : {1, 3, 4}) {
    const Image im = gradient(7, 5, c);
    anv1::write_png(im, t.path / "x.png");
    const Image back = anv1::read_image(t.path / "x.png");
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.channels, c);
    EXPECT_EQ(back.data, im.data) << c << " channels";
  }
}

TEST(ImageIo, ColourChannelsAreRgbInTheFile) {
  // A pure red pixel must decode as red: OpenCV's BGR order stays inside the module.
  Image red(1, 1, 3);
  red.data = {255, 0, 0};
  const std::string png = anv1::encode_png(red);
  const Image back = anv1::decode_image(png, "red");
  EXPECT_EQ(back.data, red.data);
}

TEST(ImageIo, ReadRefusesMissingFoldersFifosAndGarbageNamingTheFile) {
  TempDir t;
  EXPECT_NE(message_of([&] { anv1::read_image(t.path / "missing.png"); }).find("missing.png"), std::string::npos);
  EXPECT_NE(message_of([&] { anv1::read_image(t.path); }).find("is a folder"), std::string::npos);
  const auto fifo = t.path / "fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Never blocks: the FIFO is refused by its type before anything is read.
  EXPECT_NE(message_of([&] { anv1::read_image(fifo); }).find("not a regular file"), std::string::npos);
  anv1::atomic_write_file(t.path / "garbage.png", "not an image at all");
  EXPECT_NE(message_of([&] { anv1::read_image(t.path / "garbage.png"); }).find("cannot be decoded"), std::string::npos);
  anv1::atomic_write_file(t.path / "empty.png", "");
  EXPECT_NE(message_of([&] { anv1::read_image(t.path / "empty.png"); }).find("is empty"), std::string::npos);
}

TEST(ImageIo, WriteIntoAMissingFolderIsAnImageError) {
  TempDir t;
  const std::string m = message_of([&] { anv1::write_png(Image(2, 2, 3), t.path / "no" / "dir.png"); });
  EXPECT_NE(m.find("cannot write"), std::string::npos) << m;
}

TEST(ImageIo, AnImageThatBreaksItsInvariantIsRefusedAtTheBoundary) {
  Image bad(4, 4, 3);
  bad.data.resize(10);
  const std::string m = message_of([&] { anv1::encode_png(bad); });
  EXPECT_NE(m.find("holds 10 bytes"), std::string::npos) << m;
  EXPECT_THROW(anv1::resize_area(bad, 2, 2), ImageError);
}

TEST(ResizeArea, WholeFactorsAverageEachBlock) {
  Image in(4, 2, 3);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 2; ++y) in.pixel(x, y)[0] = static_cast<std::uint8_t>(x < 2 ? 10 * (x + y) : 100);
  const Image out = anv1::resize_area(in, 2, 1);
  EXPECT_EQ(out.pixel(0, 0)[0], 10);  // (0 + 10 + 10 + 20) / 4
  EXPECT_EQ(out.pixel(1, 0)[0], 100);
  EXPECT_EQ(out.channels, 3);
  EXPECT_THROW(anv1::resize_area(in, 0, 1), ImageError);
}

TEST(ResizeArea, SameSizeIsTheSameImage) {
  const Image in = gradient(6, 4, 3);
  EXPECT_EQ(anv1::resize_area(in, 6, 4).data, in.data);
}

TEST(Enlarge, EachPixelBecomesABlock) {
  const Image in = gradient(2, 2, 1);
  const Image big = anv1::enlarge(in, 3);
  ASSERT_EQ(big.width, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) EXPECT_EQ(big.pixel(x, y)[0], in.pixel(x / 3, y / 3)[0]);
}

TEST(ToRgb, GrayIsRepeatedAndAlphaDropped) {
  Image g(1, 1, 1);
  g.data = {42};
  EXPECT_EQ(anv1::to_rgb(g).data, (std::vector<std::uint8_t>{42, 42, 42}));
  Image a(1, 1, 4);
  a.data = {1, 2, 3, 4};
  EXPECT_EQ(anv1::to_rgb(a).data, (std::vector<std::uint8_t>{1, 2, 3}));
}
