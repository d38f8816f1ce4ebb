#include "crowd/cage_ops.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "crowd/cage_binding.h"
#include "crowd/polygon.h"
#include "crowd/selection.h"

namespace troupe::crowd {
namespace {

// Where the polyline meets the polygon boundary.
struct Crossing {
  double along = 0;  // polyline parameter: segment index + t
  double at = 0;     // boundary parameter: edge index + u, in [0, #V)
  Vec2 pos;
};

double extent_of(const std::vector<Vec2>& poly) {
  double x0 = poly[0].x, x1 = x0, y0 = poly[0].y, y1 = y0;
  for (const Vec2& v : poly)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  return std::max({x1 - x0, y1 - y0, 1e-300});
}

// Every crossing of the polyline with the polygon's edges, by polyline
// parameter, with crossings closer than `tol` merged (a polyline through a
// vertex meets both of its edges) and crossings within `tol` of a vertex
// moved onto it. Segments parallel to an edge do not cross it.
std::vector<Crossing> crossings(const std::vector<Vec2>& poly, const std::vector<Vec2>& line, double tol) {
  const int n = static_cast<int>(poly.size());
  std::vector<Crossing> out;
  for (int s = 0; s + 1 < static_cast<int>(line.size()); ++s) {
    const Vec2 q0 = line[s], r = line[s + 1] - line[s];
    if (norm(r) == 0) continue;
    for (int e = 0; e < n; ++e) {
      const Vec2 a = poly[e], d = poly[(e + 1) % n] - a;
      const double denom = cross(r, d);
      if (std::abs(denom) <= 1e-14 * norm(r) * norm(d)) continue;
      const double t = cross(a - q0, d) / denom, u = cross(a - q0, r) / denom;
      const double slack = 1e-12;
      if (t < -slack || t > 1 + slack || u < -slack || u > 1 + slack) continue;
      Crossing c{s + std::clamp(t, 0.0, 1.0), e + std::clamp(u, 0.0, 1.0), a + std::clamp(u, 0.0, 1.0) * d};
      const double len = norm(d);
      if (std::clamp(u, 0.0, 1.0) * len < tol)
        c.at = e, c.pos = poly[e];
      else if ((1 - std::clamp(u, 0.0, 1.0)) * len < tol)
        c.at = (e + 1) % n, c.pos = poly[(e + 1) % n];
      if (c.at >= n) c.at -= n;
      out.push_back(c);
    }
  }
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.along < b.along; });
  std::vector<Crossing> merged;
  for (const Crossing& c : out) {
    if (!merged.empty() && norm(merged.back().pos - c.pos) < tol) {
      // Keep a crossing on a vertex over one on an edge next to it.
      if (c.at == std::floor(c.at)) merged.back().at = c.at, merged.back().pos = c.pos;
      continue;
    }
    merged.push_back(c);
  }
  return merged;
}

Vec2 point_along(const std::vector<Vec2>& line, double along) {
  const int s = std::clamp(static_cast<int>(std::floor(along)), 0, static_cast<int>(line.size()) - 2);
  const double t = along - s;
  return line[s] + t * (line[s + 1] - line[s]);
}

// Length of the polyline between parameters a ≤ b.
double arc_length(const std::vector<Vec2>& line, double a, double b) {
  double len = 0;
  Vec2 prev = point_along(line, a);
  for (int k = static_cast<int>(std::floor(a)) + 1; k < b; ++k) len += norm(line[k] - prev), prev = line[k];
  return len + norm(point_along(line, b) - prev);
}

// Forward distance from boundary parameter a to b on a loop of length n.
double forward(double a, double b, int n) {
  double d = std::fmod(b - a, static_cast<double>(n));
  return d < 0 ? d + n : d;
}

// The polygon's vertices strictly between boundary parameters `from` and
// `to`, walking forward.
void walk(const std::vector<Vec2>& poly, double from, double to, std::vector<Vec2>& out) {
  const int n = static_cast<int>(poly.size());
  const double span = forward(from, to, n);
  const int first = static_cast<int>(std::floor(from)) + 1;
  for (int step = 0; step < n; ++step) {
    const int k = (first + step) % n;
    const double d = forward(from, k, n);
    if (d <= 0 || d >= span) break;
    out.push_back(poly[k]);
  }
}

std::string cage_name(int k) { return "cage " + std::to_string(k); }

void check_index(const Scene& scene, int k, const char* op) {
  if (k < 0 || k >= static_cast<int>(scene.cages.size()))
    throw base::Error(std::string(op) + ": no " + cage_name(k) + " (the scene has " +
                      std::to_string(scene.cages.size()) + (scene.cages.size() == 1 ? " cage)" : " cages)"));
}

// The points a scene cage encloses (as bind_cage finds them).
std::vector<PointRef> enclosed(const Scene& scene, int k, const char* op) {
  try {
    return bind_cage(scene, scene.cages[k], {0}).points;
  } catch (const base::Error& e) {
    throw base::Error(std::string(op) + ": " + cage_name(k) + ": " + e.what());
  }
}

std::vector<PointRef> sorted_union(std::vector<PointRef> a, const std::vector<PointRef>& b) {
  a.insert(a.end(), b.begin(), b.end());
  const auto less = [](const PointRef& p, const PointRef& q) {
    return p.character < q.character || (p.character == q.character && p.index < q.index);
  };
  std::sort(a.begin(), a.end(), less);
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

std::vector<PointRef> lasso_selection(const Scene& scene, const std::vector<Vec2>& lasso, CageDomain domain,
                                      const std::string& op) {
  try {
    return select_points(scene, lasso, domain);
  } catch (const base::Error& e) {
    throw base::Error(op + ": " + e.what());
  }
}

double distance_to_polyline(const std::vector<Vec2>& line, Vec2 p) {
  double best = norm(p - line[0]);
  for (std::size_t k = 0; k + 1 < line.size(); ++k)
    best = std::min(best, norm(p - closest_on_segment(line[k], line[k + 1], p)));
  return best;
}

}  // namespace

std::array<std::vector<Vec2>, 2> split_polygon(const std::vector<Vec2>& polygon, const std::vector<Vec2>& polyline) {
  if (polygon.size() < 3) throw base::Error("cut: the polygon has fewer than 3 vertices");
  if (polyline.size() < 2)
    throw base::Error("cut: the polyline needs at least 2 vertices, got " + std::to_string(polyline.size()));
  for (std::size_t k = 0; k < polyline.size(); ++k)
    if (!std::isfinite(polyline[k].x) || !std::isfinite(polyline[k].y))
      throw base::Error("cut: polyline vertex " + std::to_string(k) + " is not finite");
  std::vector<Vec2> poly = polygon;
  if (signed_area2(poly) < 0) std::reverse(poly.begin(), poly.end());
  const double size = extent_of(poly), tol = 1e-9 * size;

  const std::vector<Crossing> cs = crossings(poly, polyline, tol);
  // The seams: stretches of the polyline between consecutive crossings
  // that lie inside the polygon. Shorter than 1e-4 of the polygon's size,
  // a stretch only grazes a corner and is ignored.
  int chords = 0, first = -1;
  for (std::size_t k = 0; k + 1 < cs.size(); ++k) {
    const Vec2 mid = point_along(polyline, 0.5 * (cs[k].along + cs[k + 1].along));
    if (arc_length(polyline, cs[k].along, cs[k + 1].along) < 1e-4 * size) continue;
    if (point_in_polygon(poly, mid) && distance_to_boundary(poly, mid) > tol) {
      if (first < 0) first = static_cast<int>(k);
      ++chords;
    }
  }
  if (chords == 0)
    throw base::Error("cut: the polyline does not cross the cage (it meets its boundary " + std::to_string(cs.size()) +
                      (cs.size() == 1 ? " time)" : " times)"));
  if (chords > 1)
    throw base::Error("cut: the polyline crosses the cage " + std::to_string(chords) +
                      " times; it must enter and leave it once");
  const Crossing A = cs[first], B = cs[first + 1];
  if (norm(A.pos - B.pos) < tol) throw base::Error("cut: the seam starts and ends at the same point");
  std::vector<Vec2> seam{A.pos};
  for (int k = static_cast<int>(std::floor(A.along)) + 1; k < static_cast<int>(polyline.size()); ++k) {
    if (k <= A.along + 1e-12) continue;
    if (k >= B.along - 1e-12) break;
    if (norm(polyline[k] - seam.back()) >= tol) seam.push_back(polyline[k]);
  }
  if (norm(B.pos - seam.back()) < tol) seam.pop_back();
  seam.push_back(B.pos);

  std::array<std::vector<Vec2>, 2> side;
  side[0] = seam;  // A … B, then the boundary B → A
  walk(poly, B.at, A.at, side[0]);
  side[1].assign(seam.rbegin(), seam.rend());  // B … A, then the boundary A → B
  walk(poly, A.at, B.at, side[1]);
  for (int s = 0; s < 2; ++s) {
    const char* name = s == 0 ? "left" : "right";
    if (side[s].size() < 3 || !first_self_intersection(side[s]).none() ||
        !(signed_area2(side[s]) > 1e-12 * size * size))
      throw base::Error(std::string("cut: the side on the polyline's ") + name +
                        " is not a simple polygon (the polyline runs along the cage's boundary or crosses itself "
                        "inside it)");
  }
  return side;
}

std::array<int, 2> cut_cage(Scene& scene, int k, const std::vector<Vec2>& polyline) {
  check_index(scene, k, "cut");
  const CageShape& cage = scene.cages[k];
  if (cage.boundary.size() < 3 || !first_self_intersection(cage.boundary).none())
    throw base::Error("cut: " + cage_name(k) + " is not a simple polygon");
  const std::vector<PointRef> pts = enclosed(scene, k, "cut");
  const std::vector<Vec2> pos = plane_positions(scene, pts, cage.domain);
  const double size = extent_of(cage.boundary), tol = 1e-9 * size;

  std::array<std::vector<Vec2>, 2> side;
  try {
    side = split_polygon(cage.boundary, polyline);
  } catch (const base::Error& e) {
    std::string what = e.what();
    if (what.rfind("cut: ", 0) == 0) what.erase(0, 5);
    throw base::Error("cut: " + cage_name(k) + ": " + what);
  }
  // The seam runs from side[0][0] (A) to side[1][0] (B); shift it right
  // while it passes through an enclosed point or a point is not in
  // exactly one side.
  const Vec2 dir = side[1][0] - side[0][0];
  const Vec2 right = (-1.0 / norm(dir)) * rot90(dir);
  const auto clean = [&](const std::array<std::vector<Vec2>, 2>& sd) {
    std::vector<Vec2> seam;
    for (const Vec2& v : sd[0]) {
      seam.push_back(v);
      if (v == sd[1][0]) break;
    }
    for (const Vec2& p : pos) {
      if (distance_to_polyline(seam, p) < tol) return false;
      if (point_in_polygon(sd[0], p) == point_in_polygon(sd[1], p)) return false;
    }
    return true;
  };
  bool ok = clean(side);
  for (double shift = 1e-8 * size; !ok && shift <= 1.0001e-5 * size; shift *= 2) {
    std::vector<Vec2> moved = polyline;
    for (Vec2& v : moved) v = v + shift * right;
    try {
      side = split_polygon(cage.boundary, moved);
    } catch (const base::Error&) {
      continue;
    }
    ok = clean(side);
  }
  if (!ok)
    throw base::Error("cut: " + cage_name(k) + ": the seam passes through path points and cannot be moved off them");
  for (int s = 0; s < 2; ++s) {
    bool any = false;
    for (const Vec2& p : pos) any = any || point_in_polygon(side[s], p);
    if (!any)
      throw base::Error("cut: " + cage_name(k) + ": the side on the polyline's " + (s == 0 ? "left" : "right") +
                        " encloses no path point");
  }
  const CageDomain domain = cage.domain;
  scene.cages.reserve(scene.cages.size() + 1);  // the only step that can throw, before any change
  scene.cages[k].boundary = std::move(side[0]);
  scene.cages.insert(scene.cages.begin() + k + 1, CageShape{domain, std::move(side[1])});
  return {k, k + 1};
}

int merge_cages(Scene& scene, int a, int b, const HullOptions& hull) {
  check_index(scene, a, "merge");
  check_index(scene, b, "merge");
  if (a == b) throw base::Error("merge: " + cage_name(a) + " cannot be merged with itself");
  const CageDomain domain = scene.cages[a].domain;
  if (scene.cages[b].domain != domain)
    throw base::Error("merge: " + cage_name(a) + " is a " + (domain == CageDomain::space ? "space" : "time") +
                      " cage and " + cage_name(b) + " a " + (domain == CageDomain::space ? "time" : "space") +
                      " cage; only cages of the same domain merge");
  const std::vector<PointRef> all = sorted_union(enclosed(scene, a, "merge"), enclosed(scene, b, "merge"));
  CageShape merged;
  try {
    merged = cage_around(scene, all, domain, hull);
  } catch (const base::Error& e) {
    throw base::Error(std::string("merge: ") + e.what());
  }
  const int lo = std::min(a, b), hi = std::max(a, b);
  scene.cages[lo] = std::move(merged);
  scene.cages.erase(scene.cages.begin() + hi);
  return lo;
}

void append_to_cage(Scene& scene, int k, const std::vector<Vec2>& lasso, const HullOptions& hull) {
  check_index(scene, k, "append");
  const CageDomain domain = scene.cages[k].domain;
  const std::string op = "append to " + cage_name(k);
  const std::vector<PointRef> have = enclosed(scene, k, "append");
  const std::vector<PointRef> all = sorted_union(have, lasso_selection(scene, lasso, domain, op));
  if (all.size() == have.size()) throw base::Error(op + ": the lasso selects no path point outside the cage");
  CageShape grown;
  try {
    grown = cage_around(scene, all, domain, hull);
  } catch (const base::Error& e) {
    throw base::Error(op + ": " + e.what());
  }
  scene.cages[k] = std::move(grown);
}

int crop_cage(Scene& scene, int k, const std::vector<Vec2>& lasso, const HullOptions& hull) {
  check_index(scene, k, "crop");
  const CageDomain domain = scene.cages[k].domain;
  const std::string op = "crop " + cage_name(k);
  const std::vector<PointRef> have = enclosed(scene, k, "crop");
  std::vector<PointRef> cut = lasso_selection(scene, lasso, domain, op);
  const auto less = [](const PointRef& p, const PointRef& q) {
    return p.character < q.character || (p.character == q.character && p.index < q.index);
  };
  std::sort(cut.begin(), cut.end(), less);
  std::vector<PointRef> keep, removed;
  for (const PointRef& p : have) (std::binary_search(cut.begin(), cut.end(), p, less) ? removed : keep).push_back(p);
  if (removed.empty()) throw base::Error(op + ": the lasso selects none of the cage's path points");
  if (keep.empty()) throw base::Error(op + ": the lasso selects every path point of the cage (delete it instead)");
  const std::vector<Vec2> gone = plane_positions(scene, removed, domain);
  CageShape best;
  int inside = -1;
  HullOptions h = hull;
  for (int attempt = 0; attempt < 4 && inside != 0; ++attempt, h.margin *= 0.5) {
    CageShape shape;
    try {
      shape = cage_around(scene, keep, domain, h);
    } catch (const base::Error& e) {
      throw base::Error(op + ": " + e.what());
    }
    int count = 0;
    for (const Vec2& p : gone) count += point_in_polygon(shape.boundary, p) ? 1 : 0;
    if (inside < 0 || count < inside) best = std::move(shape), inside = count;
  }
  scene.cages[k] = std::move(best);
  return inside;
}

void delete_cage(Scene& scene, int k) {
  check_index(scene, k, "delete");
  scene.cages.erase(scene.cages.begin() + k);
}

int untie_cage(Scene& scene, int k) {
  check_index(scene, k, "untie");
  CageShape shape = scene.cages[static_cast<std::size_t>(k)];
  if (signed_area2(shape.boundary) < 0) std::reverse(shape.boundary.begin(), shape.boundary.end());
  const CageBinding b = bind_cage(scene, shape, {0.0});
  const auto across = [&](int a, int i, int c, int j) { return (b.row({a, i}) >= 0) != (b.row({c, j}) >= 0); };
  const std::size_t before = scene.spatial.size() + scene.temporal.size();
  std::erase_if(scene.spatial, [&](const SpatialInteraction& it) { return across(it.a, it.i, it.b, it.j); });
  std::erase_if(scene.temporal, [&](const TemporalInteraction& it) { return across(it.a, it.i, it.b, it.j); });
  return static_cast<int>(before - scene.spatial.size() - scene.temporal.size());
}

}  // namespace troupe::crowd
