#pragma once
/// \file PNG charts for people: learning curves with spread bands, bar charts and confusion matrices.
/// Drawn with OpenCV, written through anv1::imageio; no OpenCV type appears here.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "anv1/core/image.hpp"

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

/// A vertical dashed line across a line chart at x, labelled at its top (e.g. where a world changed).
struct Marker {
  double x = 0;
  std::string label;
};

/// A line chart.
struct LineChart {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<Marker> markers;  ///< drawn under the lines; each x also widens the x range to hold it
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

/// A confusion matrix: counts per (true row, predicted column), each cell shaded by its share of the
/// row (the diagonal blue, errors red, empty cells white), the count written in it, and one value per
/// row in a column at the right (e.g. recall).
struct ConfusionChart {
  std::string title;
  std::vector<std::string> row_labels;    ///< the true classes, one per row
  std::vector<std::string> col_labels;    ///< the predicted classes, one per column (short names)
  std::vector<std::vector<long>> counts;  ///< rows x cols, >= 0
  std::string value_label = "recall";     ///< heading of the right column
  std::vector<double> row_values;         ///< one per row; a negative value prints "-"
  int cell_px = 56;                       ///< side of one cell, pixels, 24..200
};

/// The default palette, in order.
Rgb palette(int i);

/// Draws a confusion matrix as an RGB image. Throws std::invalid_argument for ragged or mislabelled
/// counts, a negative count or cell_px outside 24..200.
Image render(const ConfusionChart& chart);

/// Write a chart to a PNG file (atomically, through anv1::write_png); throws ImageError when the file
/// cannot be written.
void save(const LineChart& chart, const std::string& png_path);
void save(const BarChart& chart, const std::string& png_path);
void save(const ConfusionChart& chart, const std::string& png_path);

}  // namespace anv1::plot
