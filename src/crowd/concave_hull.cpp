#include "crowd/concave_hull.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

// A boolean grid of cells of size h; cell (ix, iy) covers
// [x0 + ix·h, x0 + (ix+1)·h) × [y0 + iy·h, …).
struct Grid {
  int nx = 0, ny = 0;
  double x0 = 0, y0 = 0, h = 1;
  std::vector<std::uint8_t> cell;
  std::uint8_t& at(int x, int y) { return cell[static_cast<std::size_t>(y) * nx + x]; }
  std::uint8_t at(int x, int y) const { return cell[static_cast<std::size_t>(y) * nx + x]; }
  bool in(int x, int y) const { return x >= 0 && y >= 0 && x < nx && y < ny; }
  Vec2 corner(int x, int y) const { return {x0 + x * h, y0 + y * h}; }
  Vec2 centre(int x, int y) const { return {x0 + (x + 0.5) * h, y0 + (y + 0.5) * h}; }
};

// Squared Euclidean distance transform along one line (Felzenszwalb &
// Huttenlocher): f (#n, inf where unset) → d.
void edt_line(const double* f, double* d, int n, int* v, double* z) {
  int k = 0;
  v[0] = 0, z[0] = -1e300, z[1] = 1e300;
  const auto meet = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (k > 0 && s <= z[k]) s = meet(q, v[--k]);
    if (s <= z[k]) {  // k == 0: q's parabola is below everywhere so far
      v[0] = q, z[0] = -1e300, z[1] = 1e300;
      continue;
    }
    ++k;
    v[k] = q, z[k] = s, z[k + 1] = 1e300;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = (q - v[k]) * double(q - v[k]) + f[v[k]];
  }
}

// Cells within `radius` (centre to centre) of a set cell.
Grid dilate(const Grid& g, double radius) {
  const int nmax = std::max(g.nx, g.ny);
  std::vector<double> f(static_cast<std::size_t>(nmax)), d(static_cast<std::size_t>(nmax)),
      z(static_cast<std::size_t>(nmax) + 1);
  std::vector<int> v(static_cast<std::size_t>(nmax));
  std::vector<double> dist(g.cell.size());
  for (int y = 0; y < g.ny; ++y) {
    for (int x = 0; x < g.nx; ++x) f[x] = g.at(x, y) ? 0.0 : 1e20;
    edt_line(f.data(), d.data(), g.nx, v.data(), z.data());
    for (int x = 0; x < g.nx; ++x) dist[static_cast<std::size_t>(y) * g.nx + x] = d[x];
  }
  Grid out = g;
  const double r2 = (radius / g.h) * (radius / g.h) + 1e-9;
  for (int x = 0; x < g.nx; ++x) {
    for (int y = 0; y < g.ny; ++y) f[y] = dist[static_cast<std::size_t>(y) * g.nx + x];
    edt_line(f.data(), d.data(), g.ny, v.data(), z.data());
    for (int y = 0; y < g.ny; ++y) out.at(x, y) = d[y] <= r2 ? 1 : 0;
  }
  return out;
}

Grid erode(const Grid& g, double radius) {
  Grid inv = g;
  for (auto& c : inv.cell) c = !c;
  Grid d = dilate(inv, radius);
  for (auto& c : d.cell) c = !c;
  return d;
}

// The cells whose centres lie in the convex hull of the points.
Grid convex_cells(const Grid& g, std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  Grid out = g;
  std::fill(out.cell.begin(), out.cell.end(), 0);
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x)
      if (g.at(x, y) || (hull.size() >= 3 && point_in_polygon(hull, g.centre(x, y)))) out.at(x, y) = 1;
  return out;
}

// 4-connected components of set cells; returns their count.
int components(const Grid& g) {
  std::vector<int> label(g.cell.size(), -1);
  std::vector<std::pair<int, int>> stack;
  int count = 0;
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x) {
      if (!g.at(x, y) || label[static_cast<std::size_t>(y) * g.nx + x] >= 0) continue;
      stack.emplace_back(x, y);
      label[static_cast<std::size_t>(y) * g.nx + x] = count;
      while (!stack.empty()) {
        const auto [cx, cy] = stack.back();
        stack.pop_back();
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
          const int qx = cx + d[0], qy = cy + d[1];
          if (!g.in(qx, qy) || !g.at(qx, qy)) continue;
          int& l = label[static_cast<std::size_t>(qy) * g.nx + qx];
          if (l < 0) l = count, stack.emplace_back(qx, qy);
        }
      }
      ++count;
    }
  return count;
}

// Sets every cell not 4-connected to the grid border through unset cells.
void fill_holes(Grid& g) {
  std::vector<std::uint8_t> outside(g.cell.size(), 0);
  std::vector<std::pair<int, int>> stack;
  const auto seed = [&](int x, int y) {
    if (!g.at(x, y) && !outside[static_cast<std::size_t>(y) * g.nx + x])
      outside[static_cast<std::size_t>(y) * g.nx + x] = 1, stack.emplace_back(x, y);
  };
  for (int x = 0; x < g.nx; ++x) seed(x, 0), seed(x, g.ny - 1);
  for (int y = 0; y < g.ny; ++y) seed(0, y), seed(g.nx - 1, y);
  while (!stack.empty()) {
    const auto [cx, cy] = stack.back();
    stack.pop_back();
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& d : nb)
      if (g.in(cx + d[0], cy + d[1])) seed(cx + d[0], cy + d[1]);
  }
  for (std::size_t k = 0; k < g.cell.size(); ++k)
    if (!outside[k]) g.cell[k] = 1;
}

// Removes diagonal-only contacts (2×2 blocks set on one diagonal only) by
// setting one more cell, so the boundary is a simple curve.
void fix_pinches(Grid& g) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y + 1 < g.ny; ++y)
      for (int x = 0; x + 1 < g.nx; ++x) {
        const bool a = g.at(x, y), b = g.at(x + 1, y), c = g.at(x, y + 1), d = g.at(x + 1, y + 1);
        if ((a && d && !b && !c) || (b && c && !a && !d)) {
          g.at(x + 1, y) = 1;
          changed = true;
        }
      }
  }
}

// The boundary of a 4-connected, hole-free, pinch-free set, counter-clockwise,
// as grid corners with collinear corners dropped.
std::vector<Vec2> trace(const Grid& g) {
  // Directed boundary edges with the set on the left; one outgoing edge per corner.
  const int cx = g.nx + 1;
  std::vector<int> next(static_cast<std::size_t>(cx) * (g.ny + 1), -1);
  const auto id = [&](int x, int y) { return y * cx + x; };
  const auto set = [&](int x, int y) { return g.in(x, y) && g.at(x, y); };
  int start = -1;
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x) {
      if (!set(x, y)) continue;
      if (!set(x, y - 1)) next[id(x, y)] = id(x + 1, y), start = start < 0 ? id(x, y) : start;  // bottom, →
      if (!set(x + 1, y)) next[id(x + 1, y)] = id(x + 1, y + 1);                                // right, ↑
      if (!set(x, y + 1)) next[id(x + 1, y + 1)] = id(x, y + 1);                                // top, ←
      if (!set(x - 1, y)) next[id(x, y + 1)] = id(x, y);                                        // left, ↓
    }
  std::vector<Vec2> poly;
  if (start < 0) return poly;
  int v = start;
  do {
    poly.push_back(g.corner(v % cx, v / cx));
    v = next[v];
  } while (v != start && v >= 0 && poly.size() <= next.size());
  // Drop collinear corners.
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = poly[(k + n - 1) % n], b = poly[k], c = poly[(k + 1) % n];
    if (std::abs(cross(b - a, c - b)) > 1e-12 * g.h * g.h) out.push_back(b);
  }
  return out;
}

// Greedy vertex removal (smallest triangle first) keeping the polygon
// simple and every occupied base cell `clearance` inside.
struct Simplifier {
  const Grid& base;                    // cells holding selected points
  const std::vector<Vec2>& points;     // the points
  const std::vector<int>& cell_start;  // #cells + 1: the points of cell c are order[cell_start[c] … cell_start[c+1])
  const std::vector<int>& order;
  double clearance;  // required distance from every point to the boundary

  bool removable(const std::vector<Vec2>& poly, std::size_t k) const {
    const std::size_t n = poly.size();
    const Vec2 a = poly[(k + n - 1) % n], v = poly[k], b = poly[(k + 1) % n];
    const bool convex = cross(v - a, b - v) > 0;
    // The new edge must not cross any other edge.
    for (std::size_t e = 0; e < n; ++e) {
      const std::size_t f = (e + 1) % n;
      // Skip the two edges that go away and the two that share an end (a or b) with the new edge.
      if (e == k || f == k || e == (k + 1) % n || f == (k + n - 1) % n) continue;
      if (segments_intersect(a, b, poly[e], poly[f])) return false;
    }
    // Nor come closer than the clearance to a selected point, nor (for a
    // convex vertex) cut one off.
    const double x0 = std::min({a.x, v.x, b.x}) - clearance, x1 = std::max({a.x, v.x, b.x}) + clearance;
    const double y0 = std::min({a.y, v.y, b.y}) - clearance, y1 = std::max({a.y, v.y, b.y}) + clearance;
    const int ix0 = std::max(0, static_cast<int>(std::floor((x0 - base.x0) / base.h)));
    const int ix1 = std::min(base.nx - 1, static_cast<int>(std::floor((x1 - base.x0) / base.h)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((y0 - base.y0) / base.h)));
    const int iy1 = std::min(base.ny - 1, static_cast<int>(std::floor((y1 - base.y0) / base.h)));
    const std::vector<Vec2> tri{a, v, b};
    for (int y = iy0; y <= iy1; ++y)
      for (int x = ix0; x <= ix1; ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * base.nx + x;
        for (int q = cell_start[c]; q < cell_start[c + 1]; ++q) {
          const Vec2 p = points[order[q]];
          if (norm(p - closest_on_segment(a, b, p)) < clearance) return false;
          if (convex && point_in_polygon(tri, p)) return false;
        }
      }
    return true;
  }

  void run(std::vector<Vec2>& poly, std::size_t max_vertices) const {
    while (poly.size() > max_vertices && poly.size() > 3) {
      const std::size_t n = poly.size();
      std::vector<std::pair<double, std::size_t>> cost(n);
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2 a = poly[(k + n - 1) % n], v = poly[k], b = poly[(k + 1) % n];
        cost[k] = {std::abs(cross(v - a, b - a)), k};
      }
      std::sort(cost.begin(), cost.end());
      std::vector<std::uint8_t> drop(n, 0), touched(n, 0);
      std::size_t dropped = 0;
      for (const auto& [c, k] : cost) {
        if (n - dropped <= max_vertices) break;
        if (touched[k]) continue;
        // Check against the polygon with this pass's earlier drops applied.
        std::vector<Vec2> cur;
        std::size_t kk = 0;
        cur.reserve(n - dropped);
        for (std::size_t j = 0; j < n; ++j) {
          if (drop[j]) continue;
          if (j == k) kk = cur.size();
          cur.push_back(poly[j]);
        }
        if (!removable(cur, kk)) continue;
        drop[k] = 1, ++dropped;
        touched[k] = touched[(k + 1) % n] = touched[(k + n - 1) % n] = 1;
      }
      if (dropped == 0) break;
      std::vector<Vec2> next;
      for (std::size_t j = 0; j < n; ++j)
        if (!drop[j]) next.push_back(poly[j]);
      poly.swap(next);
    }
  }
};

// The traced outline of the points' cells dilated by `reach`, closed into
// one piece without holes.
std::vector<Vec2> outline(const Grid& base, const std::vector<Vec2>& points, double reach, double margin,
                          double extent) {
  Grid shape = dilate(base, reach);
  for (double extra = margin; components(shape) > 1; extra *= 1.5) {
    if (extra > 0.5 * extent) {
      // Pieces too far apart to bridge: the margin around their convex hull.
      shape = dilate(convex_cells(base, points), reach);
      break;
    }
    Grid closed = erode(dilate(shape, extra), extra);
    for (std::size_t k = 0; k < closed.cell.size(); ++k) closed.cell[k] |= shape.cell[k];
    if (components(closed) == 1) shape = std::move(closed);
  }
  fill_holes(shape);
  fix_pinches(shape);
  std::vector<Vec2> poly = trace(shape);
  if (poly.size() < 3) throw base::Error("concave hull: could not trace the selection's outline");
  return poly;
}

}  // namespace

std::vector<Vec2> concave_hull(const std::vector<Vec2>& points, const HullOptions& o) {
  if (points.empty()) throw base::Error("concave hull: no points selected");
  if (!(std::isfinite(o.margin) && o.margin > 0))
    throw base::Error("concave hull: margin must be positive and finite, got " + std::to_string(o.margin));
  if (o.max_vertices < 4)
    throw base::Error("concave hull: max_vertices must be at least 4, got " + std::to_string(o.max_vertices));
  double x0 = points[0].x, x1 = x0, y0 = points[0].y, y1 = y0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec2 p = points[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw base::Error("concave hull: point " + std::to_string(k) + " is not finite");
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // Cells of a quarter of the margin, at most ~1200 across.
  const double extent = std::max(x1 - x0, y1 - y0);
  double h = std::max(o.margin / 4, extent / 1200);
  const double pad = 4 * o.margin + 6 * h + 0.5 * extent;  // room for closing gaps up to half the extent
  Grid base;
  base.h = h;
  base.x0 = x0 - pad, base.y0 = y0 - pad;
  base.nx = static_cast<int>(std::ceil((x1 - x0 + 2 * pad) / h)) + 1;
  base.ny = static_cast<int>(std::ceil((y1 - y0 + 2 * pad) / h)) + 1;
  base.cell.assign(static_cast<std::size_t>(base.nx) * base.ny, 0);
  for (const Vec2& p : points)
    base.at(std::clamp(static_cast<int>((p.x - base.x0) / h), 0, base.nx - 1),
            std::clamp(static_cast<int>((p.y - base.y0) / h), 0, base.ny - 1)) = 1;

  // Dilate by the margin; close gaps until one piece (closing keeps the
  // dilated set and fills the gaps between pieces).
  // The points of each cell (counting sort), for the exact clearance test.
  std::vector<int> cell_start(base.cell.size() + 1, 0), order(points.size());
  const auto cell_of = [&](Vec2 p) {
    return static_cast<std::size_t>(std::clamp(static_cast<int>((p.y - base.y0) / h), 0, base.ny - 1)) * base.nx +
           static_cast<std::size_t>(std::clamp(static_cast<int>((p.x - base.x0) / h), 0, base.nx - 1));
  };
  for (const Vec2& p : points) ++cell_start[cell_of(p) + 1];
  for (std::size_t c = 0; c < base.cell.size(); ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t k = 0; k < points.size(); ++k) order[fill[cell_of(points[k])]++] = static_cast<int>(k);
  }
  // Dilated by the margin, the traced outline (along cell edges) keeps
  // about margin − 1.2 cells from every point; the simplification may come
  // down to margin/2.
  const double reach = o.margin;
  // Wider outlines are smoother and simplify further: widen until the
  // vertex limit is met (up to 3× the margin), keep the fewest vertices.
  std::vector<Vec2> best;
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::vector<Vec2> poly = outline(base, points, reach * std::pow(1.35, attempt), o.margin, extent);
    const Simplifier s{base, points, cell_start, order, 0.5 * o.margin};
    s.run(poly, static_cast<std::size_t>(o.max_vertices));
    if (best.empty() || poly.size() < best.size()) best = std::move(poly);
    if (best.size() <= static_cast<std::size_t>(o.max_vertices)) break;
  }
  if (signed_area2(best) < 0) std::reverse(best.begin(), best.end());
  return best;
}

}  // namespace troupe::crowd
