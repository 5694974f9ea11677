// Camera faults on a rendered image (see anv1/env/camera_faults.hpp).
#include "anv1/env/camera_faults.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"

namespace anv1 {

void CameraFaults::validate() const {
  for (std::size_t k = 0; k < 3; ++k)
    require_in("CameraFaults.white_balance[" + std::to_string(k) + "]", white_balance[k], 0.5, 1.5);
  require_in("CameraFaults.exposure", exposure, 0.2, 4.0);
  require_in("CameraFaults.gamma", gamma, 0.4, 2.5);
  require_in("CameraFaults.blur_length", blur_length, 0, kMaxBlurLength);
  require_finite("CameraFaults.blur_angle", blur_angle);
  require_in("CameraFaults.noise_sigma", noise_sigma, 0.0, 64.0);
  require_in("CameraFaults.jpeg_quality", jpeg_quality, 0, 100);
}

void apply_camera_faults(const CameraFaults& f, Image& img) {
  f.validate();
  if (img.empty() || (img.channels != 1 && img.channels != 3) ||
      img.data.size() != static_cast<std::size_t>(img.width) * img.height * img.channels)
    throw std::invalid_argument("apply_camera_faults: a 1- or 3-channel image is needed");
  const int ch = img.channels;
  // Gains and gamma are per-value maps: one lookup table per channel.
  std::array<std::array<std::uint8_t, 256>, 3> lut{};
  for (int c = 0; c < 3; ++c) {
    const double gain = f.exposure * (ch == 3 ? f.white_balance[static_cast<std::size_t>(c)] : 1.0);
    for (int v = 0; v < 256; ++v) {
      const double x = std::clamp(gain * v / 255.0, 0.0, 1.0);
      lut[static_cast<std::size_t>(c)][static_cast<std::size_t>(v)] =
          static_cast<std::uint8_t>(std::lround(255.0 * std::pow(x, 1.0 / f.gamma)));
    }
  }
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = lut[i % static_cast<std::size_t>(ch)][img.data[i]];

  cv::Mat m(img.height, img.width, ch == 3 ? CV_8UC3 : CV_8UC1, img.data.data());
  if (f.blur_length > 1) {
    // A line of blur_length pixels through the kernel's centre, in the motion's direction.
    const int n = f.blur_length | 1;  // odd, so the line is centred
    cv::Mat k = cv::Mat::zeros(n, n, CV_32F);
    const double c = (n - 1) / 2.0, dx = std::cos(f.blur_angle), dy = std::sin(f.blur_angle);
    for (int s = 0; s < 4 * n; ++s) {
      const double t = -c + (2.0 * c) * s / (4 * n - 1);
      k.at<float>(static_cast<int>(std::lround(c + t * dy)), static_cast<int>(std::lround(c + t * dx))) = 1.0f;
    }
    k /= cv::sum(k)[0];
    cv::Mat out;
    cv::filter2D(m, out, -1, k, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    out.copyTo(m);
  }
  if (f.noise_sigma > 0) {
    Rng rng(derive_seed(f.noise_seed, {0x5e45}));
    for (auto& v : img.data)
      v = static_cast<std::uint8_t>(std::clamp(std::lround(v + f.noise_sigma * rng.normal()), 0L, 255L));
  }
  if (f.jpeg_quality > 0) {
    // OpenCV codes BGR: swap around the round trip so the chroma artefacts fall on the right channels.
    cv::Mat bgr;
    if (ch == 3) cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
    else bgr = m;
    std::vector<std::uint8_t> buf;
    cv::imencode(".jpg", bgr, buf, {cv::IMWRITE_JPEG_QUALITY, f.jpeg_quality});
    cv::Mat dec = cv::imdecode(buf, ch == 3 ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
    if (dec.empty() || dec.rows != img.height || dec.cols != img.width)
      throw std::runtime_error("apply_camera_faults: the JPEG round trip failed");
    if (ch == 3) cv::cvtColor(dec, m, cv::COLOR_BGR2RGB);
    else dec.copyTo(m);
  }
}

}  // namespace anv1
