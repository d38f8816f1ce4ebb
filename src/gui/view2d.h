// The top view's camera: world metres ↔ window pixels, with pan and zoom
// about a point (docs/gui.md). Plain math, no OpenGL.
#pragma once

#include <algorithm>
#include <cmath>

#include "crowd/polygon.h"

namespace troupe::gui {

using crowd::Vec2;

struct View2D {
  Vec2 centre{0, 0};             // world point at the middle of the canvas (metres; in the time plane: seconds, rows)
  double pixels_per_metre = 40;  // pixels per unit along x
  double aspect = 1;             // pixels per unit along y ÷ along x (1 on the ground; the time plane stretches rows)
  Vec2 origin{0, 0};             // the canvas's top-left corner in the window, pixels
  Vec2 size{800, 600};           // the canvas's width and height, pixels

  double pixels_per_unit_y() const { return pixels_per_metre * aspect; }
  // Window pixels (x right, y down) of a world point (x east, y north).
  Vec2 to_screen(Vec2 w) const {
    return {origin.x + 0.5 * size.x + (w.x - centre.x) * pixels_per_metre,
            origin.y + 0.5 * size.y - (w.y - centre.y) * pixels_per_unit_y()};
  }
  Vec2 to_world(Vec2 s) const {
    return {centre.x + (s.x - origin.x - 0.5 * size.x) / pixels_per_metre,
            centre.y - (s.y - origin.y - 0.5 * size.y) / pixels_per_unit_y()};
  }
  // Moves the view by a mouse motion of (dx, dy) pixels (the world follows the mouse).
  void pan_pixels(Vec2 d) { centre = centre + Vec2{-d.x / pixels_per_metre, d.y / pixels_per_unit_y()}; }
  // Zooms by `factor` keeping the world point under pixel `at` fixed.
  void zoom_at(Vec2 at, double factor) {
    const Vec2 w = to_world(at);
    pixels_per_metre = std::clamp(pixels_per_metre * factor, 1e-3, 1e5);
    const Vec2 moved = to_world(at);
    centre = centre + (w - moved);
  }
  // Frames the box [lo, hi] with `margin` pixels to spare on every side,
  // keeping the aspect (1: the same scale on both axes) or, with
  // `stretch`, filling the canvas along both.
  void fit(Vec2 lo, Vec2 hi, double margin = 20, bool stretch = false) {
    centre = 0.5 * (lo + hi);
    const double w = std::max(hi.x - lo.x, 1e-3), h = std::max(hi.y - lo.y, 1e-3);
    const double sx = std::max(size.x - 2 * margin, 1.0) / w, sy = std::max(size.y - 2 * margin, 1.0) / h;
    if (stretch) {
      pixels_per_metre = std::clamp(sx, 1e-3, 1e5);
      aspect = sy / pixels_per_metre;
    } else {
      pixels_per_metre = std::clamp(std::min(sx, sy / aspect), 1e-3, 1e5);
    }
  }
  bool contains(Vec2 s) const {
    return s.x >= origin.x && s.y >= origin.y && s.x < origin.x + size.x && s.y < origin.y + size.y;
  }
};

}  // namespace troupe::gui
