#include "crowd/collision_avoidance.h"
#include "base/clock.h"
#include "base/math.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/cage_binding.h"
#include "crowd/collision.h"
#include "crowd/obstacle_push.h"
#include "crowd/polygon.h"
#include "crowd/time_track.h"

namespace troupe::crowd {
namespace {

using base::kPi;
// Fastest a neighbour is assumed to walk when looking for it (m/s).
constexpr double kReachSpeed = 2.5;

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw base::Error("collision avoidance: " + what + ", got " + std::to_string(value));
}

void check(const CollisionOptions& o) {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(o.radius > 0 && finite(o.radius), "radius r must be a positive finite number of metres", o.radius);
  require(o.sample_interval_s > 0 && finite(o.sample_interval_s), "sample interval must be positive seconds",
          o.sample_interval_s);
  require(o.detection_margin >= 0 && o.detection_margin < 1, "detection margin must be in [0, 1)", o.detection_margin);
  require(o.push_fraction > 0 && finite(o.push_fraction), "push fraction must be positive", o.push_fraction);
  require(o.window_s > 0 && finite(o.window_s), "window must be positive seconds", o.window_s);
  require(o.min_window_s > 0 && o.min_window_s <= o.window_s, "minimum window must be in (0, window]", o.min_window_s);
  require(o.neighbour_extent_m >= 0 && finite(o.neighbour_extent_m), "neighbour extent must be ≥ 0 metres",
          o.neighbour_extent_m);
  require(o.min_neighbour_extent_m >= 0 && o.min_neighbour_extent_m <= o.neighbour_extent_m,
          "minimum neighbour extent must be in [0, extent]", o.min_neighbour_extent_m);
  require(o.shrink > 0 && o.shrink <= 1, "shrink must be in (0, 1]", o.shrink);
  require(o.parallel_angle_deg >= 0 && o.parallel_angle_deg <= 90, "parallel angle must be in [0, 90] degrees",
          o.parallel_angle_deg);
  require(o.max_iterations >= 1, "max_iterations must be ≥ 1", o.max_iterations);
}

double ease(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

int first_frame(const Character& c) { return c.start_frame; }
int last_frame(const Character& c) { return c.start_frame + static_cast<int>(c.path.size()) - 1; }
bool alive(const Character& c, int f) { return f >= first_frame(c) && f <= last_frame(c); }
Vec2 at_frame(const Character& c, int f) { return c.path[static_cast<std::size_t>(f - c.start_frame)]; }

Vec2 unit(Vec2 v) {
  const double n = norm(v);
  return n > 0 ? (1.0 / n) * v : Vec2{};
}

// What one iteration's cages are made with.
struct CageSettings {
  double radius = 0;        // r
  double separation = 0;    // r·(1 + margin): the distance the resolver parts colliders to
  double max_push = 0;      // metres per cage per contact
  int window = 1;           // half time window, frames
  double extent = 0;        // reach of the line beyond a collider, metres
  double cos_parallel = 0;  // semi-parallel threshold
  int half_step = 1;        // half the detection step, frames (the 1-s curve around t_min)
  int poly_step = 1;        // frames between the samples of a neighbour's curve
};

// The direction of a character's subsampled curve around frame f
// (metres per curve segment).
Vec2 curve_direction(const Character& c, int f, int half) {
  const int f0 = std::max(first_frame(c), f - half), f1 = std::min(last_frame(c), f + half);
  return at_frame(c, f1) - at_frame(c, f0);
}

// Whether c's path over frames [f0, f1], sampled every `step` frames, is
// crossed by the segment ab.
bool path_crossed(const Character& c, int f0, int f1, int step, Vec2 a, Vec2 b) {
  Vec2 prev = at_frame(c, f0);
  for (int f = f0; f < f1;) {
    f = std::min(f1, f + step);
    const Vec2 q = at_frame(c, f);
    if (segments_intersect(prev, q, a, b)) return true;
    prev = q;
  }
  return false;
}

// Coherent neighbours of collider `self` (partner `other`, pushed along
// `away`): semi-parallel characters whose paths near frame f the line
// beyond the collider crosses. `taken` marks characters already in a cage
// of this contact.
void coherent_neighbours(const Scene& scene, int self, int other, int f, Vec2 away, const CageSettings& s,
                         const std::vector<char>& taken, std::vector<int>& members) {
  if (s.extent <= 0) return;
  const Character& me = scene.characters[static_cast<std::size_t>(self)];
  const Vec2 p = at_frame(me, f);
  const Vec2 end = p + s.extent * away;
  const Vec2 dir = curve_direction(me, f, s.half_step);
  const double dir_len = norm(dir);
  const double reach = s.extent + kReachSpeed * s.window / scene.fps + s.radius;
  const int nc = static_cast<int>(scene.characters.size());
  for (int c = 0; c < nc; ++c) {
    if (c == self || c == other || taken[static_cast<std::size_t>(c)]) continue;
    const Character& ch = scene.characters[static_cast<std::size_t>(c)];
    if (!alive(ch, f) || norm(at_frame(ch, f) - p) > reach) continue;
    const Vec2 d = curve_direction(ch, f, s.half_step);
    const double len = norm(d);
    if (!(len > 0) || !(dir_len > 0) || dot(d, dir) < s.cos_parallel * len * dir_len) continue;
    const int f0 = std::max(first_frame(ch), f - s.window), f1 = std::min(last_frame(ch), f + s.window);
    if (path_crossed(ch, f0, f1, s.poly_step, p, end)) members.push_back(c);
  }
}

// The rectangle (counter-clockwise) around the members' path points over
// frames [f − window, f + window], axis e1 along the collider's walk, with
// a margin of r/2.
std::vector<Vec2> local_cage(const Scene& scene, const std::vector<int>& members, int f, Vec2 e1,
                             const CageSettings& s) {
  const Vec2 e2 = rot90(e1);
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
  bool first = true;
  for (const int m : members) {
    const Character& ch = scene.characters[static_cast<std::size_t>(m)];
    const int f0 = std::max(first_frame(ch), f - s.window), f1 = std::min(last_frame(ch), f + s.window);
    for (int g = f0; g <= f1; ++g) {
      const Vec2 q = at_frame(ch, g);
      const double u = dot(q, e1), v = dot(q, e2);
      if (first) s0 = s1 = u, t0 = t1 = v, first = false;
      s0 = std::min(s0, u), s1 = std::max(s1, u), t0 = std::min(t0, v), t1 = std::max(t1, v);
    }
  }
  const double m = 0.5 * s.radius;
  s0 -= m, s1 += m, t0 -= m, t1 += m;
  return {s0 * e1 + t0 * e2, s1 * e1 + t0 * e2, s1 * e1 + t1 * e2, s0 * e1 + t1 * e2};
}

// Scratch reused over every cage of a resolution.
struct Workspace {
  Scene part;
  CageBinding binding;
  std::vector<Vec2> deformed, displacement;
  std::vector<double> blend;
  std::vector<char> check;  // #C: characters to look at for obstacles (moved since, or pushed last time)
  std::vector<char> taken;
  std::vector<int> members;
  std::vector<std::vector<int>> partners;    // #C: characters tied to each by spatial interactions
  std::vector<std::vector<int>> tie_frames;  // #C: scene frames of each one's interaction points, sorted
  std::vector<int> flats;                    // scratch: a group's interaction frames near a contact
  std::vector<char> grouped;                 // #members: moves as a walking-together group (mark_groups)
};

// The padding blend of the enclosed points, in time along each path: a
// point k frames (along its own path) from where the path crosses the cage
// boundary gets ease(k / window). Blending by frames rather than by arc
// length keeps repeated pushes from steepening each other (a stretch that
// got long steps would otherwise blend over fewer frames every time). The
// ends of a member's part count as crossings unless they are the ends of
// its life, so nothing outside the part moves.
void padding_blend(const Scene& scene, const std::vector<int>& members, const Scene& part, const CageBinding& binding,
                   int window, std::vector<double>& blend) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::size_t rows = binding.points.size();
  blend.resize(rows);
  for (std::size_t r = 0; r < rows;) {
    const PointRef p = binding.points[r];
    std::size_t e = r;
    while (e + 1 < rows && binding.points[e + 1].character == p.character &&
           binding.points[e + 1].index == binding.points[e].index + 1)
      ++e;
    const Character& ch = scene.characters[static_cast<std::size_t>(members[static_cast<std::size_t>(p.character)])];
    const Character& pc = part.characters[static_cast<std::size_t>(p.character)];
    const int q0 = p.index, q1 = binding.points[e].index;
    const int g0 = pc.start_frame + q0, g1 = pc.start_frame + q1;
    const double in = g0 > first_frame(ch) ? q0 - 0.5 : -kInf;
    const double out = g1 < last_frame(ch) ? q1 + 0.5 : kInf;
    for (std::size_t k = r; k <= e; ++k) {
      const double q = binding.points[k].index;
      blend[k] = ease(std::min(q - in, out - q) / window);
    }
    r = e + 1;
  }
}

// Which members move as a walking-together group: those tied by
// interactions to another member (grouped[k] = 1). A group is translated
// as one: every point of its members' parts at global frame g by
// group_blend(g)·move, whether inside the rectangle or not, so
// simultaneous partners keep their offset exactly and no member's life
// beginning or ending inside the window puts a step into another's path.
void mark_groups(const std::vector<int>& members, Workspace& w) {
  w.grouped.assign(members.size(), 0);
  if (w.partners.empty()) return;
  for (std::size_t k = 0; k < members.size(); ++k)
    for (const int q : w.partners[static_cast<std::size_t>(members[k])])
      if (std::find(members.begin(), members.end(), q) != members.end()) {
        w.grouped[k] = 1;
        break;
      }
}

// The group's blend at global frame g of a cage at frame f: 1 within the
// window, easing to 0 over the next window (the parts' reach).
double group_blend(int g, int f, int window) {
  const int d = std::abs(g - f);
  return d <= window ? 1.0 : ease(static_cast<double>(2 * window - d) / window);
}

// A group's blend around a contact at frame f with its interaction frames
// held flat: over k − 1 … k + 1 around every interaction frame k the group
// moves by one amount (group_blend at k), so the tangents there — eq. 4.1's
// frame, p_{k+1} − p_{k−1} — do not turn and each tie holds exactly; the
// contact frame f keeps the full push. Between two such frames the amount
// eases from one to the next; before the first and after the last it
// returns to group_blend over a window.
class FlatBlend {
 public:
  // `ties`: the group's interaction frames (sorted, unique) within the reach.
  FlatBlend(const std::vector<int>& ties, int f, int window) : f_(f), window_(window) {
    for (const int k : ties) {
      if (!segments_.empty() && k - 1 <= segments_.back()[1] + 1) {
        segments_.back()[1] = k + 1;
        continue;
      }
      segments_.push_back({k - 1, k + 1});
    }
    // The contact frame as one more held frame (it keeps its full push) unless a tie holds it already.
    bool covered = false;
    for (const auto& sg : segments_) covered = covered || (f >= sg[0] && f <= sg[1]);
    if (!covered) {
      const auto at = std::lower_bound(segments_.begin(), segments_.end(), std::array<int, 2>{f, f});
      segments_.insert(at, {f, f});
    }
    for (const auto& sg : segments_) value_.push_back(group_blend((sg[0] + sg[1]) / 2, f, window));
  }
  double at(int g) const {
    const auto& sg = segments_;
    if (g < sg.front()[0]) {
      const double corr = value_.front() - group_blend(sg.front()[0], f_, window_);
      return group_blend(g, f_, window_) + corr * std::max(0.0, 1.0 - double(sg.front()[0] - g) / window_);
    }
    if (g > sg.back()[1]) {
      const double corr = value_.back() - group_blend(sg.back()[1], f_, window_);
      return group_blend(g, f_, window_) + corr * std::max(0.0, 1.0 - double(g - sg.back()[1]) / window_);
    }
    for (std::size_t n = 0; n < sg.size(); ++n) {
      if (g <= sg[n][1]) {
        if (g >= sg[n][0]) return value_[n];
        const double u = double(g - sg[n - 1][1]) / double(sg[n][0] - sg[n - 1][1]);
        return value_[n - 1] + (value_[n] - value_[n - 1]) * ease(u);
      }
    }
    return value_.back();
  }

 private:
  int f_, window_;
  std::vector<std::array<int, 2>> segments_;
  std::vector<double> value_;
};

// Translates the local cage of `members` (collider first) by `move`:
// binds it to the members' path parts around frame f (a scene of just
// those parts, so no other character passing through the rectangle is
// caught), deforms through the mean value coordinates, blends with the
// padding and writes the moved points back.
void translate_cage(Scene& scene, const std::vector<int>& members, int f, Vec2 move, const CageSettings& s,
                    Workspace& w) {
  const Character& collider = scene.characters[static_cast<std::size_t>(members[0])];
  Vec2 e1 = unit(curve_direction(collider, f, s.half_step));
  if (norm(e1) == 0) e1 = rot90(unit(move));
  const std::vector<Vec2> rect = local_cage(scene, members, f, e1, s);

  Scene& part = w.part;
  part.fps = scene.fps;
  part.characters.resize(members.size());
  const int reach = 2 * s.window;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Character& ch = scene.characters[static_cast<std::size_t>(members[k])];
    const int f0 = std::max(first_frame(ch), f - reach), f1 = std::min(last_frame(ch), f + reach);
    Character& pc = part.characters[k];
    pc.id = ch.id;
    pc.start_frame = f0;
    pc.path.assign(ch.path.begin() + (f0 - ch.start_frame), ch.path.begin() + (f1 - ch.start_frame) + 1);
    pc.time.assign(ch.time.begin() + (f0 - ch.start_frame), ch.time.begin() + (f1 - ch.start_frame) + 1);
  }
  // No arc-length padding in the binding (γ = 1): the blend is in time.
  w.binding = bind_cage(part, {CageDomain::space, rect}, {0.0});
  padding_blend(scene, members, part, w.binding, s.window, w.blend);
  mark_groups(members, w);

  w.deformed.resize(rect.size());
  for (std::size_t i = 0; i < rect.size(); ++i) w.deformed[i] = rect[i] + move;
  w.displacement.resize(w.binding.points.size());
  const CageDeformJob job{&w.binding, w.deformed, w.displacement, 1, {}};
  if (!job.Run()) throw base::Error("collision avoidance: a push is not finite");
  for (std::size_t r = 0; r < w.displacement.size(); ++r) w.displacement[r] = w.blend[r] * w.displacement[r];
  apply_cage_displacements(w.binding, w.displacement, part);
  for (const int m : members) w.check[static_cast<std::size_t>(m)] = 1;
  for (const PointRef p : w.binding.points) {
    if (w.grouped[static_cast<std::size_t>(p.character)]) continue;
    Character& ch = scene.characters[static_cast<std::size_t>(members[static_cast<std::size_t>(p.character)])];
    const Character& pc = part.characters[static_cast<std::size_t>(p.character)];
    ch.path[static_cast<std::size_t>(pc.start_frame - ch.start_frame + p.index)] =
        pc.path[static_cast<std::size_t>(p.index)];
  }
  // The grouped members' interaction frames within the reach: held flat.
  w.flats.clear();
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (!w.grouped[k] || w.tie_frames.empty()) continue;
    for (const int g : w.tie_frames[static_cast<std::size_t>(members[k])])
      if (g >= f - reach && g <= f + reach) w.flats.push_back(g);
  }
  std::sort(w.flats.begin(), w.flats.end());
  w.flats.erase(std::unique(w.flats.begin(), w.flats.end()), w.flats.end());
  const FlatBlend blend(w.flats, f, s.window);
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (!w.grouped[k]) continue;
    Character& ch = scene.characters[static_cast<std::size_t>(members[k])];
    const int g0 = part.characters[k].start_frame, g1 = g0 + static_cast<int>(part.characters[k].path.size());
    for (int g = g0; g < g1; ++g) {
      Vec2& q = ch.path[static_cast<std::size_t>(g - ch.start_frame)];
      q = q + blend.at(g) * move;
    }
  }
}

// One contact: a run of colliding segment pairs of one pair, at its closest.
std::vector<Collision> contacts_of(const std::vector<Collision>& cs) {
  std::vector<Collision> out;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const bool continues =
        k > 0 && cs[k].a == cs[k - 1].a && cs[k].b == cs[k - 1].b && cs[k].frame0 <= cs[k - 1].frame1;
    if (!continues)
      out.push_back(cs[k]);
    else if (cs[k].distance < out.back().distance)
      out.back() = cs[k];
  }
  return out;
}

// Pushes the two local cages of contact c apart. Returns the cages moved.
int resolve_contact(Scene& scene, const Collision& detected, const CageSettings& s, Workspace& w) {
  // Earlier pushes of this iteration may have parted them already.
  const Collision c = closest_approach(scene, detected.a, detected.b, detected.frame0, detected.frame1);
  if (!(c.distance < s.separation)) return 0;
  const Character& ca = scene.characters[static_cast<std::size_t>(c.a)];
  const Character& cb = scene.characters[static_cast<std::size_t>(c.b)];
  const int f = std::clamp(static_cast<int>(std::lround(c.frame)), std::max(first_frame(ca), first_frame(cb)),
                           std::min(last_frame(ca), last_frame(cb)));
  // The line between the colliders (a to b); when they coincide, across
  // their relative walk, else across a's walk, else along x.
  Vec2 n = unit(c.pb - c.pa);
  if (norm(n) == 0) n = rot90(unit(curve_direction(ca, f, s.half_step) - curve_direction(cb, f, s.half_step)));
  if (norm(n) == 0) n = rot90(unit(curve_direction(ca, f, s.half_step)));
  if (norm(n) == 0) n = {1, 0};
  const double push = std::min(s.max_push, 0.5 * (s.separation - c.distance) + 0.01 * s.radius);
  if (!(push > 0)) return 0;

  w.taken.assign(scene.characters.size(), 0);
  int moved = 0;
  for (int side = 0; side < 2; ++side) {
    const int self = side == 0 ? c.a : c.b, other = side == 0 ? c.b : c.a;
    const Vec2 away = side == 0 ? -1.0 * n : n;
    w.members.assign(1, self);
    coherent_neighbours(scene, self, other, f, away, s, w.taken, w.members);
    // The collider's group (characters tied to it by interactions, and to
    // them) moves with it, so walking together survives the push.
    for (std::size_t k = 0; k < w.members.size() && !w.partners.empty(); ++k)
      for (const int q : w.partners[static_cast<std::size_t>(w.members[k])]) {
        if (q == other || w.taken[static_cast<std::size_t>(q)] ||
            std::find(w.members.begin(), w.members.end(), q) != w.members.end())
          continue;
        // Any partner whose life meets the cage's reach (translate_cage) joins.
        const Character& pc = scene.characters[static_cast<std::size_t>(q)];
        if (first_frame(pc) <= f + 2 * s.window && last_frame(pc) >= f - 2 * s.window) w.members.push_back(q);
      }
    for (const int m : w.members) w.taken[static_cast<std::size_t>(m)] = 1;
    translate_cage(scene, w.members, f, push * away, s, w);
    ++moved;
  }
  return moved;
}

int detection_step(const CollisionOptions& o, double fps) {
  return std::max(1, static_cast<int>(std::lround(o.sample_interval_s * fps)));
}

// The cages of iteration `it`: window and extent shrunk by shrink^it.
CageSettings settings(const CollisionOptions& o, int it, double fps) {
  const double k = std::pow(o.shrink, it);
  CageSettings s;
  s.radius = o.radius;
  s.separation = o.radius * (1 + o.detection_margin);
  s.max_push = o.push_fraction * o.radius;
  s.window = std::max(1, static_cast<int>(std::lround(std::max(o.min_window_s, o.window_s * k) * fps)));
  s.extent = std::max(o.min_neighbour_extent_m, o.neighbour_extent_m * k);
  s.cos_parallel = std::cos(o.parallel_angle_deg * kPi / 180);
  s.half_step = std::max(1, detection_step(o, fps) / 2);
  s.poly_step = std::max(1, static_cast<int>(std::lround(0.2 * fps)));
  return s;
}

// Mean and largest ‖p̂ − p‖ over all path points.
void deviation(const Scene& before, const Scene& after, CollisionStats& st) {
  long long points = 0;
  double sum = 0;
  for (std::size_t c = 0; c < after.characters.size(); ++c)
    for (std::size_t i = 0; i < after.characters[c].path.size(); ++i) {
      const double d = norm(after.characters[c].path[i] - before.characters[c].path[i]);
      sum += d, ++points;
      st.max_deviation_m = std::max(st.max_deviation_m, d);
    }
  st.mean_deviation_m = points > 0 ? sum / static_cast<double>(points) : 0;
}

void check_finite(const Scene& scene) {
  for (const Character& c : scene.characters)
    for (const Vec2& p : c.path)
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        throw base::Error("collision avoidance: character id " + std::to_string(c.id) +
                          " got a non-finite path point (scene left unchanged)");
}

// Pairs (a < b) tied by a spatial interaction, as a < b keys.
std::vector<std::uint64_t> interacting_pairs(const Scene& scene) {
  std::vector<std::uint64_t> keys;
  for (const SpatialInteraction& it : scene.spatial) {
    const auto a = static_cast<std::uint64_t>(std::min(it.a, it.b)),
               b = static_cast<std::uint64_t>(std::max(it.a, it.b));
    keys.push_back(a << 32 | b);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

void drop_exempt(std::vector<Collision>& cs, const std::vector<std::uint64_t>& exempt) {
  if (exempt.empty()) return;
  std::erase_if(cs, [&](const Collision& c) {
    const auto a = static_cast<std::uint64_t>(std::min(c.a, c.b)), b = static_cast<std::uint64_t>(std::max(c.a, c.b));
    return std::binary_search(exempt.begin(), exempt.end(), a << 32 | b);
  });
}

long long count_left(const Scene& scene, double r, const std::vector<std::uint64_t>& exempt) {
  if (exempt.empty()) return count_collisions(scene, r, true);
  std::vector<Collision> cs = frame_contacts(scene, r);
  drop_exempt(cs, exempt);
  return static_cast<long long>(cs.size());
}

// The result checked and put in place of the scene, with its deviation from
// it and the time since t0 (wall) and c0 (processor).
CollisionStats finish(Scene& scene, Scene&& result, CollisionStats& st, std::chrono::steady_clock::time_point t0,
                      std::clock_t c0) {
  check_finite(result);
  deviation(scene, result, st);
  scene = std::move(result);
  st.seconds = base::seconds_since(t0);
  st.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return st;
}

// The scene as it plays: every character's path resampled at its scene
// frames by its time track (time_track.h), its time track those frames'
// times, so that path point k is scene frame start_frame + k, as the
// resolver's cages and blends count. Characters in fewer than two scene
// frames are left out (nothing can collide with them); interactions are
// moved to the frames nearest their points' times, and those of characters
// left out dropped.
struct Baked {
  Scene scene;
  std::vector<int> of_original;  // #characters of the original: its index in `scene`, −1 when left out
};

Baked bake(const Scene& scene) {
  Baked b;
  b.scene.fps = scene.fps;
  b.scene.source = scene.source;
  b.scene.obstacles = scene.obstacles;
  b.scene.cages = scene.cages;
  b.of_original.assign(scene.characters.size(), -1);
  std::vector<FrameSpan> spans;
  for (std::size_t c = 0; c < scene.characters.size(); ++c) {
    const Character& ch = scene.characters[c];
    const FrameSampler at(ch, scene.fps);
    if (at.span().count() < 2) continue;
    Character baked = ch;
    baked.start_frame = at.span().first;
    baked.path.clear();
    baked.time.clear();
    for (int f = at.span().first; f <= at.span().last; ++f) {
      baked.path.push_back(at.at(f));
      baked.time.push_back(f / scene.fps);
    }
    b.of_original[c] = static_cast<int>(b.scene.characters.size());
    b.scene.characters.push_back(std::move(baked));
    spans.push_back(at.span());
  }
  const auto point = [&](int c, int k) {
    const int n = b.of_original[static_cast<std::size_t>(c)];
    const double f = scene.characters[static_cast<std::size_t>(c)].time[static_cast<std::size_t>(k)] * scene.fps;
    const FrameSpan& sp = spans[static_cast<std::size_t>(n)];
    return static_cast<int>(std::clamp(std::lround(f) - sp.first, 0L, static_cast<long>(sp.count() - 1)));
  };
  // An interaction moved onto the played frames (false: a character left out).
  const auto move = [&](auto& it) {
    if (b.of_original[static_cast<std::size_t>(it.a)] < 0 || b.of_original[static_cast<std::size_t>(it.b)] < 0)
      return false;
    const int i = point(it.a, it.i), j = point(it.b, it.j);
    it.a = b.of_original[static_cast<std::size_t>(it.a)], it.b = b.of_original[static_cast<std::size_t>(it.b)];
    it.i = i, it.j = j;
    return true;
  };
  for (SpatialInteraction it : scene.spatial)
    if (move(it)) b.scene.spatial.push_back(it);
  for (TemporalInteraction it : scene.temporal)
    if (move(it)) b.scene.temporal.push_back(it);
  return b;
}

CollisionStats resolve_on_frames(Scene& scene, const CollisionOptions& o);

}  // namespace

CollisionStats resolve_collisions(Scene& scene, const CollisionOptions& o) {
  check(o);
  validate(scene);
  bool on_frames = true;
  for (const Character& c : scene.characters) on_frames = on_frames && FrameSampler(c, scene.fps).on_frames();
  if (on_frames) return resolve_on_frames(scene, o);
  // Edited time tracks: resolved as the scene plays, and each frame's push
  // carried back to the path points by their times.
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  Baked b = bake(scene);
  const Scene played = b.scene;
  CollisionStats st = resolve_on_frames(b.scene, o);
  Scene out = scene;
  for (std::size_t c = 0; c < out.characters.size(); ++c) {
    const int n = b.of_original[c];
    if (n < 0) continue;
    const Character& before = played.characters[static_cast<std::size_t>(n)];
    const Character& after = b.scene.characters[static_cast<std::size_t>(n)];
    const int count = static_cast<int>(before.path.size());
    Character& ch = out.characters[c];
    for (std::size_t k = 0; k < ch.path.size(); ++k) {
      const double u = std::clamp(ch.time[k] * scene.fps - before.start_frame, 0.0, count - 1.0);
      const auto n0 = static_cast<std::size_t>(std::floor(u));
      const std::size_t n1 = std::min(n0 + 1, static_cast<std::size_t>(count - 1));
      const double a = u - static_cast<double>(n0);
      const Vec2 d0 = after.path[n0] - before.path[n0], d1 = after.path[n1] - before.path[n1];
      ch.path[k] = ch.path[k] + d0 + a * (d1 - d0);
    }
  }
  return finish(scene, std::move(out), st, t0, c0);
}

namespace {

CollisionStats resolve_on_frames(Scene& scene, const CollisionOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  CollisionStats st;
  Scene work = scene;
  const double r = o.radius;
  const std::vector<std::uint64_t> exempt =
      o.exempt_interacting ? interacting_pairs(work) : std::vector<std::uint64_t>{};
  st.collisions_before = count_left(work, r, exempt);
  st.obstacle_contacts_before = o.obstacles ? count_obstacle_contacts(work, 0.5 * r) : 0;

  const int one_step = detection_step(o, scene.fps);
  bool fine = false;
  ObstaclePushOptions push_options;
  push_options.clearance = 0.5 * r;
  Workspace w;
  w.check.assign(work.characters.size(), 1);
  if (o.exempt_interacting) {
    w.partners.assign(work.characters.size(), {});
    for (const std::uint64_t key : exempt) {
      const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      w.partners[static_cast<std::size_t>(a)].push_back(b);
      w.partners[static_cast<std::size_t>(b)].push_back(a);
    }
    w.tie_frames.assign(work.characters.size(), {});
    for (const SpatialInteraction& t : work.spatial) {
      w.tie_frames[static_cast<std::size_t>(t.a)].push_back(work.characters[static_cast<std::size_t>(t.a)].start_frame +
                                                            t.i);
      w.tie_frames[static_cast<std::size_t>(t.b)].push_back(work.characters[static_cast<std::size_t>(t.b)].start_frame +
                                                            t.j);
    }
    for (auto& v : w.tie_frames) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    }
  }
  for (int it = 0; it < o.max_iterations; ++it) {
    const CageSettings s = settings(o, it, scene.fps);

    // The subsampled curves first; once they are free, every frame.
    std::vector<Collision> contacts =
        fine ? frame_contacts(work, s.separation) : contacts_of(detect_collisions(work, {s.separation, one_step}));
    drop_exempt(contacts, exempt);
    if (fine)
      for (Collision& c : contacts) c.frame0 = c.frame1 = static_cast<int>(c.frame);
    long long cages = 0;
    for (const Collision& c : contacts) cages += resolve_contact(work, c, s, w);
    const long long obstacle_runs = o.obstacles ? push_out_of_obstacles_once(work, push_options, &w.check) : 0;
    st.cages += cages;
    st.iterations = it + 1;
    if (cages > 0 || obstacle_runs > 0) continue;
    // Per-frame detection finds every per-frame contact: done once it finds none.
    if (fine || count_left(work, r, exempt) == 0) break;
    fine = true;
  }
  st.collisions_after = count_left(work, r, exempt);
  st.obstacle_contacts_after = o.obstacles ? count_obstacle_contacts(work, 0.5 * r) : 0;
  st.converged = st.collisions_after == 0 && st.obstacle_contacts_after == 0;
  return finish(scene, std::move(work), st, t0, c0);
}

}  // namespace

}  // namespace troupe::crowd
