#include "crowd/group_clip.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"
#include "base/math.h"
#include "base/rng.h"
#include "crowd/cage_binding.h"
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

// The ties (SpatialInteraction or TemporalInteraction) whose two ends `at`
// maps into the clip — at(character, point) gives (clip character, point),
// or clip character −1 — re-indexed into `to`; a tie within one clip
// character is left out.
template <class Tie, class At>
void carry_ties(const std::vector<Tie>& from, const At& at, std::vector<Tie>& to) {
  for (Tie t : from) {
    const auto [a, i] = at(t.a, t.i);
    const auto [b, j] = at(t.b, t.j);
    if (a < 0 || b < 0 || a == b) continue;
    t.a = a, t.i = i, t.b = b, t.j = j;
    to.push_back(t);
  }
}

}  // namespace

long long GroupClip::path_points() const {
  long long n = 0;
  for (const Character& c : characters) n += static_cast<long long>(c.path.size());
  return n;
}

Vec2 GroupClip::centroid() const {
  Vec2 s;
  long long n = 0;
  for (const Character& c : characters)
    for (const Vec2& p : c.path) s = s + p, ++n;
  return n ? (1.0 / static_cast<double>(n)) * s : Vec2{};
}

double GroupClip::first_time() const {
  double t = 0;
  bool any = false;
  for (const Character& c : characters)
    if (!c.time.empty() && (!any || c.time.front() < t)) t = c.time.front(), any = true;
  return t;
}

GroupClip copy_group(const Scene& scene, int cage) {
  if (cage < 0 || cage >= static_cast<int>(scene.cages.size()))
    throw base::Error("copy: no cage " + std::to_string(cage) + " (the scene has " +
                      std::to_string(scene.cages.size()) + ")");
  CageShape shape = scene.cages[static_cast<std::size_t>(cage)];
  if (signed_area2(shape.boundary) < 0) std::reverse(shape.boundary.begin(), shape.boundary.end());
  const CageBinding b = bind_cage(scene, shape, {0.0});

  GroupClip out;
  out.fps = scene.fps;
  // piece_of[c][k]: (piece, index in it) of scene point (c, k), or piece −1.
  std::vector<std::vector<std::pair<int, int>>> piece_of(scene.characters.size());
  for (std::size_t c = 0; c < scene.characters.size(); ++c) {
    const Character& ch = scene.characters[c];
    const int n = static_cast<int>(ch.path.size());
    piece_of[c].assign(static_cast<std::size_t>(n), {-1, 0});
    for (int k = 0; k < n;) {
      if (b.row({static_cast<int>(c), k}) < 0) {
        ++k;
        continue;
      }
      int e = k;
      while (e < n && b.row({static_cast<int>(c), e}) >= 0) ++e;
      if (e - k >= 2) {
        Character piece = ch;
        piece.path.assign(ch.path.begin() + k, ch.path.begin() + e);
        piece.time.assign(ch.time.begin() + k, ch.time.begin() + e);
        piece.start_frame =
            ch.start_frame +
            static_cast<int>(std::lround((ch.time[static_cast<std::size_t>(k)] - ch.time.front()) * scene.fps));
        const int id = static_cast<int>(out.characters.size());
        for (int j = k; j < e; ++j) piece_of[c][static_cast<std::size_t>(j)] = {id, j - k};
        out.characters.push_back(std::move(piece));
      }
      k = e;
    }
  }
  if (out.characters.empty())
    throw base::Error("copy: cage " + std::to_string(cage) + " encloses no two consecutive points of a path");
  const auto at = [&](int c, int k) { return piece_of[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)]; };
  carry_ties(scene.spatial, at, out.spatial);
  carry_ties(scene.temporal, at, out.temporal);
  // Where a piece was cut out of a longer path its end points' tangents
  // (eq. 4.1) became one-sided: ties there are re-expressed from where
  // the points are, so they hold in the copy as they did in the scene.
  {
    Scene pieces;
    pieces.characters = out.characters;
    for (SpatialInteraction& s : out.spatial) {
      const auto cut = [&](int piece, int k) {
        const Character& p = out.characters[static_cast<std::size_t>(piece)];
        return (k == 0 || k + 1 == static_cast<int>(p.path.size())) && spatial_residual(pieces, s) > 0;
      };
      if (cut(s.a, s.i) || cut(s.b, s.j)) exact_spatial_interaction(pieces, s.a, s.i, s.b, s.j, s);
    }
  }
  return out;
}

GroupClip copy_characters(const Scene& scene, const std::vector<int>& characters) {
  std::vector<int> slot(scene.characters.size(), -1);
  GroupClip out;
  out.fps = scene.fps;
  for (int c : characters) {
    if (c < 0 || c >= static_cast<int>(scene.characters.size()))
      throw base::Error("copy: no character " + std::to_string(c));
    if (slot[static_cast<std::size_t>(c)] >= 0)
      throw base::Error("copy: character id " + std::to_string(scene.characters[static_cast<std::size_t>(c)].id) +
                        " is named twice");
    slot[static_cast<std::size_t>(c)] = static_cast<int>(out.characters.size());
    out.characters.push_back(scene.characters[static_cast<std::size_t>(c)]);
  }
  const auto at = [&](int c, int k) { return std::pair{slot[static_cast<std::size_t>(c)], k}; };
  carry_ties(scene.spatial, at, out.spatial);
  carry_ties(scene.temporal, at, out.temporal);
  return out;
}

GroupTransform resolve_pivots(GroupTransform t, Vec2 centroid, double first_time) {
  if (!t.pivot) t.pivot = centroid;
  if (!t.time_pivot) t.time_pivot = first_time;
  const double v[] = {t.offset.x, t.offset.y,    t.rotation_deg, t.scale,      t.pivot->x,
                      t.pivot->y, t.time_offset, t.time_scale,   *t.time_pivot};
  for (double x : v)
    if (!std::isfinite(x)) throw base::Error("transform: a value is not finite");
  if (!(t.scale > 0)) throw base::Error("transform: the scale must be positive");
  if (!(t.time_scale > 0)) throw base::Error("transform: the time scale must be positive (time runs forward)");
  return t;
}

Vec2 transform_point(const GroupTransform& t, Vec2 p) {
  if (t.is_identity_in_space()) return p;  // bit for bit
  const double a = t.rotation_deg / base::kDegPerRad, c = std::cos(a), s = std::sin(a);
  const Vec2 pivot = t.pivot.value_or(Vec2{}), d = p - pivot;
  return pivot + t.scale * Vec2{c * d.x - s * d.y, s * d.x + c * d.y} + t.offset;
}

double transform_time(const GroupTransform& t, double time) {
  if (t.is_identity_in_time()) return time;
  const double pivot = t.time_pivot.value_or(0.0);
  return pivot + t.time_scale * (time - pivot) + t.time_offset;
}

std::vector<int> paste_group(Scene& scene, const GroupClip& clip, const GroupTransform& transform,
                             const GroupVariation& variation, long first_id) {
  if (clip.characters.empty()) throw base::Error("paste: the clipboard is empty (copy a cage first)");
  if (clip.fps != scene.fps)
    throw base::Error("paste: the clipboard holds motion at " + std::to_string(clip.fps) + " fps, the scene is at " +
                      std::to_string(scene.fps) + " fps");
  if (!(variation.position >= 0) || !(variation.time >= 0) || !std::isfinite(variation.position) ||
      !std::isfinite(variation.time))
    throw base::Error("duplicate_with_variation: the jitter must be finite and ≥ 0");
  const GroupTransform t = resolve_pivots(transform, clip.centroid(), clip.first_time());
  long id = first_id;
  if (id <= 0) {
    id = 1;
    for (const Character& c : scene.characters) id = std::max(id, c.id + 1);
  }
  for (const Character& c : scene.characters)
    for (std::size_t k = 0; k < clip.characters.size(); ++k)
      if (c.id == id + static_cast<long>(k))
        throw base::Error("paste: id " + std::to_string(c.id) + " is taken (the new ids start at " +
                          std::to_string(id) + ")");

  // Characters tied by an interaction jitter together (a chatting pair
  // stays a pair): one draw per connected group, in clip order.
  const std::size_t n = clip.characters.size();
  std::vector<std::size_t> group(n);
  for (std::size_t k = 0; k < n; ++k) group[k] = k;
  const auto find = [&](std::size_t k) {
    while (group[k] != k) k = group[k] = group[group[k]];
    return k;
  };
  const auto join = [&](int a, int b) {
    const std::size_t ra = find(static_cast<std::size_t>(a)), rb = find(static_cast<std::size_t>(b));
    group[std::max(ra, rb)] = std::min(ra, rb);
  };
  for (const SpatialInteraction& s : clip.spatial) join(s.a, s.b);
  for (const TemporalInteraction& s : clip.temporal) join(s.a, s.b);
  base::Rng rng(variation.seed);
  std::vector<Vec2> jitter(n);
  std::vector<double> shift(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (find(k) != k) continue;
    // A uniform point in the disc (radius √u) and a uniform shift in time.
    const double r = variation.position * std::sqrt(rng.uniform()), a = 2 * base::kPi * rng.uniform();
    jitter[k] = {r * std::cos(a), r * std::sin(a)};
    shift[k] = variation.time * rng.uniform(-1.0, 1.0);
  }

  const int base_index = static_cast<int>(scene.characters.size());
  std::vector<Character> added;
  added.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Character& src = clip.characters[k];
    Character c = src;
    c.id = id + static_cast<long>(k);
    const Vec2 jitter_k = jitter[find(k)];
    const double dt = shift[find(k)];
    for (Vec2& p : c.path) p = transform_point(t, p) + jitter_k;
    for (double& x : c.time) x = transform_time(t, x) + dt;
    c.start_frame = src.start_frame + static_cast<int>(std::lround((c.time.front() - src.time.front()) * scene.fps));
    if (variation.clip) c.clip.clear(), c.clip_phase_s = 0;
    added.push_back(std::move(c));
  }
  std::vector<int> indices;
  for (std::size_t k = 0; k < added.size(); ++k) indices.push_back(base_index + static_cast<int>(k));
  const std::size_t old_tracks = scene.track_order.size();
  scene.characters.insert(scene.characters.end(), std::make_move_iterator(added.begin()),
                          std::make_move_iterator(added.end()));
  for (SpatialInteraction s : clip.spatial) {
    s.a += base_index, s.b += base_index;
    scene.spatial.push_back(s);
  }
  for (TemporalInteraction s : clip.temporal) {
    s.a += base_index, s.b += base_index;
    s.g *= t.time_scale;
    scene.temporal.push_back(s);
  }
  if (old_tracks)
    for (int i : indices) scene.track_order.push_back(i);
  return indices;
}

}  // namespace troupe::crowd
