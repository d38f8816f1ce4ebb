#include "crowd/cage_binding.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "crowd/mvc.h"
#ifdef _OPENMP
#include <omp.h>
#endif
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

double ease(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// Distance along the path (space) or time track (time) between
// consecutive points k and k+1.
double step_length(const Character& c, CageDomain d, int k) {
  if (d == CageDomain::time) return c.time[k + 1] - c.time[k];
  return norm(c.path[k + 1] - c.path[k]);
}

}  // namespace

Vec2 cage_plane_position(const Scene& scene, CageDomain domain, PointRef p) {
  const Character& c = scene.characters[p.character];
  if (domain == CageDomain::space) return c.path[p.index];
  return {c.time[p.index], static_cast<double>(scene.track_row(p.character))};
}

CageBinding bind_cage(const Scene& scene, const CageShape& shape, const BindOptions& o) {
  if (!std::isfinite(o.padding)) throw base::Error("cage: padding must be finite");
  if (shape.boundary.size() < 3) throw base::Error("cage: fewer than 3 boundary vertices");
  CageBinding b;
  b.domain = shape.domain;
  b.rest = shape.boundary;
  const int m = b.boundary_count();
  double x0 = b.rest[0].x, x1 = x0, y0 = b.rest[0].y, y1 = y0;
  for (const Vec2& v : b.rest)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);

  const int nc = static_cast<int>(scene.characters.size());
  std::vector<int> rows_of_track;  // time cages: the row of each character
  if (shape.domain == CageDomain::time) {
    rows_of_track.assign(static_cast<std::size_t>(nc), 0);
    if (scene.track_order.empty())
      for (int c = 0; c < nc; ++c) rows_of_track[c] = c;
    else
      for (int r = 0; r < nc; ++r) rows_of_track[scene.track_order[r]] = r;
  }
  b.char_offset.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (int c = 0; c < nc; ++c)
    b.char_offset[c + 1] = b.char_offset[c] + static_cast<long long>(scene.characters[c].path.size());
  b.row_of.assign(static_cast<std::size_t>(b.char_offset[nc]), -1);

  for (int c = 0; c < nc; ++c) {
    const Character& ch = scene.characters[c];
    const int n = static_cast<int>(ch.path.size());
    std::vector<char> inside(static_cast<std::size_t>(n), 0);
    bool any = false;
    for (int k = 0; k < n; ++k) {
      const Vec2 p =
          shape.domain == CageDomain::space ? ch.path[k] : Vec2{ch.time[k], static_cast<double>(rows_of_track[c])};
      if (p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1) continue;
      inside[k] = point_in_polygon(b.rest, p);
      any = any || inside[k];
    }
    if (!any) continue;
    // Arc length from the start of the path to each point.
    std::vector<double> s(static_cast<std::size_t>(n), 0.0);
    for (int k = 0; k + 1 < n; ++k) s[k + 1] = s[k] + step_length(ch, shape.domain, k);
    const double L = o.padding < 0 ? 0.5 * s[n - 1] : o.padding;
    for (int k = 0; k < n;) {
      if (!inside[k]) {
        ++k;
        continue;
      }
      int e = k;
      while (e + 1 < n && inside[e + 1]) ++e;
      // Run k..e; it crosses the boundary before k unless it starts the
      // path, and after e unless it ends it. The crossing lies between the
      // last outside point and the first inside one: take the midpoint.
      const double in_at = k > 0 ? 0.5 * (s[k - 1] + s[k]) : -std::numeric_limits<double>::infinity();
      const double out_at = e + 1 < n ? 0.5 * (s[e] + s[e + 1]) : std::numeric_limits<double>::infinity();
      for (int q = k; q <= e; ++q) {
        const double Lp = std::min(s[q] - in_at, out_at - s[q]);
        const double g = L > 0 ? ease(Lp / L) : 1.0;
        b.row_of[static_cast<std::size_t>(b.char_offset[c] + q)] = static_cast<int>(b.points.size());
        b.points.push_back({c, q});
        b.base.push_back(shape.domain == CageDomain::space ? ch.path[q]
                                                           : Vec2{ch.time[q], static_cast<double>(rows_of_track[c])});
        b.gamma.push_back(g);
      }
      k = e + 1;
    }
  }
  if (b.points.empty()) throw base::Error("cage: encloses no path point");

  b.weights.resize(b.points.size() * static_cast<std::size_t>(m));
  std::vector<double> lambda(static_cast<std::size_t>(m));
  for (std::size_t r = 0; r < b.points.size(); ++r) {
    mean_value_coordinates(b.rest.data(), m, b.base[r], lambda.data());
    for (int i = 0; i < m; ++i) {
      const double w = b.gamma[r] * lambda[i];
      if (!std::isfinite(w)) throw base::Error("cage: mean value coordinates are not finite (degenerate cage)");
      b.weights[r * m + i] = static_cast<float>(w);
    }
  }
  return b;
}

bool CageDeformJob::Validate() const {
  if (binding == nullptr) return false;
  const std::size_t m = binding->rest.size(), rows = binding->points.size();
  if (deformed.size() != m || out.size() != rows || (!write_to.empty() && write_to.size() != rows)) return false;
  if (binding->weights.size() != rows * m || binding->base.size() != rows) return false;
  for (const Vec2& v : deformed)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) return false;
  return true;
}

bool CageDeformJob::Run() const {
  if (!Validate()) return false;
  const int m = binding->boundary_count();
  const long long rows = binding->enclosed();
  const float* w = binding->weights.data();
  Vec2* o = out.data();
  Vec2* const* slot = write_to.empty() ? nullptr : write_to.data();
  const Vec2* at_bind = binding->base.data();
#ifdef _OPENMP
  const int workers = threads > 0 ? threads : omp_get_max_threads();
#endif
  // Per-vertex moves in float (the hot loop reads #E × #m floats), on the
  // stack, in blocks of kBlock vertices: one block (and one pass) for every
  // cage up to kBlock vertices; larger cages add their blocks' sums.
  constexpr int kBlock = 512;
  float dx[kBlock], dy[kBlock];
  for (int first = 0; first < m || first == 0; first += kBlock) {
    const int count = std::min(kBlock, m - first);
    for (int i = 0; i < count; ++i) {
      dx[i] = static_cast<float>(deformed[static_cast<std::size_t>(first + i)].x - binding->rest[first + i].x);
      dy[i] = static_cast<float>(deformed[static_cast<std::size_t>(first + i)].y - binding->rest[first + i].y);
    }
    const bool initial = first == 0, last = first + kBlock >= m;
#pragma omp parallel for schedule(static) num_threads(workers) if (rows > 4096)
    for (long long r = 0; r < rows; ++r) {
      const float* row = w + r * m + first;
      float sx = 0, sy = 0;
#pragma omp simd reduction(+ : sx, sy)
      for (int i = 0; i < count; ++i) sx += row[i] * dx[i], sy += row[i] * dy[i];
      o[r] = initial ? Vec2{sx, sy} : Vec2{o[r].x + sx, o[r].y + sy};
      if (last && slot) *slot[r] = at_bind[r] + o[r];
    }
    if (m == 0) break;
  }
  return true;
}

std::vector<Vec2*> cage_point_slots(const CageBinding& b, Scene& scene) {
  if (b.domain != CageDomain::space) throw base::Error("cage: point slots are for space cages");
  std::vector<Vec2*> slots(b.points.size());
  for (std::size_t r = 0; r < b.points.size(); ++r)
    slots[r] = &scene.characters[static_cast<std::size_t>(b.points[r].character)]
                    .path[static_cast<std::size_t>(b.points[r].index)];
  return slots;
}

void apply_cage_displacements(const CageBinding& b, const std::vector<Vec2>& d, Scene& scene) {
  if (d.size() != b.points.size()) throw base::Error("cage: displacement count does not match the enclosed points");
  if (b.domain == CageDomain::time) {
    // Check monotone time first so a failure leaves the scene unchanged.
    for (std::size_t r = 0; r < b.points.size(); ++r) {
      const PointRef p = b.points[r];
      const Character& c = scene.characters[p.character];
      const double t = b.base[r].x + d[r].x;
      const auto at = [&](int k) {
        const int rr = b.row({p.character, k});
        return rr >= 0 ? b.base[rr].x + d[rr].x : c.time[k];
      };
      if (!std::isfinite(t) || (p.index > 0 && !(t > at(p.index - 1))))
        throw base::Error("time cage: character " + std::to_string(p.character) + " (id " + std::to_string(c.id) +
                          "): time would stop increasing at point " + std::to_string(p.index));
      if (p.index + 1 < static_cast<int>(c.time.size()) && !(at(p.index + 1) > t))
        throw base::Error("time cage: character " + std::to_string(p.character) + " (id " + std::to_string(c.id) +
                          "): time would stop increasing at point " + std::to_string(p.index + 1));
    }
    for (std::size_t r = 0; r < b.points.size(); ++r)
      scene.characters[b.points[r].character].time[b.points[r].index] = b.base[r].x + d[r].x;
    return;
  }
  for (std::size_t r = 0; r < b.points.size(); ++r) {
    const Vec2 p = b.base[r] + d[r];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw base::Error("cage: a displaced point is not finite");
  }
  for (std::size_t r = 0; r < b.points.size(); ++r)
    scene.characters[b.points[r].character].path[b.points[r].index] = b.base[r] + d[r];
}

}  // namespace troupe::crowd
