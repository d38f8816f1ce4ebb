// Small exact-enough 2D polygon predicates shared by the cage code
// (selection, hull, triangulation, collision). Polygons are implicitly
// closed vertex lists, metres (space) or (seconds, track row) (time).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// Twice the signed area (> 0 counter-clockwise).
double signed_area2(const std::vector<Vec2>& polygon);

// Even-odd rule; points exactly on an edge count as inside.
bool point_in_polygon(const std::vector<Vec2>& polygon, Vec2 p);

// Distance from p to the polygon's boundary (metres).
double distance_to_boundary(const std::vector<Vec2>& polygon, Vec2 p);

// Whether the closed segments ab and cd intersect (touching counts).
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// The first pair of non-adjacent edges that intersect (edge k runs from
// vertex k to k+1), or {-1, -1} when the polygon is simple. Also reports
// repeated vertices (zero-length edges) as {k, k}. O(#V²).
struct EdgePair {
  int first = -1, second = -1;
  bool none() const { return first < 0; }
};
EdgePair first_self_intersection(const std::vector<Vec2>& polygon);

// The closest point to p on segment ab and its parameter in [0, 1].
Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p, double* t = nullptr);

}  // namespace troupe::crowd
