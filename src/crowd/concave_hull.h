// The concave hull of a cage selection (thesis §4.3.1: lasso → concave hull
// of the selected points with a margin). Computed on a grid: the points'
// cells are dilated by the margin, closed until they form one piece
// without holes, traced, and simplified to a few dozen vertices while
// keeping every point at least margin/2 inside.
#pragma once

#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

struct HullOptions {
  double margin = 1.0;    // clearance between the points and the hull, same unit as the points (> 0)
  int max_vertices = 40;  // the hull is simplified to at most this many vertices (≥ 4)
};

// A simple counter-clockwise polygon enclosing every point with at least
// margin/2 clearance. Throws base::Error for no points, a non-finite point
// or option. One point or collinear points give a hull around them of
// width 2·margin.
std::vector<Vec2> concave_hull(const std::vector<Vec2>& points, const HullOptions& options = {});

}  // namespace troupe::crowd
