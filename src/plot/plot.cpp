#include "anv1/plot.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "anv1/imageio.hpp"

namespace anv1::plot {
namespace {

cv::Scalar bgr(const Rgb& c) { return {static_cast<double>(c[2]), static_cast<double>(c[1]), static_cast<double>(c[0])}; }
const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kWhite(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Charts are drawn in BGR (OpenCV's order) and written through imageio, which takes RGB.
void write_chart(const cv::Mat& bgr, const std::string& path) {
  Image rgb(bgr.cols, bgr.rows, 3);
  cv::Mat view(bgr.rows, bgr.cols, CV_8UC3, rgb.data.data());
  cv::cvtColor(bgr, view, cv::COLOR_BGR2RGB);
  write_png(rgb, path);
}

std::string fmt(double v) {
  char buf[32];
  double a = std::abs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-2)) std::snprintf(buf, sizeof buf, "%.1e", v);
  else if (a >= 100 || v == std::round(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// "Nice" tick step (1, 2, 5 x 10^k) for about n ticks over span.
double nice_step(double span, int n) {
  double raw = span / std::max(1, n);
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45, int thick = 1,
          const cv::Scalar& col = kInk) {
  cv::putText(img, s, at, kFont, scale, col, thick, cv::LINE_AA);
}
int text_width(const std::string& s, double scale = 0.45, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base).width;
}

void vertical_label(cv::Mat& img, const std::string& s, cv::Point center) {
  int w = text_width(s) + 4;
  cv::Mat t(18, w, CV_8UC3, kWhite);
  text(t, s, {2, 13});
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  int x = std::clamp(center.x - r.cols / 2, 0, img.cols - r.cols);
  int y = std::clamp(center.y - r.rows / 2, 0, img.rows - r.rows);
  r.copyTo(img(cv::Rect(x, y, r.cols, r.rows)));
}

struct Frame {
  cv::Rect area;
  double x0, x1, y0, y1;
  bool log_y;
  double ty(double v) const { return log_y ? std::log10(std::max(v, 1e-12)) : v; }
  cv::Point map(double x, double y) const {
    double fx = (x - x0) / (x1 - x0), fy = (ty(y) - y0) / (y1 - y0);
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
};

void axes(cv::Mat& img, const Frame& f, const std::string& title, const std::string& xl, const std::string& yl,
          bool x_ticks) {
  text(img, title, {f.area.x, 24}, 0.6, 1);
  if (x_ticks) {
    double step = nice_step(f.x1 - f.x0, 8);
    for (double x = std::ceil(f.x0 / step) * step; x <= f.x1 + 1e-9; x += step) {
      cv::Point p = f.map(x, 0);
      cv::line(img, {p.x, f.area.y}, {p.x, f.area.y + f.area.height}, kGrid, 1);
      std::string s = fmt(x);
      text(img, s, {p.x - text_width(s) / 2, f.area.y + f.area.height + 18});
    }
  }
  if (f.log_y) {
    for (double e = std::floor(f.y0); e <= f.y1 + 1e-9; e += 1) {
      int py = f.area.y + f.area.height - static_cast<int>(std::lround((e - f.y0) / (f.y1 - f.y0) * f.area.height));
      if (py < f.area.y - 1) continue;
      cv::line(img, {f.area.x, py}, {f.area.x + f.area.width, py}, kGrid, 1);
      std::string s = fmt(std::pow(10.0, e));
      text(img, s, {f.area.x - text_width(s) - 6, py + 5});
    }
  } else {
    double step = nice_step(f.y1 - f.y0, 6);
    for (double y = std::ceil(f.y0 / step) * step; y <= f.y1 + 1e-9; y += step) {
      cv::Point p = f.map(f.x0, y);
      cv::line(img, {f.area.x, p.y}, {f.area.x + f.area.width, p.y}, kGrid, 1);
      std::string s = fmt(y);
      text(img, s, {f.area.x - text_width(s) - 6, p.y + 5});
    }
  }
  cv::rectangle(img, f.area, kInk, 1);
  text(img, xl, {f.area.x + f.area.width / 2 - text_width(xl) / 2, img.rows - 10});
  vertical_label(img, yl, {14, f.area.y + f.area.height / 2});
}

}  // namespace

Rgb palette(int i) {
  static const Rgb p[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {255, 127, 14},
                          {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
  return p[static_cast<std::size_t>(((i % 8) + 8) % 8)];
}

void save(const LineChart& c, const std::string& path) {
  if (c.width < 200 || c.height < 150) throw std::invalid_argument("LineChart: width/height too small");
  cv::Mat img(c.height, c.width, CV_8UC3, kWhite);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto ty = [&](double v) { return c.log_y ? std::log10(std::max(v, 1e-12)) : v; };
  for (const auto& s : c.series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("LineChart: series '" + s.label + "' x/y lengths differ");
    if ((!s.lo.empty() && s.lo.size() != s.y.size()) || (!s.hi.empty() && s.hi.size() != s.y.size()))
      throw std::invalid_argument("LineChart: series '" + s.label + "' band length differs from y");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      double lo = s.lo.empty() ? s.y[i] : s.lo[i], hi = s.hi.empty() ? s.y[i] : s.hi[i];
      y0 = std::min(y0, ty(std::min(lo, s.y[i])));
      y1 = std::max(y1, ty(std::max(hi, s.y[i])));
    }
  }
  for (const Marker& m : c.markers) {
    if (!std::isfinite(m.x)) throw std::invalid_argument("LineChart: marker '" + m.label + "' has a non-finite x");
    if (std::isfinite(x0)) x0 = std::min(x0, m.x), x1 = std::max(x1, m.x);
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 <= x0) x1 = x0 + 1;
  if (!c.log_y) y0 = std::min(y0, 0.0);
  if (y1 <= y0) y1 = y0 + 1;
  if (c.log_y) y0 = std::floor(y0), y1 = std::ceil(y1 + 1e-9);
  else y1 += 0.05 * (y1 - y0);
  Frame f{{80, 40, c.width - 80 - 170, c.height - 40 - 50}, x0, x1, y0, y1, c.log_y};
  axes(img, f, c.title, c.xlabel, c.ylabel, true);
  cv::Mat overlay = img.clone();
  for (const auto& s : c.series) {
    if (s.lo.empty() || s.hi.empty()) continue;
    std::vector<cv::Point> poly;
    for (std::size_t i = 0; i < s.x.size(); ++i) poly.push_back(f.map(s.x[i], s.hi[i]));
    for (std::size_t i = s.x.size(); i-- > 0;) poly.push_back(f.map(s.x[i], s.lo[i]));
    if (poly.size() >= 3) cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, bgr(s.color), cv::LINE_AA);
  }
  cv::addWeighted(overlay, 0.25, img, 0.75, 0, img);
  for (std::size_t k = 0; k < c.markers.size(); ++k) {
    const int px = f.map(c.markers[k].x, f.y0).x;
    for (int y = f.area.y; y < f.area.y + f.area.height; y += 10)
      cv::line(img, {px, y}, {px, std::min(y + 5, f.area.y + f.area.height)}, kInk, 1);
    // Labels alternate between two heights so that close markers stay readable.
    text(img, c.markers[k].label, {px + 3, f.area.y + 14 + static_cast<int>(k % 2) * 14}, 0.4);
  }
  for (const auto& s : c.series)
    for (std::size_t i = 1; i < s.x.size(); ++i)
      cv::line(img, f.map(s.x[i - 1], s.y[i - 1]), f.map(s.x[i], s.y[i]), bgr(s.color), 2, cv::LINE_AA);
  int ly = f.area.y + 10;
  for (const auto& s : c.series) {
    int lx = f.area.x + f.area.width + 14;
    cv::line(img, {lx, ly}, {lx + 24, ly}, bgr(s.color), 3, cv::LINE_AA);
    text(img, s.label, {lx + 30, ly + 5});
    ly += 22;
  }
  write_chart(img, path);
}

void save(const BarChart& c, const std::string& path) {
  if (c.labels.size() != c.values.size()) throw std::invalid_argument("BarChart: labels and values differ in length");
  if (!c.colors.empty() && c.colors.size() != c.values.size())
    throw std::invalid_argument("BarChart: colors must be empty or one per bar");
  cv::Mat img(c.height, c.width, CV_8UC3, kWhite);
  double top = std::max(1.0, c.reference);
  for (double v : c.values)
    if (std::isfinite(v)) top = std::max(top, v);
  top *= 1.1;
  const int n = std::max<int>(1, static_cast<int>(c.values.size()));
  Frame f{{80, 40, c.width - 110, c.height - 40 - 70}, 0, static_cast<double>(n), 0, top, false};
  axes(img, f, c.title, "", c.ylabel, false);
  const double slot = static_cast<double>(f.area.width) / n;
  for (int i = 0; i < static_cast<int>(c.values.size()); ++i) {
    const double v = c.values[static_cast<std::size_t>(i)];
    cv::Point a = f.map(i + 0.15, 0), b = f.map(i + 0.85, std::isfinite(v) ? v : 0);
    Rgb col = c.colors.empty() ? palette(0) : c.colors[static_cast<std::size_t>(i)];
    cv::rectangle(img, cv::Rect(cv::Point(a.x, b.y), cv::Point(b.x, a.y)), bgr(col), cv::FILLED);
    std::string vs = std::isfinite(v) ? fmt(v) : "n/a";
    text(img, vs, {a.x + (b.x - a.x) / 2 - text_width(vs) / 2, b.y - 5});
    const std::string& l = c.labels[static_cast<std::size_t>(i)];
    double scale = std::min(0.45, 0.45 * (slot - 4) / std::max(1, text_width(l)));
    text(img, l, {f.area.x + static_cast<int>(slot * (i + 0.5)) - text_width(l, scale) / 2, f.area.y + f.area.height + 20}, scale);
  }
  if (c.reference >= 0) {
    cv::Point p = f.map(0, c.reference);
    for (int x = f.area.x; x < f.area.x + f.area.width; x += 12)
      cv::line(img, {x, p.y}, {std::min(x + 6, f.area.x + f.area.width), p.y}, bgr(palette(1)), 2);
    text(img, c.reference_label, {f.area.x + f.area.width - text_width(c.reference_label) - 4, p.y - 6}, 0.45, 1,
         bgr(palette(1)));
  }
  write_chart(img, path);
}

Image render(const ConfusionChart& c) {
  if (c.cell_px < 24 || c.cell_px > 200)
    throw std::invalid_argument("ConfusionChart.cell_px must be in 24..200, got " + std::to_string(c.cell_px));
  const int rows = static_cast<int>(c.counts.size());
  const int cols = rows ? static_cast<int>(c.counts[0].size()) : 0;
  if (rows == 0 || cols == 0) throw std::invalid_argument("ConfusionChart.counts must not be empty");
  if (static_cast<int>(c.row_labels.size()) != rows || static_cast<int>(c.col_labels.size()) != cols ||
      static_cast<int>(c.row_values.size()) != rows)
    throw std::invalid_argument("ConfusionChart: one row label and row value per row, one column label per column");
  for (const auto& r : c.counts) {
    if (static_cast<int>(r.size()) != cols) throw std::invalid_argument("ConfusionChart.counts has ragged rows");
    for (long v : r)
      if (v < 0) throw std::invalid_argument("ConfusionChart.counts must be >= 0, got " + std::to_string(v));
  }
  const int cell_px = c.cell_px;
  const int left = cell_px * 3, top = cell_px + cell_px / 2 + 24, right = cell_px * 2;
  const int w = left + cols * cell_px + right, h = top + rows * cell_px + cell_px;
  cv::Mat img(h, w, CV_8UC3, kWhite);  // drawn in RGB order: the result is an anv1::Image
  const double fs = cell_px / 110.0;
  auto label = [&](const std::string& s, int x, int y, double scale, cv::Scalar colour, bool centre) {
    int base = 0;
    cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
    cv::Point org = centre ? cv::Point(x - sz.width / 2, y + sz.height / 2) : cv::Point(x, y + sz.height / 2);
    cv::putText(img, s, org, kFont, scale, colour, 1, cv::LINE_AA);
  };
  const cv::Scalar black(0, 0, 0), grey(60, 60, 60);
  label(c.title, 8, 16, fs * 1.2, black, false);
  label("predicted", left + cols * cell_px / 2, 40, fs * 1.1, grey, true);
  label("true", 8, top - 12, fs * 1.1, grey, false);
  label(c.value_label, left + cols * cell_px + right / 2, top - cell_px / 3, fs, grey, true);
  for (int i = 0; i < cols; ++i)
    label(c.col_labels[static_cast<std::size_t>(i)], left + i * cell_px + cell_px / 2, top - cell_px / 3, fs, black,
          true);
  for (int t = 0; t < rows; ++t)
    label(c.row_labels[static_cast<std::size_t>(t)], 8, top + t * cell_px + cell_px / 2, fs, black, false);
  char buf[32];
  for (int t = 0; t < rows; ++t) {
    const auto& row = c.counts[static_cast<std::size_t>(t)];
    long row_sum = 0;
    for (long v : row) row_sum += v;
    for (int p = 0; p < cols; ++p) {
      const long v = row[static_cast<std::size_t>(p)];
      const double f = row_sum > 0 ? static_cast<double>(v) / static_cast<double>(row_sum) : 0.0;
      // RGB: the diagonal in blue shades, errors in red shades.
      cv::Scalar fill = t == p ? cv::Scalar(255 - 200 * f, 255 - 120 * f, 255) : cv::Scalar(255, 255 - 200 * f, 255 - 200 * f);
      cv::Rect r(left + p * cell_px, top + t * cell_px, cell_px, cell_px);
      cv::rectangle(img, r, fill, cv::FILLED);
      cv::rectangle(img, r, cv::Scalar(200, 200, 200), 1);
      if (v > 0) label(std::to_string(v), r.x + cell_px / 2, r.y + cell_px / 2, fs, f > 0.6 ? kWhite : black, true);
    }
    const double value = c.row_values[static_cast<std::size_t>(t)];
    std::snprintf(buf, sizeof buf, value < 0 ? "-" : "%.3f", value);
    label(buf, left + cols * cell_px + right / 2, top + t * cell_px + cell_px / 2, fs, black, true);
  }
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    std::memcpy(out.data.data() + static_cast<std::size_t>(y) * w * 3, img.ptr<std::uint8_t>(y),
                static_cast<std::size_t>(w) * 3);
  return out;
}

void save(const ConfusionChart& c, const std::string& path) { write_png(render(c), path); }

}  // namespace anv1::plot
