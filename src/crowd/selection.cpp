#include "crowd/selection.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

// Row of every character's time track (#C), O(#C).
std::vector<int> track_rows(const Scene& scene) {
  const int nc = static_cast<int>(scene.characters.size());
  std::vector<int> rows(static_cast<std::size_t>(nc));
  const bool listed = scene.track_order.size() == static_cast<std::size_t>(nc);
  for (int r = 0; r < nc; ++r) rows[listed ? scene.track_order[r] : r] = r;
  return rows;
}

}  // namespace

std::vector<Vec2> clean_lasso(const std::vector<Vec2>& lasso) {
  for (std::size_t k = 0; k < lasso.size(); ++k)
    if (!std::isfinite(lasso[k].x) || !std::isfinite(lasso[k].y))
      throw base::Error("lasso: vertex " + std::to_string(k) + " is not finite");
  std::vector<Vec2> out;
  out.reserve(lasso.size());
  for (const Vec2& v : lasso)
    if (out.empty() || !(out.back() == v)) out.push_back(v);
  while (out.size() > 1 && out.back() == out.front()) out.pop_back();
  if (out.size() < 3) throw base::Error("lasso: needs at least 3 distinct vertices, got " + std::to_string(out.size()));
  // Collinear: every vertex within a relative 1e-12 of the line through
  // the first vertex and the farthest one.
  std::size_t far = 0;
  double d_far = 0;
  for (std::size_t k = 1; k < out.size(); ++k)
    if (const double d = norm(out[k] - out[0]); d > d_far) d_far = d, far = k;
  const Vec2 axis = out[far] - out[0];
  bool flat = true;
  for (const Vec2& v : out)
    if (std::abs(cross(axis, v - out[0])) > 1e-12 * d_far * d_far) flat = false;
  if (flat) throw base::Error("lasso: its vertices are collinear, it encloses no area");
  return out;
}

std::vector<PointRef> points_inside(const Scene& scene, const std::vector<Vec2>& polygon, CageDomain domain) {
  std::vector<PointRef> out;
  if (polygon.size() < 3) return out;
  double x0 = polygon[0].x, x1 = x0, y0 = polygon[0].y, y1 = y0;
  for (const Vec2& v : polygon)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  const std::vector<int> rows = domain == CageDomain::time ? track_rows(scene) : std::vector<int>{};
  for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c) {
    const Character& ch = scene.characters[c];
    if (domain == CageDomain::time && (rows[c] < y0 || rows[c] > y1)) continue;
    for (int k = 0; k < static_cast<int>(ch.path.size()); ++k) {
      const Vec2 p = domain == CageDomain::space ? ch.path[k] : Vec2{ch.time[k], static_cast<double>(rows[c])};
      if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1) continue;
      if (point_in_polygon(polygon, p)) out.push_back({c, k});
    }
  }
  return out;
}

std::vector<PointRef> select_points(const Scene& scene, const std::vector<Vec2>& lasso, CageDomain domain) {
  std::vector<PointRef> out = points_inside(scene, clean_lasso(lasso), domain);
  if (out.empty())
    throw base::Error(domain == CageDomain::space ? "the lasso encloses no path point"
                                                  : "the lasso encloses no path point (time-track plane)");
  return out;
}

std::vector<Vec2> plane_positions(const Scene& scene, const std::vector<PointRef>& points, CageDomain domain) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  const std::vector<int> rows = domain == CageDomain::time ? track_rows(scene) : std::vector<int>{};
  for (const PointRef& p : points) {
    const Character& ch = scene.characters[p.character];
    out.push_back(domain == CageDomain::space ? ch.path[p.index]
                                              : Vec2{ch.time[p.index], static_cast<double>(rows[p.character])});
  }
  return out;
}

CageShape cage_around(const Scene& scene, const std::vector<PointRef>& points, CageDomain domain,
                      const HullOptions& hull) {
  if (points.empty()) throw base::Error("cage: no path point to enclose");
  const std::vector<Vec2> pos = plane_positions(scene, points, domain);
  CageShape shape{domain, concave_hull(pos, hull)};
  // concave_hull promises a simple polygon around every point; check it,
  // since a cage that misses its own selection would silently edit less.
  if (shape.boundary.size() < 3 || !first_self_intersection(shape.boundary).none() ||
      !(signed_area2(shape.boundary) > 0))
    throw base::Error("cage: the concave hull of the selection is not a simple polygon");
  for (std::size_t k = 0; k < pos.size(); ++k)
    if (!point_in_polygon(shape.boundary, pos[k]))
      throw base::Error("cage: the concave hull misses selected point " + std::to_string(k) + " (character " +
                        std::to_string(points[k].character) + ", point " + std::to_string(points[k].index) + ")");
  return shape;
}

CageShape make_cage(const Scene& scene, const std::vector<Vec2>& lasso, CageDomain domain, const HullOptions& hull) {
  return cage_around(scene, select_points(scene, lasso, domain), domain, hull);
}

}  // namespace troupe::crowd
