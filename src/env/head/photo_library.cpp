// Real photographs for photo scenes (see anv1/env/photo_library.hpp).
#include "anv1/env/photo_library.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "anv1/env/head_scene.hpp"
#include "anv1/imageio.hpp"

namespace anv1 {

namespace {

bool photo_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// The image's pixels as an OpenCV matrix, sharing them (as imageio's own view does; neither is public).
cv::Mat view(const Image& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
}

}  // namespace

std::shared_ptr<const PhotoLibrary> PhotoLibrary::load(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  const std::string where = "images: '" + folder.string() + "'";
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw std::invalid_argument(where + " is not a folder");
  std::vector<fs::path> files;
  for (fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && photo_file(it->path())) {
      files.push_back(it->path());
      if (files.size() > kMaxLibraryPhotos)
        throw std::invalid_argument(where + " holds more than " + std::to_string(kMaxLibraryPhotos) +
                                    " images; give a folder with fewer");
    }
  }
  if (ec) throw std::invalid_argument(where + " cannot be listed: " + ec.message());
  if (files.empty()) throw std::invalid_argument(where + " holds no .png, .jpg or .jpeg file");
  std::sort(files.begin(), files.end());
  std::shared_ptr<PhotoLibrary> lib(new PhotoLibrary());
  for (const fs::path& f : files) {
    Image rgb;
    try {
      rgb = to_rgb(read_image(f));
    } catch (const ImageError& e) {
      throw std::invalid_argument(std::string("images: ") + e.what());
    }
    if (rgb.width < 16 || rgb.height < 16)
      throw std::invalid_argument("images: '" + f.string() + "' is " + std::to_string(rgb.width) + "x" +
                                  std::to_string(rgb.height) + "; photos must be at least 16 pixels on a side");
    const int longest = std::max(rgb.width, rgb.height);
    if (longest > kMaxLibraryPhotoSide) {
      const double k = static_cast<double>(kMaxLibraryPhotoSide) / longest;
      rgb = resize_area(rgb, std::max(16, static_cast<int>(std::lround(rgb.width * k))),
                        std::max(16, static_cast<int>(std::lround(rgb.height * k))));
    }
    lib->names_.push_back(f.lexically_relative(folder).generic_string());
    lib->photos_.push_back(std::move(rgb));
  }
  return lib;
}

std::shared_ptr<const Image> photo_texture(const PhotoLibrary& lib, Rng& rng, PhotoUse use) {
  const Image& src = lib.photo(static_cast<std::size_t>(rng.below(lib.size())));
  const int shorter = std::min(src.width, src.height);
  const int side = std::max(8, static_cast<int>(std::lround(shorter * rng.uniform(0.35, 1.0))));
  const int x0 = static_cast<int>(rng.below(static_cast<std::uint64_t>(src.width - side + 1)));
  const int y0 = static_cast<int>(rng.below(static_cast<std::uint64_t>(src.height - side + 1)));
  const bool mirror = rng.bernoulli(0.5);
  Image crop(side, side, 3);
  const cv::Mat window = view(src)(cv::Rect(x0, y0, side, side));
  cv::Mat into = view(crop);
  if (mirror) cv::flip(window, into, 1);
  else window.copyTo(into);
  auto out = std::make_shared<Image>(resize_area(crop, kPhotoTextureSide, kPhotoTextureSide));
  cv::Mat m = view(*out);
  if (use == PhotoUse::Surface) {
    cv::Mat hsv;
    cv::cvtColor(m, hsv, cv::COLOR_RGB2HSV);
    const auto cap = static_cast<std::uint8_t>(std::floor(255.0 * kSurfaceSaturationCap));
    for (int y = 0; y < hsv.rows; ++y)
      for (int x = 0; x < hsv.cols; ++x) {
        std::uint8_t& s = hsv.at<cv::Vec3b>(y, x)[1];
        s = std::min(s, cap);
      }
    cv::cvtColor(hsv, m, cv::COLOR_HSV2RGB);
  } else {
    cv::Mat gray;
    cv::cvtColor(m, gray, cv::COLOR_RGB2GRAY);
    for (int y = 0; y < gray.rows; ++y)
      for (int x = 0; x < gray.cols; ++x) {
        const auto v = static_cast<std::uint8_t>(140 + (gray.at<std::uint8_t>(y, x) * 115 + 127) / 255);
        cv::Vec3b& p = m.at<cv::Vec3b>(y, x);
        p[0] = p[1] = p[2] = v;
      }
  }
  return out;
}

}  // namespace anv1
