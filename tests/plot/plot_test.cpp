// anv1::plot: charts reach their PNG file, the confusion matrix shades what it counts.
#include <gtest/gtest.h>

#include <string>

#include "anv1/imageio.hpp"
#include "anv1/plot.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;

namespace {

plot::ConfusionChart two_by_two(int cell_px = 40) {
  plot::ConfusionChart c;
  c.title = "test";
  c.row_labels = {"a", "b"};
  c.col_labels = {"A", "B"};
  c.counts = {{4, 0}, {1, 3}};
  c.row_values = {1.0, 0.75};
  c.cell_px = cell_px;
  return c;
}

}  // namespace

TEST(ConfusionChart, ShadesTheDiagonalBlueErrorsRedAndEmptyCellsWhite) {
  const plot::ConfusionChart c = two_by_two();
  const Image img = plot::render(c);
  EXPECT_EQ(img.channels, 3);
  const int left = 40 * 3, top = 40 + 20 + 24;  // the layout render() documents by its sizes
  EXPECT_EQ(img.width, left + 2 * 40 + 2 * 40);
  EXPECT_EQ(img.height, top + 2 * 40 + 40);
  const std::uint8_t* full = img.pixel(left + 3, top + 3);  // (a, A): the whole row
  EXPECT_EQ(full[2], 255);                                  // blue channel stays, red and green drop
  EXPECT_LT(full[0], 100);
  const std::uint8_t* empty = img.pixel(left + 40 + 3, top + 3);  // (a, B): nothing
  EXPECT_EQ(empty[0], 255);
  EXPECT_EQ(empty[1], 255);
  EXPECT_EQ(empty[2], 255);
  const std::uint8_t* error = img.pixel(left + 3, top + 40 + 3);  // (b, A): a quarter of the row, red
  EXPECT_EQ(error[0], 255);
  EXPECT_LT(error[1], 255);
  EXPECT_EQ(error[1], error[2]);
}

TEST(ConfusionChart, RefusesMislabelledRaggedOrNegativeCountsAndOddSizes) {
  plot::ConfusionChart c = two_by_two();
  c.row_labels.pop_back();
  EXPECT_THROW(plot::render(c), std::invalid_argument);
  c = two_by_two();
  c.counts[1].push_back(2);
  EXPECT_THROW(plot::render(c), std::invalid_argument);
  c = two_by_two();
  c.counts[0][1] = -1;
  EXPECT_THROW(plot::render(c), std::invalid_argument);
  EXPECT_THROW(plot::render(two_by_two(5)), std::invalid_argument);
}

TEST(PlotSave, WritesADecodablePngAndFailsOnAMissingFolder) {
  anv1::test::TempDir t;
  plot::save(two_by_two(), (t.path / "cm.png").string());
  const Image back = read_image(t.path / "cm.png");
  EXPECT_EQ(back.data, plot::render(two_by_two()).data);
  plot::LineChart chart;
  chart.series.push_back({"s", {0, 1, 2}, {1, 2, 3}, {}, {}, plot::palette(0)});
  plot::save(chart, (t.path / "line.png").string());
  EXPECT_GT(read_image(t.path / "line.png").width, 100);
  EXPECT_THROW(plot::save(chart, (t.path / "missing" / "x.png").string()), ImageError);
}
