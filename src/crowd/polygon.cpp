#include "crowd/polygon.h"

#include <algorithm>
#include <limits>

namespace troupe::crowd {

double signed_area2(const std::vector<Vec2>& poly) {
  double a = 0;
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k) a += cross(poly[k], poly[(k + 1) % n]);
  return a;
}

Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p, double* t) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double s = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  if (t) *t = s;
  return a + s * ab;
}

double distance_to_boundary(const std::vector<Vec2>& poly, Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = poly.size();
  for (std::size_t k = 0; k < n; ++k)
    best = std::min(best, norm(p - closest_on_segment(poly[k], poly[(k + 1) % n], p)));
  return best;
}

bool point_in_polygon(const std::vector<Vec2>& poly, Vec2 p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t k = 0, j = n - 1; k < n; j = k++) {
    const Vec2 a = poly[j], b = poly[k];
    // On the edge: inside.
    const Vec2 ab = b - a, ap = p - a;
    const double c = cross(ab, ap);
    const double scale = std::max({std::abs(ab.x), std::abs(ab.y), 1.0});
    if (std::abs(c) <= 1e-12 * scale * scale && dot(ap, ab) >= 0 && dot(ap, ab) <= dot(ab, ab)) return true;
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

namespace {
double orient(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }
bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
int sign(double v) { return (v > 0) - (v < 0); }
}  // namespace

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = sign(orient(a, b, c)), o2 = sign(orient(a, b, d));
  const int o3 = sign(orient(c, d, a)), o4 = sign(orient(c, d, b));
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

EdgePair first_self_intersection(const std::vector<Vec2>& poly) {
  const int n = static_cast<int>(poly.size());
  for (int k = 0; k < n; ++k)
    if (poly[k] == poly[(k + 1) % n]) return {k, k};
  for (int i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    for (int j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) {
        // Adjacent edges share one vertex s; they intersect elsewhere only
        // when they fold back onto each other (collinear, same side of s).
        const bool wrap = !(j == i + 1);
        const Vec2 sv = wrap ? a : b;
        const Vec2 p0 = wrap ? poly[j] : a;
        const Vec2 p1 = wrap ? b : poly[(j + 1) % n];
        if (orient(p0, sv, p1) == 0 && dot(p0 - sv, p1 - sv) > 0) return {i, j};
        continue;
      }
      if (segments_intersect(a, b, poly[j], poly[(j + 1) % n])) return {i, j};
    }
  }
  return {};
}

}  // namespace troupe::crowd
