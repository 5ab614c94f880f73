// The walker's view: world metres to pixels, terrain filled below its line.
#include "lnt/render/walker_view.hpp"

namespace lnt {

void draw_bipedal_walker(const BipedalWalker& walker, Canvas& canvas) {
  using C = BipedalWalkerConstants;
  const double view_w = C::kViewportW / C::kScale;  // metres across the image
  const double px = canvas.width() / view_w;
  const double scroll = walker.hull_x() - view_w / 5.0;
  auto to_pixel = [&](double x, double y) { return Point2{(x - scroll) * px, canvas.height() - y * px}; };

  canvas.clear({215, 215, 255});
  const auto& terrain = walker.terrain();
  for (size_t i = 0; i + 1 < terrain.size(); ++i) {
    if (terrain[i + 1][0] < scroll || terrain[i][0] > scroll + view_w) continue;
    const Rgb colour = i % 2 == 0 ? Rgb{102, 153, 76} : Rgb{92, 140, 68};
    canvas.polygon({to_pixel(terrain[i][0], terrain[i][1]), to_pixel(terrain[i + 1][0], terrain[i + 1][1]),
                    to_pixel(terrain[i + 1][0], 0.0), to_pixel(terrain[i][0], 0.0)},
                   colour);
  }
  const auto outlines = walker.body_outlines();  // four leg segments, then the hull
  for (size_t i = 0; i < outlines.size(); ++i) {
    const Rgb colour = i == 4 ? Rgb{127, 51, 229} : (i < 2 ? Rgb{178, 101, 152} : Rgb{127, 76, 115});
    std::vector<Point2> points;
    for (const auto& p : outlines[i]) points.push_back(to_pixel(p[0], p[1]));
    canvas.polygon(points, colour);
  }
}

}  // namespace lnt
