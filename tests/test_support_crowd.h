// Small hand-built crowd pieces shared by the cage tests.
#pragma once

#include <vector>

#include "crowd/polygon.h"
#include "crowd/scene.h"

namespace troupe::test {

// A character walking in a straight line from `a` in steps of `step`
// (metres), one point a frame at 30 fps from scene frame start_frame.
inline crowd::Character walker(long id, crowd::Vec2 a, crowd::Vec2 step, int points, int start_frame = 0) {
  crowd::Character c;
  c.id = id;
  c.start_frame = start_frame;
  for (int k = 0; k < points; ++k) {
    c.path.push_back(a + static_cast<double>(k) * step);
    c.time.push_back((start_frame + k) / 30.0);  // an unedited track at 30 fps
  }
  return c;
}

// The axis-aligned box [x0, x1] × [y0, y1], counter-clockwise.
inline std::vector<crowd::Vec2> box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

}  // namespace troupe::test
