// How the pendulum is drawn: the rod from its pivot at the angle from upright
// (Gymnasium's convention: counter-clockwise), a bob at its end, the phase as
// a bar along the top, on a software canvas.
#include <algorithm>
#include <cmath>

#include "lnt/envs/pendulum.hpp"
#include "lnt/render/canvas.hpp"

namespace lnt {

namespace {

class PendulumView : public View {
 public:
  PendulumView(const Pendulum& pendulum, int width, int height)
      : pendulum_(pendulum), canvas_(width, height, {0, 0, 0}) {}

  const std::vector<uint8_t>& draw(const Caption& caption) override {
    canvas_.clear({245, 245, 245});
    const double cx = canvas_.width() / 2.0, cy = canvas_.height() / 2.0;
    const double length = 0.4 * std::min(canvas_.width(), canvas_.height()), half_width = length / 12;
    const double theta = pendulum_.angle();
    const double ux = -std::sin(theta), uy = -std::cos(theta);  // along the rod, image y down
    const Point2 tip{cx + length * ux, cy + length * uy};
    canvas_.polygon({{cx - half_width * uy, cy + half_width * ux},
                     {tip[0] - half_width * uy, tip[1] + half_width * ux},
                     {tip[0] + half_width * uy, tip[1] - half_width * ux},
                     {cx + half_width * uy, cy - half_width * ux}},
                    {204, 77, 77});
    canvas_.disc(tip, 2.0 * half_width, {150, 40, 40});
    canvas_.disc({cx, cy}, half_width, {40, 40, 40});
    draw_phase_bar(canvas_, caption.phase);
    return canvas_.pixels();
  }
  double seconds_per_step() const override { return pendulum_.seconds_per_step(); }

 private:
  const Pendulum& pendulum_;
  Canvas canvas_;
};

}  // namespace

std::unique_ptr<View> Pendulum::view(int width, int height) const {
  return std::make_unique<PendulumView>(*this, width, height);
}

}  // namespace lnt
