#include "crowd/collision.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "base/error.h"
#include "crowd/polygon.h"
#include "crowd/time_track.h"

namespace troupe::crowd {
namespace {

void check_radius(double r, const char* what) {
  if (!(r > 0) || !std::isfinite(r))
    throw base::Error(std::string(what) + ": collision radius r must be a positive finite number of metres, got " +
                      std::to_string(r));
}

long long floor_div(long long a, long long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Characters are sampled at scene frames by their time tracks (time_track.h).
using Samplers = std::vector<FrameSampler>;
int first_frame(const FrameSampler& c) { return c.span().first; }
int last_frame(const FrameSampler& c) { return c.span().last; }
Vec2 at_frame(const FrameSampler& c, int f) { return c.at(f); }

// A character's part of one step window: frames [f0, f1] and the bounding
// box of its path points there, grown by r/2 on every side.
struct WindowPart {
  int character = 0;
  int f0 = 0, f1 = 0;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int cx0 = 0, cy0 = 0, cx1 = 0, cy1 = 0;  // grid cells covered
};

struct CellEntry {
  int cx = 0, cy = 0;
  int part = 0;  // index into the window's parts
  bool operator<(const CellEntry& o) const {
    if (cx != o.cx) return cx < o.cx;
    if (cy != o.cy) return cy < o.cy;
    return part < o.part;
  }
};

// The closest approach over frames [s, e] (both alive there).
Collision approach(const FrameSampler& ca, const FrameSampler& cb, int s, int e) {
  const Vec2 pa0 = at_frame(ca, s), pa1 = at_frame(ca, e);
  const Vec2 pb0 = at_frame(cb, s), pb1 = at_frame(cb, e);
  const Vec2 w0 = pa0 - pb0;
  const Vec2 dw = (pa1 - pb1) - w0;
  const double dd = dot(dw, dw);
  const double t = dd > 0 ? std::clamp(-dot(w0, dw) / dd, 0.0, 1.0) : 0.0;
  Collision c;
  c.frame0 = s, c.frame1 = e;
  c.frame = s + t * (e - s);
  c.distance = norm(w0 + t * dw);
  c.pa = pa0 + t * (pa1 - pa0);
  c.pb = pb0 + t * (pb1 - pb0);
  return c;
}

// Narrow phase: the relative linear motion of two characters over the
// frames both are alive in within window [a, b]. Appends a Collision when
// it comes closer than r.
void narrow_phase(const Samplers& scene, int ia, int ib, int a, int b, int last_scene_frame, double r,
                  std::vector<Collision>& out) {
  const FrameSampler& ca = scene[static_cast<std::size_t>(ia)];
  const FrameSampler& cb = scene[static_cast<std::size_t>(ib)];
  const int s = std::max({a, first_frame(ca), first_frame(cb)});
  const int e = std::min({b, last_frame(ca), last_frame(cb)});
  if (s > e) return;
  // A single shared frame at the window's end belongs to the next window.
  if (s == e && e == b && b < last_scene_frame) return;
  Collision c = approach(ca, cb, s, e);
  if (!(c.distance < r)) return;
  c.a = ia, c.b = ib;
  out.push_back(c);
}

// Broad phase of one window [a, b]: the parts' boxes on a uniform grid;
// each pair is tested in the first cell both boxes cover.
void detect_window(const Samplers& scene, int a, int b, int last_scene_frame, double r, std::vector<WindowPart>& parts,
                   std::vector<CellEntry>& cells, std::vector<double>& extents, std::vector<Collision>& out) {
  parts.clear();
  const int nc = static_cast<int>(scene.size());
  for (int c = 0; c < nc; ++c) {
    const FrameSampler& ch = scene[static_cast<std::size_t>(c)];
    WindowPart p;
    p.character = c;
    p.f0 = std::max(a, first_frame(ch));
    p.f1 = std::min(b, last_frame(ch));
    if (p.f0 > p.f1) continue;
    Vec2 q = at_frame(ch, p.f0);
    p.x0 = p.x1 = q.x, p.y0 = p.y1 = q.y;
    for (int f = p.f0 + 1; f <= p.f1; ++f) {
      q = at_frame(ch, f);
      p.x0 = std::min(p.x0, q.x), p.x1 = std::max(p.x1, q.x), p.y0 = std::min(p.y0, q.y), p.y1 = std::max(p.y1, q.y);
    }
    p.x0 -= 0.5 * r, p.y0 -= 0.5 * r, p.x1 += 0.5 * r, p.y1 += 0.5 * r;
    parts.push_back(p);
  }
  if (parts.size() < 2) return;
  // Cell size: the median box extent, at least r, and large enough that no
  // box covers more than 32 cells a side.
  extents.clear();
  double largest = 0, ox = parts[0].x0, oy = parts[0].y0;
  for (const WindowPart& p : parts) {
    const double ext = std::max(p.x1 - p.x0, p.y1 - p.y0);
    extents.push_back(ext);
    largest = std::max(largest, ext);
    ox = std::min(ox, p.x0), oy = std::min(oy, p.y0);
  }
  std::nth_element(extents.begin(), extents.begin() + static_cast<std::ptrdiff_t>(extents.size() / 2), extents.end());
  const double h = std::max({r, extents[extents.size() / 2], largest / 32.0});
  cells.clear();
  for (std::size_t k = 0; k < parts.size(); ++k) {
    WindowPart& p = parts[k];
    p.cx0 = static_cast<int>(std::floor((p.x0 - ox) / h)), p.cx1 = static_cast<int>(std::floor((p.x1 - ox) / h));
    p.cy0 = static_cast<int>(std::floor((p.y0 - oy) / h)), p.cy1 = static_cast<int>(std::floor((p.y1 - oy) / h));
    for (int cx = p.cx0; cx <= p.cx1; ++cx)
      for (int cy = p.cy0; cy <= p.cy1; ++cy) cells.push_back({cx, cy, static_cast<int>(k)});
  }
  std::sort(cells.begin(), cells.end());
  for (std::size_t s = 0; s < cells.size();) {
    std::size_t e = s + 1;
    while (e < cells.size() && cells[e].cx == cells[s].cx && cells[e].cy == cells[s].cy) ++e;
    for (std::size_t i = s; i < e; ++i)
      for (std::size_t j = i + 1; j < e; ++j) {
        const WindowPart& p = parts[static_cast<std::size_t>(cells[i].part)];
        const WindowPart& q = parts[static_cast<std::size_t>(cells[j].part)];
        // Test the pair only in the first cell both cover.
        if (std::max(p.cx0, q.cx0) != cells[s].cx || std::max(p.cy0, q.cy0) != cells[s].cy) continue;
        if (p.x1 < q.x0 || q.x1 < p.x0 || p.y1 < q.y0 || q.y1 < p.y0) continue;
        narrow_phase(scene, p.character, q.character, a, b, last_scene_frame, r, out);
      }
    s = e;
  }
}

struct Alive {
  double x = 0, y = 0;
  int character = 0;
};

bool before(const Alive& u, const Alive& v) { return u.x != v.x ? u.x < v.x : u.character < v.character; }

// The characters alive at consecutive frames with their positions, sorted
// by (x, character). From one frame to the next the order barely changes,
// so the previous order is kept and insertion-sorted: O(#alive) a frame.
class AliveSweep {
 public:
  explicit AliveSweep(const Samplers& scene) : scene_(scene) {
    for (int c = 0; c < static_cast<int>(scene.size()); ++c)
      if (scene[static_cast<std::size_t>(c)].span().count() > 0) by_start_.push_back(c);
    std::stable_sort(by_start_.begin(), by_start_.end(), [&](int a, int b) {
      return first_frame(scene[static_cast<std::size_t>(a)]) < first_frame(scene[static_cast<std::size_t>(b)]);
    });
  }

  // Frames must be asked for in increasing order.
  const std::vector<Alive>& at(int f) {
    std::size_t keep = 0;
    for (const Alive& e : list_) {
      const FrameSampler& ch = scene_[static_cast<std::size_t>(e.character)];
      if (last_frame(ch) < f) continue;
      const Vec2 p = at_frame(ch, f);
      list_[keep++] = {p.x, p.y, e.character};
    }
    list_.resize(keep);
    for (; next_ < by_start_.size(); ++next_) {
      const FrameSampler& ch = scene_[static_cast<std::size_t>(by_start_[next_])];
      if (first_frame(ch) > f) break;
      if (last_frame(ch) < f) continue;
      const Vec2 p = at_frame(ch, f);
      list_.push_back({p.x, p.y, by_start_[next_]});
    }
    for (std::size_t i = 1; i < list_.size(); ++i) {
      const Alive e = list_[i];
      std::size_t j = i;
      for (; j > 0 && before(e, list_[j - 1]); --j) list_[j] = list_[j - 1];
      list_[j] = e;
    }
    return list_;
  }

 private:
  const Samplers& scene_;
  std::vector<int> by_start_;  // character indices (in the scene at some frame) by first frame
  std::size_t next_ = 0;       // the first of them not yet born
  std::vector<Alive> list_;
};

std::uint64_t pair_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// Scene frame range [first, last] over all characters; false when empty.
bool frame_range(const Samplers& scene, int& first, int& last) {
  first = std::numeric_limits<int>::max(), last = std::numeric_limits<int>::min();
  for (const FrameSampler& c : scene) {
    if (c.span().count() == 0) continue;
    first = std::min(first, first_frame(c)), last = std::max(last, last_frame(c));
  }
  return first <= last;
}

// A pair closer than r at frame f.
struct FrameHit {
  std::uint64_t key = 0;
  double distance = 0;
  bool operator<(const FrameHit& o) const { return key < o.key; }
};

std::vector<Collision> contacts_per_frame(const Scene& s, double r) {
  std::vector<Collision> runs;
  const Samplers scene = frame_samplers(s);
  int f0 = 0, f1 = 0;
  if (!frame_range(scene, f0, f1)) return runs;
  AliveSweep sweep(scene);
  std::vector<FrameHit> hits;
  // The pairs in contact at the previous and the current frame, by key,
  // with the index of their run.
  std::vector<std::pair<std::uint64_t, std::size_t>> prev, cur;
  const double r2 = r * r;
  for (int f = f0; f <= f1; ++f) {
    const std::vector<Alive>& alive = sweep.at(f);
    hits.clear();
    for (std::size_t i = 0; i < alive.size(); ++i)
      for (std::size_t j = i + 1; j < alive.size() && alive[j].x - alive[i].x < r; ++j) {
        const double dx = alive[j].x - alive[i].x, dy = alive[j].y - alive[i].y;
        if (dx * dx + dy * dy < r2)
          hits.push_back({pair_key(alive[i].character, alive[j].character), std::sqrt(dx * dx + dy * dy)});
      }
    std::sort(hits.begin(), hits.end());
    cur.clear();
    for (const FrameHit& h : hits) {
      const auto it = std::lower_bound(prev.begin(), prev.end(), std::make_pair(h.key, std::size_t{0}));
      std::size_t run = 0;
      if (it != prev.end() && it->first == h.key) {
        run = it->second;
        runs[run].frame1 = f;
      } else {
        run = runs.size();
        Collision c;
        c.a = static_cast<int>(h.key >> 32), c.b = static_cast<int>(h.key & 0xffffffffu);
        c.frame0 = c.frame1 = f;
        c.distance = std::numeric_limits<double>::infinity();
        runs.push_back(c);
      }
      Collision& c = runs[run];
      if (h.distance < c.distance) {
        c.distance = h.distance;
        c.frame = f;
        c.pa = at_frame(scene[static_cast<std::size_t>(c.a)], f);
        c.pb = at_frame(scene[static_cast<std::size_t>(c.b)], f);
      }
      cur.emplace_back(h.key, run);
    }
    std::swap(prev, cur);
  }
  return runs;
}

}  // namespace

std::vector<Collision> detect_collisions(const Scene& scene, const DetectOptions& o) {
  check_radius(o.radius, "collision detection");
  if (o.step_frames < 0)
    throw base::Error("collision detection: step must be ≥ 1 frame (0 = 1 s), got " + std::to_string(o.step_frames));
  std::vector<Collision> out;
  int f0 = 0, f1 = 0;
  const Samplers samplers = frame_samplers(scene);
  if (scene.characters.size() < 2 || !frame_range(samplers, f0, f1)) return out;
  const int step = o.step_frames > 0
                       ? o.step_frames
                       : std::max(1, static_cast<int>(std::lround(std::isfinite(scene.fps) ? scene.fps : 1)));
  std::vector<WindowPart> parts;
  std::vector<CellEntry> cells;
  std::vector<double> extents;
  const long long base = floor_div(f0, step) * step;
  for (long long a = base; a < f1; a += step)
    detect_window(samplers, static_cast<int>(a), static_cast<int>(a + step), f1, o.radius, parts, cells, extents, out);
  std::sort(out.begin(), out.end(), [](const Collision& u, const Collision& v) {
    if (u.a != v.a) return u.a < v.a;
    if (u.b != v.b) return u.b < v.b;
    return u.frame0 < v.frame0;
  });
  return out;
}

Collision closest_approach(const Scene& scene, int a, int b, int frame0, int frame1) {
  const int nc = static_cast<int>(scene.characters.size());
  if (a < 0 || b < 0 || a >= nc || b >= nc)
    throw base::Error("closest approach: character " + std::to_string(a < 0 || a >= nc ? a : b) +
                      " does not exist (the scene has " + std::to_string(nc) + ")");
  const FrameSampler ca(scene.characters[static_cast<std::size_t>(a)], scene.fps);
  const FrameSampler cb(scene.characters[static_cast<std::size_t>(b)], scene.fps);
  const int s = std::max({frame0, first_frame(ca), first_frame(cb)});
  const int e = std::min({frame1, last_frame(ca), last_frame(cb)});
  Collision c;
  if (s > e) {
    c.frame0 = frame0, c.frame1 = frame1, c.frame = frame0;
    c.distance = std::numeric_limits<double>::infinity();
  } else {
    c = approach(ca, cb, s, e);
  }
  c.a = a, c.b = b;
  return c;
}

long long count_collisions(const Scene& scene, double radius, bool per_frame) {
  check_radius(radius, "collision count");
  if (per_frame) return static_cast<long long>(contacts_per_frame(scene, radius).size());
  const std::vector<Collision> cs = detect_collisions(scene, {radius, 0});
  long long runs = 0;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const bool continues =
        k > 0 && cs[k].a == cs[k - 1].a && cs[k].b == cs[k - 1].b && cs[k].frame0 <= cs[k - 1].frame1;
    if (!continues) ++runs;
  }
  return runs;
}

std::vector<Collision> frame_contacts(const Scene& scene, double radius) {
  check_radius(radius, "frame contacts");
  return contacts_per_frame(scene, radius);
}

double min_separation(const Scene& s) {
  double best = std::numeric_limits<double>::infinity();
  const Samplers scene = frame_samplers(s);
  int f0 = 0, f1 = 0;
  if (!frame_range(scene, f0, f1)) return best;
  AliveSweep sweep(scene);
  for (int f = f0; f <= f1; ++f) {
    const std::vector<Alive>& alive = sweep.at(f);
    for (std::size_t i = 0; i < alive.size(); ++i)
      for (std::size_t j = i + 1; j < alive.size() && alive[j].x - alive[i].x < best; ++j)
        best = std::min(best, std::hypot(alive[j].x - alive[i].x, alive[j].y - alive[i].y));
  }
  return best;
}

}  // namespace troupe::crowd
