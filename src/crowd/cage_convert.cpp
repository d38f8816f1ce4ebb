#include "crowd/cage_convert.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "crowd/cage_binding.h"
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

// One track's selected frames: row, and the time span of the band on it.
struct RowSpan {
  int row = 0;
  double lo = 0, hi = 0;  // seconds
};

// Drops repeated and collinear vertices of a closed polygon.
std::vector<Vec2> clean(const std::vector<Vec2>& poly) {
  std::vector<Vec2> out = poly;
  for (bool changed = true; changed && out.size() >= 3;) {
    changed = false;
    for (std::size_t k = 0; k < out.size() && out.size() >= 3; ++k) {
      const std::size_t n = out.size();
      const Vec2 a = out[(k + n - 1) % n], b = out[k], c = out[(k + 1) % n];
      if (b == a || std::abs(cross(b - a, c - b)) <= 1e-12 * (1 + norm(b - a) * norm(c - b))) {
        out.erase(out.begin() + static_cast<long>(k));
        changed = true;
      }
    }
  }
  return out;
}

// The band polygon of the header, or nothing when the selection is not
// one run per track on adjacent rows with overlapping spans.
std::optional<std::vector<Vec2>> time_band(const Scene& scene, const CageBinding& b, double margin) {
  std::vector<RowSpan> spans;
  for (std::size_t r = 0; r < b.points.size();) {
    const int c = b.points[r].character;
    std::size_t e = r;
    while (e + 1 < b.points.size() && b.points[e + 1].character == c) ++e;
    if (b.points[e].index - b.points[r].index != static_cast<int>(e - r)) return std::nullopt;  // two runs
    const std::vector<double>& t = scene.characters[c].time;
    const int k0 = b.points[r].index, k1 = b.points[e].index;
    const double d0 = k0 > 0 ? std::min(margin, 0.5 * (t[k0] - t[k0 - 1])) : margin;
    const double d1 = k1 + 1 < static_cast<int>(t.size()) ? std::min(margin, 0.5 * (t[k1 + 1] - t[k1])) : margin;
    spans.push_back({scene.track_row(c), t[k0] - d0, t[k1] + d1});
    r = e + 1;
  }
  std::sort(spans.begin(), spans.end(), [](const RowSpan& a, const RowSpan& c) { return a.row < c.row; });
  for (std::size_t k = 0; k + 1 < spans.size(); ++k) {
    const RowSpan &a = spans[k], &c = spans[k + 1];
    if (c.row != a.row + 1 || !(std::max(a.lo, c.lo) < std::min(a.hi, c.hi))) return std::nullopt;
  }
  constexpr double kOuter = 0.4;  // rows above the top and below the bottom one stay 0.6 outside
  const auto lower = [&](std::size_t k) { return k == 0 ? spans[k].row - kOuter : spans[k].row - 0.5; };
  const auto upper = [&](std::size_t k) { return k + 1 == spans.size() ? spans[k].row + kOuter : spans[k].row + 0.5; };
  // Counter-clockwise (time to the right, rows up): up the right ends,
  // down the left ends.
  std::vector<Vec2> poly;
  for (std::size_t k = 0; k < spans.size(); ++k)
    poly.push_back({spans[k].hi, lower(k)}), poly.push_back({spans[k].hi, upper(k)});
  for (std::size_t k = spans.size(); k-- > 0;)
    poly.push_back({spans[k].lo, upper(k)}), poly.push_back({spans[k].lo, lower(k)});
  poly = clean(poly);
  if (poly.size() < 3 || !first_self_intersection(poly).none() || !(signed_area2(poly) > 0)) return std::nullopt;
  return poly;
}

const char* name(CageDomain d) { return d == CageDomain::space ? "space" : "time"; }

}  // namespace

CageShape convert_cage(const Scene& scene, const CageShape& from, CageDomain to, const HullOptions& hull) {
  if (from.domain == to) throw base::Error(std::string("convert cage: the cage is already a ") + name(to) + " cage");
  if (!(std::isfinite(hull.margin) && hull.margin > 0))
    throw base::Error("convert cage: margin must be positive and finite, got " + std::to_string(hull.margin));
  const CageBinding b = bind_cage(scene, from, BindOptions{0});
  CageShape out;
  out.domain = to;
  if (to == CageDomain::time)
    if (std::optional<std::vector<Vec2>> band = time_band(scene, b, hull.margin)) {
      out.boundary = std::move(*band);
      return out;
    }
  std::vector<Vec2> pts;
  pts.reserve(b.points.size());
  for (const PointRef& p : b.points) pts.push_back(cage_plane_position(scene, to, p));
  out.boundary = concave_hull(pts, hull);
  return out;
}

}  // namespace troupe::crowd
