// An optional facet of environments laid out on a grid: the layout and the
// current cell, for heat maps of where early aborts happened. GridWorld
// implements it; the trainer knows nothing of grids.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lnt {

// Layout of a grid environment.
struct GridLayout {
  int64_t rows = 0;
  int64_t cols = 0;
  std::vector<std::string> cells;  // One string per row, one character per cell.

  // The character at a flat cell index (row-major).
  char at(int64_t cell) const { return cells[cell / cols][cell % cols]; }
};

class GridCells {
 public:
  virtual ~GridCells() = default;
  // The grid's layout.
  virtual const GridLayout* grid_layout() const = 0;
  // The current cell (row-major index).
  virtual int64_t grid_cell() const = 0;
};

}  // namespace lnt
