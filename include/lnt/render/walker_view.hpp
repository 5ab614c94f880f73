// Drawing the Box2D walker: sky, terrain, legs and hull on a software canvas,
// the view following the hull as Gymnasium's does (20 m wide).
#pragma once

#include "lnt/envs/box2d/bipedal_walker.hpp"
#include "lnt/render/canvas.hpp"

namespace lnt {

// Draw the walker's current state over the whole canvas.
void draw_bipedal_walker(const BipedalWalker& walker, Canvas& canvas);

}  // namespace lnt
