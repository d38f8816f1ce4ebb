#include "crowd/track_fit.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// A polyline parametrised by arc length.
class ArcCurve {
 public:
  explicit ArcCurve(const std::vector<Vec2>& pts) {
    for (const Vec2& p : pts) {
      if (!finite(p)) throw base::Error("fit: a curve point is not finite");
      if (!pts_.empty() && norm(p - pts_.back()) < 1e-9) continue;
      s_.push_back(pts_.empty() ? 0.0 : s_.back() + norm(p - pts_.back()));
      pts_.push_back(p);
    }
    if (pts_.size() < 2) throw base::Error("fit: the curve needs at least 2 distinct points");
  }
  double length() const { return s_.back(); }
  // The point at arc length s; beyond the ends, on along the end segments.
  Vec2 at(double s) const {
    std::size_t k = 0;
    if (s >= s_.back())
      k = pts_.size() - 2;
    else if (s > 0)
      k = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1;
    const double len = s_[k + 1] - s_[k];
    return pts_[k] + ((s - s_[k]) / len) * (pts_[k + 1] - pts_[k]);
  }
  // The unit direction over ±h about s (clamped to the curve; past an end,
  // the last h of it).
  Vec2 direction(double s, double h) const {
    double s0 = std::clamp(s - h, 0.0, length()), s1 = std::clamp(s + h, 0.0, length());
    if (s1 - s0 < 1e-9) {
      if (s <= 0)
        s0 = 0, s1 = std::min(length(), h);
      else
        s0 = std::max(0.0, length() - h), s1 = length();
    }
    const Vec2 d = at(s1) - at(s0);
    return (1.0 / norm(d)) * d;
  }

 private:
  std::vector<Vec2> pts_;
  std::vector<double> s_;
};

}  // namespace

std::vector<Vec2> carry_along_curve(const std::vector<Vec2>& points, Vec2 a, Vec2 b, const std::vector<Vec2>& curve) {
  if (!finite(a) || !finite(b)) throw base::Error("fit: the axis is not finite");
  const double len = norm(b - a);
  if (!(len > 1e-9)) throw base::Error("fit: the axis's two points must differ");
  const Vec2 u = (1.0 / len) * (b - a);
  const ArcCurve c(curve);
  constexpr double kNormalSpan = 1.0;  // metres either side
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (const Vec2& p : points) {
    if (!finite(p)) throw base::Error("fit: a point is not finite");
    const double s = dot(p - a, u), d = cross(u, p - a);
    const Vec2 t = c.direction(s, kNormalSpan);
    out.push_back(c.at(s) + d * rot90(t));
  }
  return out;
}

std::vector<Vec2> subdivide_polygon(const std::vector<Vec2>& polygon, double max_edge) {
  if (!(max_edge > 0) || !std::isfinite(max_edge)) throw base::Error("fit: the edge length must be positive");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const int pieces = std::max(1, static_cast<int>(std::ceil(norm(b - a) / max_edge)));
    for (int k = 0; k < pieces; ++k) out.push_back(a + (static_cast<double>(k) / pieces) * (b - a));
  }
  return out;
}

int slow_down_in_region(Scene& scene, const std::vector<Vec2>& polygon, double factor, double ramp) {
  if (!(factor > 0 && factor <= 1)) throw base::Error("slow_region: the speed factor must be in (0, 1]");
  if (!(ramp >= 0) || !std::isfinite(ramp)) throw base::Error("slow_region: the ramp must be ≥ 0 metres");
  if (polygon.size() < 3) throw base::Error("slow_region: the region needs at least 3 vertices");
  for (const Vec2& v : polygon)
    if (!finite(v)) throw base::Error("slow_region: a vertex is not finite");
  int slowed = 0;
  for (Character& c : scene.characters) {
    double delay = 0;
    std::vector<double> t = c.time;
    for (std::size_t k = 1; k < c.path.size(); ++k) {
      const Vec2 mid = 0.5 * (c.path[k - 1] + c.path[k]);
      double w = 0;
      if (point_in_polygon(polygon, mid))
        w = 1;
      else if (ramp > 0)
        w = std::max(0.0, 1.0 - distance_to_boundary(polygon, mid) / ramp);
      const double step = c.time[k] - c.time[k - 1];
      delay += w * step * (1 / factor - 1);
      t[k] = c.time[k] + delay;
    }
    if (delay > 0) {
      c.time = std::move(t);
      ++slowed;
    }
  }
  return slowed;
}

}  // namespace troupe::crowd
