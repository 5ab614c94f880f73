// A small software canvas for 2-D scenes (the Box2D walker): filled polygons
// and lines into an RGB image, top row first.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lnt {

using Rgb = std::array<uint8_t, 3>;
using Point2 = std::array<double, 2>;  // Pixel coordinates: x right, y down.

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }
  void clear(Rgb colour);
  // Fill a simple polygon (even-odd rule), sampled at pixel centres.
  void polygon(const std::vector<Point2>& points, Rgb colour);
  // A one-pixel line.
  void line(Point2 from, Point2 to, Rgb colour);
  // Fill a disc (a polygon of 24 sides).
  void disc(Point2 centre, double radius, Rgb colour);
  // Fill the rectangle [x0, x1) x [y0, y1), clipped to the image.
  void rectangle(int x0, int y0, int x1, int y1, Rgb colour);
  const std::vector<uint8_t>& pixels() const { return pixels_; }

 private:
  void put(int x, int y, Rgb colour);
  int width_, height_;
  std::vector<uint8_t> pixels_;
};

// The phase of a frame as a bar along the top of the canvas views: blue
// forward, orange reset, grey at the start.
void draw_phase_bar(Canvas& canvas, const std::string& phase);
// The bar's height in pixels: a view draws its scene below it.
int phase_bar_height(const Canvas& canvas);

}  // namespace lnt
