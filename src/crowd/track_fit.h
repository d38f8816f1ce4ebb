// Fitting a group onto a curved track and slowing it in a region (the
// thesis's Racing Track, §4.6: a straight run bent onto a curved track,
// runners slowing down under low ceilings).
//
// Units: metres, seconds.
#pragma once

#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// Where points laid out along a straight axis go when the axis is carried
// along a curve: a point s metres along the axis (from a towards b) and d
// metres to its left goes to the curve's point s metres along it (from its
// first vertex) plus d along the curve's left normal there. The normal is
// the direction of the curve over ±1 m about that point, turned by +90°, so
// the corners of a polyline bend smoothly; past the curve's ends the end
// segments go on straight. Throws base::Error for a ≈ b, a curve of fewer
// than 2 distinct points, or a non-finite value.
std::vector<Vec2> carry_along_curve(const std::vector<Vec2>& points, Vec2 a, Vec2 b, const std::vector<Vec2>& curve);

// The same polygon with vertices added along its edges so that none is
// longer than `max_edge` metres (a cage about to be bent needs vertices
// along its long sides: mean value coordinates follow its boundary only).
std::vector<Vec2> subdivide_polygon(const std::vector<Vec2>& polygon, double max_edge);

// Slows every character down where its path runs through `polygon`: each
// step between consecutive path points whose middle is inside takes
// 1 / factor of its time (a speed factor of 0.5 halves the speed), easing
// from 1 over `ramp` metres outside the polygon; every later point of the
// character is delayed by what it lost. Returns the number of characters
// slowed. Throws base::Error for a factor outside (0, 1], a negative or
// non-finite ramp, or a polygon of fewer than 3 vertices.
int slow_down_in_region(Scene& scene, const std::vector<Vec2>& polygon, double factor, double ramp);

}  // namespace troupe::crowd
