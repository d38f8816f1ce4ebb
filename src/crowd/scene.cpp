#include "crowd/scene.h"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <unordered_map>

namespace troupe::crowd {

namespace {

// The shortest text that reads back as the same double ("4.2", "1e-300", "nan").
std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string pt(Vec2 p) { return "(" + num(p.x) + ", " + num(p.y) + ")"; }

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// "" for a finite point within ±kMaxSceneExtent, else what is wrong with it.
std::string point_problem(Vec2 p) {
  static_assert(kMaxSceneExtent == 1e9, "the messages below name the bound");
  if (!finite(p)) return "is not finite";
  if (std::abs(p.x) > kMaxSceneExtent || std::abs(p.y) > kMaxSceneExtent) return "reaches beyond ±1e9 m";
  return "";
}

std::string idx(const char* array, std::size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Checks the character and point indices of one interaction (spatial or temporal).
template <typename Interaction>
void check_ends(const Scene& s, const Interaction& it, const char* kind, const char* array, std::size_t n) {
  const std::string name = std::string(kind) + " interaction " + std::to_string(n);
  const std::string where = idx(array, n);
  const long long chars = static_cast<long long>(s.characters.size());
  const auto character = [&](const char* key, int c) {
    if (c < 0 || c >= chars)
      throw SceneError(name + ": " + key + " = " + std::to_string(c) + " names no character (the scene has " +
                           std::to_string(chars) + ")",
                       where + "." + key);
  };
  character("a", it.a);
  character("b", it.b);
  const auto point = [&](const char* key, int c, int k) {
    const Character& ch = s.characters[static_cast<std::size_t>(c)];
    if (k < 0 || k >= static_cast<long long>(ch.path.size()))
      throw SceneError(name + ": " + key + " = " + std::to_string(k) + " is not a path point of character " +
                           std::to_string(c) + " (id " + std::to_string(ch.id) + ", " +
                           plural(ch.path.size(), "point", "points") + ")",
                       where + "." + key);
  };
  point("i", it.a, it.i);
  point("j", it.b, it.j);
  if (it.a == it.b)
    throw SceneError(name + ": ties character " + std::to_string(it.a) + " (id " +
                         std::to_string(s.characters[static_cast<std::size_t>(it.a)].id) + ") to itself",
                     where);
}

}  // namespace

long long Scene::path_points() const {
  long long n = 0;
  for (const Character& c : characters) n += static_cast<long long>(c.path.size());
  return n;
}

Vec2 path_tangent(const Character& c, int k) {
  const long long n = static_cast<long long>(c.path.size());
  if (k < 0 || k >= n)
    throw base::Error("path_tangent: point " + std::to_string(k) + " is not on the path of character id " +
                      std::to_string(c.id) + " (" + std::to_string(n) + " points)");
  if (n == 1) return {};
  const std::size_t lo = k == 0 ? 0 : static_cast<std::size_t>(k) - 1;
  const std::size_t hi = k == n - 1 ? static_cast<std::size_t>(k) : static_cast<std::size_t>(k) + 1;
  return {c.path[hi].x - c.path[lo].x, c.path[hi].y - c.path[lo].y};
}

void validate(const Scene& s) {
  if (!(std::isfinite(s.fps) && s.fps > 0))
    throw SceneError("fps must be positive and finite, got " + num(s.fps), "fps");
  if (s.fps > kMaxSceneFps) throw SceneError("fps must be at most " + num(kMaxSceneFps) + ", got " + num(s.fps), "fps");

  std::unordered_map<long, std::size_t> first_with_id;
  first_with_id.reserve(s.characters.size());
  for (std::size_t n = 0; n < s.characters.size(); ++n) {
    const Character& c = s.characters[n];
    const std::string name = "character " + std::to_string(n) + " (id " + std::to_string(c.id) + ")";
    const std::string where = idx("characters", n);
    if (const auto [it, inserted] = first_with_id.emplace(c.id, n); !inserted)
      throw SceneError(name + ": id already used by character " + std::to_string(it->second), where + ".id");
    if (c.start_frame < -kMaxStartFrame || c.start_frame > kMaxStartFrame)
      throw SceneError(name + ": start_frame " + std::to_string(c.start_frame) + " is beyond ±" +
                           std::to_string(kMaxStartFrame) + " frames",
                       where + ".start_frame");
    if (c.path.size() < 2)
      throw SceneError(name + ": " + plural(c.path.size(), "path point", "path points") + ", expected at least 2",
                       where + ".path");
    if (c.time.size() != c.path.size())
      throw SceneError(name + ": time track has " + plural(c.time.size(), "value", "values") + " for " +
                           std::to_string(c.path.size()) + " path points",
                       where + ".time");
    for (std::size_t k = 0; k < c.path.size(); ++k)
      if (const std::string why = point_problem(c.path[k]); !why.empty())
        throw SceneError(name + ": path point " + std::to_string(k) + " " + why + " " + pt(c.path[k]),
                         where + ".path[" + std::to_string(k) + "]");
    for (std::size_t k = 0; k < c.time.size(); ++k) {
      if (!std::isfinite(c.time[k]))
        throw SceneError(name + ": time of point " + std::to_string(k) + " is not finite (" + num(c.time[k]) + ")",
                         where + ".time[" + std::to_string(k) + "]");
      if (std::abs(c.time[k]) > kMaxSceneExtent)
        throw SceneError(
            name + ": time of point " + std::to_string(k) + " reaches beyond ±1e9 s (" + num(c.time[k]) + ")",
            where + ".time[" + std::to_string(k) + "]");
      if (k > 0 && !(c.time[k] > c.time[k - 1]))
        throw SceneError(name + ": time track not strictly increasing at point " + std::to_string(k) + " (" +
                             num(c.time[k]) + " s after " + num(c.time[k - 1]) + " s)",
                         where + ".time[" + std::to_string(k) + "]");
    }
    if (!std::isfinite(c.heading_offset_deg))
      throw SceneError(name + ": heading_offset_deg is not finite (" + num(c.heading_offset_deg) + ")",
                       where + ".heading_offset_deg");
    if (!std::isfinite(c.clip_phase_s) || std::abs(c.clip_phase_s) > kMaxSceneExtent)
      throw SceneError(
          name + ": clip_phase_s is not a finite number of seconds within ±1e9 (" + num(c.clip_phase_s) + ")",
          where + ".clip_phase_s");
  }

  for (std::size_t n = 0; n < s.spatial.size(); ++n) {
    const SpatialInteraction& it = s.spatial[n];
    check_ends(s, it, "spatial", "spatial", n);
    const std::string name = "spatial interaction " + std::to_string(n);
    if (const std::string why = point_problem({it.cx, it.cy}); !why.empty())
      throw SceneError(name + ": c = " + pt({it.cx, it.cy}) + " " + why, idx("spatial", n) + ".c");
    if (const std::string why = point_problem({it.dx, it.dy}); !why.empty())
      throw SceneError(name + ": d = " + pt({it.dx, it.dy}) + " " + why, idx("spatial", n) + ".d");
  }
  for (std::size_t n = 0; n < s.temporal.size(); ++n) {
    const TemporalInteraction& it = s.temporal[n];
    check_ends(s, it, "temporal", "temporal", n);
    if (!std::isfinite(it.g))
      throw SceneError("temporal interaction " + std::to_string(n) + ": g = " + num(it.g) + " is not finite",
                       idx("temporal", n) + ".g");
  }

  for (std::size_t n = 0; n < s.obstacles.size(); ++n) {
    const Obstacle& o = s.obstacles[n];
    const std::string name = "obstacle " + std::to_string(n);
    const std::string where = idx("obstacles", n) + ".polygon";
    if (o.polygon.size() < 3)
      throw SceneError(name + ": " + plural(o.polygon.size(), "vertex", "vertices") + ", expected at least 3", where);
    for (std::size_t k = 0; k < o.polygon.size(); ++k)
      if (const std::string why = point_problem(o.polygon[k]); !why.empty())
        throw SceneError(name + ": vertex " + std::to_string(k) + " " + why + " " + pt(o.polygon[k]),
                         where + "[" + std::to_string(k) + "]");
  }

  for (std::size_t n = 0; n < s.regions.size(); ++n) {
    const Region& g = s.regions[n];
    const std::string name = "region " + std::to_string(n);
    const std::string where = idx("regions", n);
    if (g.polygon.size() < 3)
      throw SceneError(name + ": " + plural(g.polygon.size(), "vertex", "vertices") + ", expected at least 3",
                       where + ".polygon");
    for (std::size_t k = 0; k < g.polygon.size(); ++k)
      if (const std::string why = point_problem(g.polygon[k]); !why.empty())
        throw SceneError(name + ": vertex " + std::to_string(k) + " " + why + " " + pt(g.polygon[k]),
                         where + ".polygon[" + std::to_string(k) + "]");
    if (!(g.speed_factor > 0 && g.speed_factor <= 1))
      throw SceneError(name + ": speed_factor = " + num(g.speed_factor) + ", expected a number in (0, 1]",
                       where + ".speed_factor");
    if (!(g.ramp >= 0) || !std::isfinite(g.ramp) || g.ramp > kMaxSceneExtent)
      throw SceneError(name + ": ramp = " + num(g.ramp) + ", expected a finite number of metres ≥ 0", where + ".ramp");
  }

  for (std::size_t n = 0; n < s.cages.size(); ++n) {
    const CageShape& c = s.cages[n];
    const std::string name = "cage " + std::to_string(n);
    const std::string where = idx("cages", n) + ".boundary";
    if (c.boundary.size() < 3)
      throw SceneError(name + ": " + plural(c.boundary.size(), "vertex", "vertices") + ", expected at least 3", where);
    double area2 = 0;
    for (std::size_t k = 0; k < c.boundary.size(); ++k) {
      const Vec2 p = c.boundary[k], q = c.boundary[(k + 1) % c.boundary.size()];
      if (const std::string why = point_problem(p); !why.empty())
        throw SceneError(name + ": vertex " + std::to_string(k) + " " + why + " " + pt(p),
                         where + "[" + std::to_string(k) + "]");
      area2 += p.x * q.y - q.x * p.y;
    }
    if (!(std::abs(area2) > 1e-12)) throw SceneError(name + ": the boundary encloses no area", where);
  }

  if (!s.track_order.empty()) {
    if (s.track_order.size() != s.characters.size())
      throw SceneError("track_order lists " + std::to_string(s.track_order.size()) + " tracks for " +
                           plural(s.characters.size(), "character", "characters"),
                       "track_order");
    std::vector<char> seen(s.characters.size(), 0);
    for (std::size_t n = 0; n < s.track_order.size(); ++n) {
      const int c = s.track_order[n];
      if (c < 0 || static_cast<std::size_t>(c) >= s.characters.size() || seen[static_cast<std::size_t>(c)])
        throw SceneError("track_order[" + std::to_string(n) + "] = " + std::to_string(c) +
                             (c >= 0 && static_cast<std::size_t>(c) < s.characters.size() ? " is listed twice"
                                                                                          : " names no character"),
                         "track_order[" + std::to_string(n) + "]");
      seen[static_cast<std::size_t>(c)] = 1;
    }
  }
}

int Scene::track_row(int c) const {
  if (track_order.empty()) return c;
  for (std::size_t n = 0; n < track_order.size(); ++n)
    if (track_order[n] == c) return static_cast<int>(n);
  return -1;
}

namespace {
Vec2 r90(Vec2 a) { return {-a.y, a.x}; }
double len(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
// (c_x, c_y) with d = c_x·t + c_y·R90·t; false when t ≈ 0.
bool solve_offset(Vec2 d, Vec2 t, double& cx, double& cy) {
  const double t2 = t.x * t.x + t.y * t.y;
  if (!(t2 > 1e-12)) return false;
  cx = (d.x * t.x + d.y * t.y) / t2;
  cy = (d.x * -t.y + d.y * t.x) / t2;
  return true;
}
}  // namespace

bool exact_spatial_interaction(const Scene& scene, int a, int i, int b, int j, SpatialInteraction& out) {
  const Character& ca = scene.characters[static_cast<std::size_t>(a)];
  const Character& cb = scene.characters[static_cast<std::size_t>(b)];
  const Vec2 pa = ca.path[static_cast<std::size_t>(i)], pb = cb.path[static_cast<std::size_t>(j)];
  SpatialInteraction s{a, i, b, j, 0, 0, 0, 0};
  if (!solve_offset({pa.x - pb.x, pa.y - pb.y}, path_tangent(cb, j), s.cx, s.cy) ||
      !solve_offset({pb.x - pa.x, pb.y - pa.y}, path_tangent(ca, i), s.dx, s.dy))
    return false;
  out = s;
  return true;
}

double spatial_residual(const Scene& scene, const SpatialInteraction& it) {
  const Character& a = scene.characters[static_cast<std::size_t>(it.a)];
  const Character& b = scene.characters[static_cast<std::size_t>(it.b)];
  const Vec2 pa = a.path[static_cast<std::size_t>(it.i)], pb = b.path[static_cast<std::size_t>(it.j)];
  const Vec2 ta = path_tangent(a, it.i), tb = path_tangent(b, it.j);
  const Vec2 qa{pb.x + it.cx * tb.x + it.cy * r90(tb).x, pb.y + it.cx * tb.y + it.cy * r90(tb).y};
  const Vec2 qb{pa.x + it.dx * ta.x + it.dy * r90(ta).x, pa.y + it.dx * ta.y + it.dy * r90(ta).y};
  return std::max(len({pa.x - qa.x, pa.y - qa.y}), len({pb.x - qb.x, pb.y - qb.y}));
}

double max_partner_distance_change(const Scene& before, const Scene& after) {
  const auto distance = [](const Scene& s, const SpatialInteraction& it) {
    const Vec2 pa = s.characters[static_cast<std::size_t>(it.a)].path[static_cast<std::size_t>(it.i)];
    const Vec2 pb = s.characters[static_cast<std::size_t>(it.b)].path[static_cast<std::size_t>(it.j)];
    return len({pa.x - pb.x, pa.y - pb.y});
  };
  double worst = 0;
  for (const auto& it : after.spatial) worst = std::max(worst, std::fabs(distance(after, it) - distance(before, it)));
  return worst;
}

double max_spatial_residual(const Scene& scene) {
  double worst = 0;
  for (const auto& it : scene.spatial) worst = std::max(worst, spatial_residual(scene, it));
  return worst;
}

}  // namespace troupe::crowd
