// Scanline polygon and disc filling and line drawing on an RGB buffer, and the canvas views' phase bar.
#include "lnt/render/canvas.hpp"

#include <algorithm>
#include <cmath>

namespace lnt {

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width), height_(height), pixels_(static_cast<size_t>(width) * static_cast<size_t>(height) * 3) {
  clear(background);
}

void Canvas::clear(Rgb c) {
  for (size_t i = 0; i < pixels_.size(); i += 3) std::copy(c.begin(), c.end(), pixels_.begin() + static_cast<long>(i));
}

void Canvas::put(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const size_t at = (static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)) * 3;
  pixels_[at] = c[0], pixels_[at + 1] = c[1], pixels_[at + 2] = c[2];
}

void Canvas::rectangle(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(y0, 0); y < std::min(y1, height_); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, width_); ++x) put(x, y, c);
}

void Canvas::polygon(const std::vector<Point2>& p, Rgb c) {
  if (p.size() < 3) return;
  double top = p[0][1], bottom = p[0][1];
  for (const auto& q : p) top = std::min(top, q[1]), bottom = std::max(bottom, q[1]);
  std::vector<double> crossings;
  for (int y = std::max(0, static_cast<int>(std::floor(top))); y <= std::min(height_ - 1, static_cast<int>(bottom));
       ++y) {
    const double yc = y + 0.5;
    crossings.clear();
    for (size_t i = 0; i < p.size(); ++i) {
      const Point2& a = p[i];
      const Point2& b = p[(i + 1) % p.size()];
      if ((a[1] <= yc) != (b[1] <= yc)) crossings.push_back(a[0] + (yc - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
    }
    std::sort(crossings.begin(), crossings.end());
    for (size_t i = 0; i + 1 < crossings.size(); i += 2)
      for (int x = std::max(0, static_cast<int>(std::ceil(crossings[i] - 0.5)));
           x <= std::min(width_ - 1, static_cast<int>(std::floor(crossings[i + 1] - 0.5))); ++x)
        put(x, y, c);
  }
}

void Canvas::line(Point2 from, Point2 to, Rgb c) {
  const int n = static_cast<int>(std::max(std::abs(to[0] - from[0]), std::abs(to[1] - from[1]))) + 1;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    put(static_cast<int>(std::lround(from[0] + t * (to[0] - from[0]))),
        static_cast<int>(std::lround(from[1] + t * (to[1] - from[1]))), c);
  }
}

void Canvas::disc(Point2 centre, double radius, Rgb colour) {
  std::vector<Point2> points;
  for (int k = 0; k < 24; ++k) {
    const double a = 2.0 * M_PI * k / 24;
    points.push_back({centre[0] + radius * std::cos(a), centre[1] + radius * std::sin(a)});
  }
  polygon(points, colour);
}

int phase_bar_height(const Canvas& canvas) { return std::max(4, canvas.height() / 60); }

void draw_phase_bar(Canvas& canvas, const std::string& phase) {
  const Rgb colour = phase == "reset" ? Rgb{230, 140, 30} : phase == "forward" ? Rgb{40, 90, 200} : Rgb{90, 90, 90};
  canvas.rectangle(0, 0, canvas.width(), phase_bar_height(canvas), colour);
}

}  // namespace lnt
