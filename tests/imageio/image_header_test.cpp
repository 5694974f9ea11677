// The pixel bound read from a file's header (image_header_size) and what decode_image refuses before
// or after decoding: a file that declares more than kMaxImagePixels, a JPEG cut short.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "anv1/imageio.hpp"
#include "support/image_files.hpp"

using anv1::ImageError;
using anv1::test::png_declaring;

namespace {

// `ext` bytes of a w x h noisy colour image, from OpenCV's encoder ("" when it has no such codec).
std::string encoded(const std::string& ext, int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  cv::randu(m, 0, 255);
  std::vector<unsigned char> buf;
  try {
    if (!cv::imencode(ext, m, buf)) return "";
  } catch (const cv::Exception&) {
    return "";
  }
  return std::string(buf.begin(), buf.end());
}

std::uint64_t width_of(const std::string& bytes) { return anv1::image_header_size(bytes).value().first; }
std::uint64_t height_of(const std::string& bytes) { return anv1::image_header_size(bytes).value().second; }

std::string message_of(const std::string& bytes) {
  try {
    (void)anv1::decode_image(bytes, "image 'x'");
  } catch (const ImageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageHeader, ReadsTheSizeOfEveryFormatItKnows) {
  for (const char* ext : {".png", ".jpg", ".bmp", ".ppm", ".webp"}) {
    const std::string b = encoded(ext, 37, 21);
    if (b.empty() && std::string(ext) == ".webp") continue;  // an OpenCV built without libwebp
    ASSERT_FALSE(b.empty()) << ext;
    EXPECT_EQ(width_of(b), 37u) << ext;
    EXPECT_EQ(height_of(b), 21u) << ext;
  }
}

TEST(ImageHeader, IsEmptyForOtherBytesAndHeadersCutShort) {
  EXPECT_FALSE(anv1::image_header_size("not an image"));
  EXPECT_FALSE(anv1::image_header_size(""));
  const std::string png = encoded(".png", 5, 5), jpg = encoded(".jpg", 5, 5);
  EXPECT_FALSE(anv1::image_header_size(png.substr(0, 20)));
  EXPECT_FALSE(anv1::image_header_size(jpg.substr(0, 6)));
}

TEST(DecodeImage, AFileDeclaringTooManyPixelsIsRefusedBeforeDecoding) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(message_of(png_declaring(30000, 30000)),
            "image 'x' is 30000x30000 pixels, more than the 67108864 (8192 x 8192) an image may have");
  // Refused from the header: no 900 MB decode.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
  EXPECT_NE(message_of(png_declaring(8193, 8192)).find("more than the 67108864"), std::string::npos);
  // At the bound the header passes (this one then fails to decode: it holds no pixels).
  EXPECT_EQ(message_of(png_declaring(8192, 8192)).find("more than"), std::string::npos);
}

TEST(DecodeImage, AJpegCutShortIsRefusedAsAPngCutShortIs) {
  const std::string jpg = encoded(".jpg", 64, 64), png = encoded(".png", 64, 64);
  EXPECT_EQ(anv1::decode_image(jpg, "image 'x'").width, 64);
  EXPECT_NE(message_of(jpg.substr(0, jpg.size() / 2)).find("image 'x' is cut short (a JPEG without its end-of-image marker)"),
            std::string::npos)
      << message_of(jpg.substr(0, jpg.size() / 2));
  EXPECT_NE(message_of(png.substr(0, png.size() / 2)), "");
}
