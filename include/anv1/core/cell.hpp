#pragma once
/// \file The 10 location classes shared by the head world, LocNet and the centering task.
/// The order is fixed project-wide: 0 top-left .. 8 bottom-right (row-major 3x3 grid), 9 none.

#include <array>
#include <optional>
#include <stdexcept>
#include <string>

namespace anv1 {

/// Where an object lies in the camera image: a cell of the 3x3 grid, or nowhere in view.
enum class Cell : int {
  TopLeft = 0, TopCenter = 1, TopRight = 2,
  Left = 3, Center = 4, Right = 5,
  BottomLeft = 6, BottomCenter = 7, BottomRight = 8,
  None = 9
};

/// Number of classes (9 cells + none).
inline constexpr int kNumCells = 10;

/// Class names in id order, as they appear in labels.csv, the model card and reports.
inline constexpr std::array<const char*, kNumCells> kCellNames = {
    "top-left", "top-center", "top-right", "left", "center", "right",
    "bottom-left", "bottom-center", "bottom-right", "none"};

/// Short class names in id order, for table and chart columns.
inline constexpr std::array<const char*, kNumCells> kCellShortNames = {"TL", "TC", "TR", "L", "C", "R",
                                                                       "BL", "BC", "BR", "none"};

/// Name of a class id; throws std::out_of_range for ids outside 0..9.
inline std::string cell_name(int id) {
  if (id < 0 || id >= kNumCells) throw std::out_of_range("cell id " + std::to_string(id) + " outside 0..9");
  return kCellNames[static_cast<std::size_t>(id)];
}

/// Cell from the column (0 left, 1 centre, 2 right) and row (0 top .. 2 bottom).
inline Cell cell_at(int column, int row) {
  if (column < 0 || column > 2 || row < 0 || row > 2) throw std::out_of_range("cell_at: column/row outside 0..2");
  return static_cast<Cell>(row * 3 + column);
}

/// Column of a cell: 0 left, 1 centre, 2 right; empty for Cell::None.
inline std::optional<int> cell_column(Cell c) {
  if (c == Cell::None) return std::nullopt;
  return static_cast<int>(c) % 3;
}

/// Row of a cell: 0 top, 1 middle, 2 bottom; empty for Cell::None.
inline std::optional<int> cell_row(Cell c) {
  if (c == Cell::None) return std::nullopt;
  return static_cast<int>(c) / 3;
}

}  // namespace anv1
