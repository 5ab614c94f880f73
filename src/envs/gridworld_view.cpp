// How a gridworld is drawn: its cells as tiles (start, free, holes, goals),
// the agent as a disc in its cell, the phase as a bar along the top, on a
// software canvas. Any environment with the GridCells facet can use it.
#include <algorithm>

#include "lnt/envs/gridworld.hpp"
#include "lnt/render/canvas.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

namespace {

Rgb tile_colour(char cell) {
  switch (cell) {
    case grid_cell::start:
      return {200, 220, 240};
    case grid_cell::hole:
      return {40, 40, 60};
    case grid_cell::goal:
      return {110, 200, 110};
    case grid_cell::absorbing_goal:
      return {230, 190, 60};
    default:
      return {235, 235, 235};
  }
}

class GridView : public View {
 public:
  GridView(const GridCells& grid, int width, int height) : grid_(grid), canvas_(width, height, {0, 0, 0}) {}

  const std::vector<uint8_t>& draw(const Caption& caption) override {
    const GridLayout& layout = *grid_.grid_layout();
    const int bar = phase_bar_height(canvas_);
    const double tile = std::min(static_cast<double>(canvas_.width()) / layout.cols,
                                 static_cast<double>(canvas_.height() - bar) / layout.rows);
    const double x0 = (canvas_.width() - tile * layout.cols) / 2,
                 y0 = bar + (canvas_.height() - bar - tile * layout.rows) / 2;
    canvas_.clear({120, 120, 120});
    for (int64_t r = 0; r < layout.rows; ++r)
      for (int64_t c = 0; c < layout.cols; ++c) {
        const int left = static_cast<int>(x0 + c * tile), top = static_cast<int>(y0 + r * tile);
        const int right = static_cast<int>(x0 + (c + 1) * tile), bottom = static_cast<int>(y0 + (r + 1) * tile);
        canvas_.rectangle(left + 1, top + 1, right - 1, bottom - 1, tile_colour(layout.cells[r][c]));
      }
    // the agent: a disc in its cell
    const int64_t cell = grid_.grid_cell();
    canvas_.disc({x0 + (cell % layout.cols + 0.5) * tile, y0 + (cell / layout.cols + 0.5) * tile}, 0.3 * tile,
                 {200, 40, 40});
    draw_phase_bar(canvas_, caption.phase);
    return canvas_.pixels();
  }
  double seconds_per_step() const override { return 0.25; }

 private:
  const GridCells& grid_;
  Canvas canvas_;
};

}  // namespace

std::unique_ptr<View> grid_view(const GridCells& grid, int width, int height) {
  return std::make_unique<GridView>(grid, width, height);
}

}  // namespace lnt
