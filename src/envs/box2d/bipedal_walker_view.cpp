// How the walker is drawn: world metres to pixels as Gymnasium's view (20 m
// wide, following the hull), terrain filled below its line, on a software canvas.
#include <algorithm>

#include "lnt/envs/box2d/bipedal_walker.hpp"
#include "lnt/render/canvas.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

namespace {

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

// The walker on a canvas, the phase as a coloured bar along the top: blue
// forward, orange reset, grey at the start.
class WalkerView : public View {
 public:
  WalkerView(const BipedalWalker& walker, int width, int height) : walker_(walker), canvas_(width, height, {0, 0, 0}) {}
  const std::vector<uint8_t>& draw(const Caption& caption) override {
    draw_bipedal_walker(walker_, canvas_);
    draw_phase_bar(canvas_, caption.phase);
    return canvas_.pixels();
  }
  double seconds_per_step() const override { return 1.0 / BipedalWalkerConstants::kFps; }

 private:
  const BipedalWalker& walker_;
  Canvas canvas_;
};

}  // namespace

std::unique_ptr<View> BipedalWalker::view(int width, int height) const {
  return std::make_unique<WalkerView>(*this, width, height);
}

}  // namespace lnt
