// The dataset's contact sheet: a grid of images with a label under each, drawn with OpenCV.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "anv1/core/validate.hpp"
#include "anv1/env/head_dataset.hpp"
#include "anv1/imageio.hpp"

namespace anv1 {

Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels, int columns,
                    int scale) {
  if (images.empty()) throw std::invalid_argument("contact_sheet: images must not be empty");
  if (labels.size() != images.size()) throw std::invalid_argument("contact_sheet: one label per image");
  require_at_least("contact_sheet.columns", columns, 1);
  require_in("contact_sheet.scale", scale, 1, 8);
  const int tw = images[0].width * scale, th = images[0].height * scale, label_h = 16, pad = 4;
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  cv::Mat sheet(rows * (th + label_h + pad) + pad, cols * (tw + pad) + pad, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    const Image& im = images[static_cast<std::size_t>(i)];
    im.validate("contact_sheet: image " + std::to_string(i));  // its buffer is wrapped below
    if (im.width * scale != tw || im.height * scale != th || im.channels != 3)
      throw std::invalid_argument("contact_sheet: images must share one size and be RGB");
    const Image enlarged = enlarge(im, scale);
    cv::Mat big(th, tw, CV_8UC3, const_cast<std::uint8_t*>(enlarged.data.data()));
    const int x = pad + (i % cols) * (tw + pad), y = pad + (i / cols) * (th + label_h + pad);
    big.copyTo(sheet(cv::Rect(x, y, tw, th)));
    // The 3x3 grid, faintly, so a reader can check the label.
    for (int k = 1; k < 3; ++k) {
      cv::line(sheet, {x + k * tw / 3, y}, {x + k * tw / 3, y + th - 1}, cv::Scalar(255, 255, 255), 1);
      cv::line(sheet, {x, y + k * th / 3}, {x + tw - 1, y + k * th / 3}, cv::Scalar(255, 255, 255), 1);
    }
    cv::putText(sheet, labels[static_cast<std::size_t>(i)], {x, y + th + 12}, cv::FONT_HERSHEY_PLAIN, 0.7,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  Image out(sheet.cols, sheet.rows, 3);
  std::memcpy(out.data.data(), sheet.data, out.data.size());
  return out;
}

}  // namespace anv1
