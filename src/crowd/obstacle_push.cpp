#include "crowd/obstacle_push.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

void check_clearance(double clearance) {
  if (!(clearance >= 0) || !std::isfinite(clearance))
    throw base::Error("obstacle push: clearance must be a finite number of metres ≥ 0, got " +
                      std::to_string(clearance));
}

void check(const ObstaclePushOptions& o) {
  check_clearance(o.clearance);
  if (!(o.blend_s > 0) || !std::isfinite(o.blend_s))
    throw base::Error("obstacle push: blend must be a positive finite number of seconds, got " +
                      std::to_string(o.blend_s));
  if (o.max_iterations < 1)
    throw base::Error("obstacle push: max_iterations must be ≥ 1, got " + std::to_string(o.max_iterations));
}

double ease(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// An obstacle with its bounding box grown by the clearance and its
// orientation (+1 counter-clockwise, −1 clockwise).
struct Prepared {
  const std::vector<Vec2>* polygon = nullptr;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double orientation = 1;
};

std::vector<Prepared> prepare(const Scene& scene, double clearance) {
  std::vector<Prepared> out;
  for (const Obstacle& ob : scene.obstacles) {
    if (ob.polygon.size() < 3) continue;
    Prepared p;
    p.polygon = &ob.polygon;
    p.x0 = p.x1 = ob.polygon[0].x, p.y0 = p.y1 = ob.polygon[0].y;
    for (const Vec2& v : ob.polygon)
      p.x0 = std::min(p.x0, v.x), p.x1 = std::max(p.x1, v.x), p.y0 = std::min(p.y0, v.y), p.y1 = std::max(p.y1, v.y);
    p.x0 -= clearance, p.y0 -= clearance, p.x1 += clearance, p.y1 += clearance;
    p.orientation = signed_area2(ob.polygon) >= 0 ? 1.0 : -1.0;
    out.push_back(p);
  }
  return out;
}

// The push (metres) that takes p out of contact with one obstacle: zero
// when it is not in contact.
Vec2 push_from(const Prepared& ob, Vec2 p, double clearance) {
  if (p.x < ob.x0 || p.x > ob.x1 || p.y < ob.y0 || p.y > ob.y1) return {};
  const std::vector<Vec2>& poly = *ob.polygon;
  const std::size_t n = poly.size();
  double best = -1;
  Vec2 q{}, normal{};
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % n];
    const Vec2 c = closest_on_segment(a, b, p);
    const double d = norm(p - c);
    if (best < 0 || d < best) {
      best = d, q = c;
      const Vec2 e = b - a;
      const double len = norm(e);
      // Outward: to the right of a counter-clockwise edge.
      normal = len > 0 ? (-ob.orientation / len) * rot90(e) : Vec2{};
    }
  }
  const bool inside = point_in_polygon(poly, p);
  if (!inside && !(best < clearance)) return {};
  // A little beyond the clearance, so the pushed point is clearly out.
  const double target = clearance * 1.02 + 1e-6;
  if (inside) return (best + target) * normal;
  const Vec2 away = best > 0 ? (1.0 / best) * (p - q) : normal;
  return (target - best) * away;
}

// The largest push any obstacle asks of p.
Vec2 required_push(const std::vector<Prepared>& obstacles, Vec2 p, double clearance) {
  Vec2 best{};
  double best_len = 0;
  for (const Prepared& ob : obstacles) {
    const Vec2 u = push_from(ob, p, clearance);
    const double len = norm(u);
    if (len > best_len) best_len = len, best = u;
  }
  return best;
}

}  // namespace

long long count_obstacle_contacts(const Scene& scene, double clearance) {
  check_clearance(clearance);
  const std::vector<Prepared> obstacles = prepare(scene, clearance);
  if (obstacles.empty()) return 0;
  long long n = 0;
  for (const Character& c : scene.characters)
    for (const Vec2& p : c.path)
      if (norm(required_push(obstacles, p, clearance)) > 0) ++n;
  return n;
}

long long push_out_of_obstacles_once(Scene& scene, const ObstaclePushOptions& o, std::vector<char>* only) {
  check(o);
  if (only && only->size() != scene.characters.size())
    throw base::Error("obstacle push: " + std::to_string(only->size()) + " character flags for " +
                      std::to_string(scene.characters.size()) + " characters");
  const std::vector<Prepared> obstacles = prepare(scene, o.clearance);
  if (obstacles.empty()) {
    if (only) std::fill(only->begin(), only->end(), 0);
    return 0;
  }
  const double blend_frames = std::max(1.0, o.blend_s * scene.fps);
  long long runs = 0;
  std::vector<Vec2> need, move;
  for (std::size_t ci = 0; ci < scene.characters.size(); ++ci) {
    Character& c = scene.characters[ci];
    if (only) {
      if (!(*only)[ci]) continue;
      (*only)[ci] = 0;
    }
    const int n = static_cast<int>(c.path.size());
    need.assign(static_cast<std::size_t>(n), Vec2{});
    bool any = false;
    for (int k = 0; k < n; ++k) {
      need[k] = required_push(obstacles, c.path[k], o.clearance);
      any = any || norm(need[k]) > 0;
    }
    if (!any) continue;
    move.assign(static_cast<std::size_t>(n), Vec2{});
    for (int k = 0; k < n;) {
      if (!(norm(need[k]) > 0)) {
        ++k;
        continue;
      }
      int e = k;
      while (e + 1 < n && norm(need[e + 1]) > 0) ++e;
      // The deepest push of the run, over the run, easing out on both sides.
      Vec2 v{};
      for (int q = k; q <= e; ++q)
        if (norm(need[q]) > norm(v)) v = need[q];
      const int reach = static_cast<int>(std::ceil(blend_frames));
      for (int q = std::max(0, k - reach); q <= std::min(n - 1, e + reach); ++q) {
        const double off = q < k ? k - q : (q > e ? q - e : 0);
        move[q] = move[q] + ease(1.0 - off / blend_frames) * v;
      }
      ++runs;
      k = e + 1;
    }
    for (int k = 0; k < n; ++k) c.path[k] = c.path[k] + move[k];
    if (only) (*only)[ci] = 1;
  }
  return runs;
}

ObstaclePushStats push_out_of_obstacles(Scene& scene, const ObstaclePushOptions& o) {
  check(o);
  ObstaclePushStats s;
  s.contacts_before = count_obstacle_contacts(scene, o.clearance);
  s.contacts_after = s.contacts_before;
  while (s.contacts_after > 0 && s.iterations < o.max_iterations) {
    s.pushes += push_out_of_obstacles_once(scene, o);
    ++s.iterations;
    s.contacts_after = count_obstacle_contacts(scene, o.clearance);
  }
  return s;
}

}  // namespace troupe::crowd
