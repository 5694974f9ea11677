#pragma once
/// \file PNG charts for people: learning curves with spread bands, and bar charts.
/// Drawn with OpenCV; no OpenCV type appears here.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace anv1::plot {

/// An RGB colour.
using Rgb = std::array<std::uint8_t, 3>;

/// A line, optionally with a shaded band [lo, hi] around it (e.g. the spread across seeds).
struct Series {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> lo, hi;  ///< empty, or the same length as y
  Rgb color{31, 119, 180};
};

/// A line chart.
struct LineChart {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  int width = 900, height = 540;
  bool log_y = false;  ///< logarithmic y axis (values <= 0 are clipped)
};

/// Bars with labels under them, e.g. generations to convergence per experiment.
struct BarChart {
  std::string title, ylabel;
  std::vector<std::string> labels;
  std::vector<double> values;
  std::vector<Rgb> colors;   ///< empty (one colour) or one per bar
  double reference = -1.0;   ///< a dashed horizontal line at this value when >= 0 (e.g. a target)
  std::string reference_label;
  int width = 900, height = 540;
};

/// A grid of values with row/column labels, e.g. a confusion matrix.
struct Heatmap {
  std::string title, xlabel, ylabel;
  std::vector<std::string> row_labels, col_labels;
  std::vector<std::vector<double>> values;  ///< rows x cols
  int cell = 44;
};

/// The default palette, in order.
Rgb palette(int i);

/// Write a chart to a PNG file; throws std::runtime_error when the file cannot be written
/// (cv::imwrite fails silently on a missing folder, so the folder is checked first).
void save(const LineChart& chart, const std::string& png_path);
void save(const BarChart& chart, const std::string& png_path);
void save(const Heatmap& chart, const std::string& png_path);

}  // namespace anv1::plot
