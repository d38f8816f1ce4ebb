// Lasso selection (thesis §4.3.1): the user draws a closed lasso around
// part of the crowd, on the ground plane (space) or in the time-track
// plane (time: x = reference time in seconds, y = Scene::track_row); the
// path points inside it become a cage: the concave hull of their
// positions with a margin.
//
// The lasso is a closed polygon (its last vertex joins the first).
// Consecutive repeated vertices (and a closing copy of the first vertex)
// are dropped. A self-intersecting lasso is accepted and read with the
// even-odd rule: a point is selected when a ray from it crosses the lasso
// an odd number of times, so each lobe of a figure eight is selected and
// a region the lasso winds around twice is not. Points on the lasso count
// as inside.
#pragma once

#include <vector>

#include "crowd/concave_hull.h"
#include "crowd/scene.h"

namespace troupe::crowd {

// The lasso with repeated consecutive vertices (and a closing copy of the
// first) removed. Throws base::Error for a non-finite vertex (naming
// it), fewer than 3 distinct vertices, or collinear vertices (no area).
std::vector<Vec2> clean_lasso(const std::vector<Vec2>& lasso);

// The path points (space) or time-track points (time) inside `polygon`
// (even-odd rule, boundary inside), by character then index; empty when
// there are none. `polygon` must have ≥ 3 finite vertices. O(#P).
std::vector<PointRef> points_inside(const Scene& scene, const std::vector<Vec2>& polygon, CageDomain domain);

// The points inside the lasso (after clean_lasso). Throws base::Error
// for a bad lasso (see clean_lasso) or when it selects nothing ("the lasso
// encloses no path point").
std::vector<PointRef> select_points(const Scene& scene, const std::vector<Vec2>& lasso, CageDomain domain);

// Their positions in the cage plane (#points; metres or (s, row)).
std::vector<Vec2> plane_positions(const Scene& scene, const std::vector<PointRef>& points, CageDomain domain);

// A cage around a set of points: the concave hull of their positions with
// the options' margin (same unit as the plane: metres, or seconds and
// rows for time cages). Every point lies inside with at least margin/2
// clearance; one point or a straight line of points gets a cage of width
// 2·margin around it. Throws base::Error for no points or bad options.
CageShape cage_around(const Scene& scene, const std::vector<PointRef>& points, CageDomain domain,
                      const HullOptions& hull);

// select_points then cage_around.
CageShape make_cage(const Scene& scene, const std::vector<Vec2>& lasso, CageDomain domain, const HullOptions& hull);

}  // namespace troupe::crowd
