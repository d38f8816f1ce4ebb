#include "crowd/generate.h"
#include "base/math.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "base/error.h"
#include "base/rng.h"

namespace troupe::crowd {

namespace {

using base::kPi;

using base::Rng;

// ---------------------------------------------------------------- groups

// The spine a group walks along: its centre starts at `start` heading
// `heading0` (radians) at `speed` (m/s); the heading then follows
//   θ(t) = heading0 + wobble·(sin(ω t + φ) − sin φ) + turn·(1 − cos(π t / T)),
// a gentle wobble plus (for turn ≠ 0) a turn of 2·turn radians over T seconds.
struct Spine {
  Vec2 start;
  double heading0 = 0, speed = 1.3;
  double wobble = 0, omega = 0, phase = 0;
  double turn = 0, turn_period = 1;

  double heading(double t) const {
    return heading0 + wobble * (std::sin(omega * t + phase) - std::sin(phase)) +
           turn * (1.0 - std::cos(kPi * t / turn_period));
  }
};

// A member's place in the formation (metres: f ahead of the centre, l to its
// left) and its slow wander about it (amplitude m, angular frequency rad/s, phase).
struct Member {
  double f = 0, l = 0;
  double wander_f = 0, omega_f = 0, phase_f = 0;
  double wander_l = 0, omega_l = 0, phase_l = 0;
};

struct GroupSpec {
  Spine spine;
  std::vector<Member> members;
  int points = 0;        // path points of every member
  double spacing = 1.0;  // metres between neighbours in the formation
};

// `n` members in `cols` columns (row 0 in front; a partial last row centred).
std::vector<Member> formation(int n, int cols, double spacing) {
  std::vector<Member> m(static_cast<std::size_t>(n));
  const int rows = (n + cols - 1) / cols;
  for (int k = 0; k < n; ++k) {
    const int r = k / cols, col = k % cols;
    const int in_row = std::min(cols, n - r * cols);
    m[static_cast<std::size_t>(k)].f = (0.5 * (rows - 1) - r) * spacing;
    m[static_cast<std::size_t>(k)].l = (0.5 * (in_row - 1) - col) * spacing;
  }
  return m;
}

// Gives every member a slow wander of at most `amplitude` metres along and
// across, with periods of 6–10 s.
void add_wander(std::vector<Member>& members, double amplitude, Rng& rng) {
  for (Member& m : members) {
    m.wander_f = rng.uniform(0.5, 1.0) * amplitude;
    m.omega_f = 2 * kPi / rng.uniform(6.0, 10.0);
    m.phase_f = rng.uniform(0, 2 * kPi);
    m.wander_l = rng.uniform(0.5, 1.0) * amplitude;
    m.omega_l = 2 * kPi / rng.uniform(6.0, 10.0);
    m.phase_l = rng.uniform(0, 2 * kPi);
  }
}

// The group's characters (ids from `first_id`, starting at scene frame 0)
// appended to the scene; returns the index of its first character.
int add_group(Scene& scene, const GroupSpec& g, long first_id) {
  const double dt = 1.0 / scene.fps;
  const auto n = static_cast<std::size_t>(g.points);
  // The spine per frame: centre (midpoint-rule integration of the heading) and heading.
  std::vector<Vec2> centre(n);
  std::vector<double> heading(n);
  Vec2 c = g.spine.start;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    centre[k] = c;
    heading[k] = g.spine.heading(t);
    const double h = g.spine.heading(t + 0.5 * dt);
    c = {c.x + g.spine.speed * dt * std::cos(h), c.y + g.spine.speed * dt * std::sin(h)};
  }
  const int first = static_cast<int>(scene.characters.size());
  for (std::size_t m = 0; m < g.members.size(); ++m) {
    const Member& mb = g.members[m];
    Character ch;
    ch.id = first_id + static_cast<long>(m);
    ch.start_frame = 0;
    ch.path.resize(n);
    ch.time.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * dt;
      const double f = mb.f + mb.wander_f * std::sin(mb.omega_f * t + mb.phase_f);
      const double l = mb.l + mb.wander_l * std::sin(mb.omega_l * t + mb.phase_l);
      const double cs = std::cos(heading[k]), sn = std::sin(heading[k]);
      ch.path[k] = {centre[k].x + f * cs - l * sn, centre[k].y + f * sn + l * cs};
      ch.time[k] = static_cast<double>(ch.start_frame + static_cast<int>(k)) / scene.fps;
    }
    scene.characters.push_back(std::move(ch));
  }
  return first;
}

// ---------------------------------------------------------------- interactions

void add_spatial(Scene& scene, int a, int i, int b, int j) {
  SpatialInteraction s;
  if (exact_spatial_interaction(scene, a, i, b, j, s)) scene.spatial.push_back(s);
}

void add_temporal(Scene& scene, int a, int i, int b, int j) {
  const double ta = scene.characters[static_cast<std::size_t>(a)].time[static_cast<std::size_t>(i)];
  const double tb = scene.characters[static_cast<std::size_t>(b)].time[static_cast<std::size_t>(j)];
  scene.temporal.push_back({a, i, b, j, ta - tb});
}

// Pairs of members that are neighbours in the formation: side by side or one
// behind the other (not diagonal), as member indices a < b.
std::vector<std::array<int, 2>> neighbour_pairs(const GroupSpec& g) {
  std::vector<std::array<int, 2>> pairs;
  const double limit = 1.2 * g.spacing;
  for (std::size_t a = 0; a < g.members.size(); ++a)
    for (std::size_t b = a + 1; b < g.members.size(); ++b) {
      const double df = g.members[a].f - g.members[b].f, dl = g.members[a].l - g.members[b].l;
      if (std::hypot(df, dl) <= limit) pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
    }
  return pairs;
}

// Path point indices every `interval_s` seconds from 0 (no repeats).
std::vector<int> instants(int points, double interval_s, double fps) {
  std::vector<int> out;
  for (int k = 0;; ++k) {
    const int i = static_cast<int>(std::lround(k * interval_s * fps));
    if (i >= points) break;
    if (out.empty() || i != out.back()) out.push_back(i);
  }
  return out;
}

// Spatial interactions every `spatial_s` seconds between neighbours; temporal
// ones every `temporal_s` seconds between neighbours (temporal_s > 0), or
// (temporal_s == 0) once, at the middle of the path, between consecutive members.
void add_group_interactions(Scene& scene, const GroupSpec& g, int first, double spatial_s, double temporal_s,
                            bool side_by_side_only = false) {
  auto pairs = neighbour_pairs(g);
  if (side_by_side_only)
    std::erase_if(pairs, [&](const std::array<int, 2>& p) {
      return g.members[static_cast<std::size_t>(p[0])].f != g.members[static_cast<std::size_t>(p[1])].f;
    });
  for (int i : instants(g.points, spatial_s, scene.fps))
    for (const auto& p : pairs) add_spatial(scene, first + p[0], i, first + p[1], i);
  if (temporal_s > 0) {
    for (int i : instants(g.points, temporal_s, scene.fps))
      for (const auto& p : pairs) add_temporal(scene, first + p[0], i, first + p[1], i);
  } else {
    const int mid = g.points / 2;
    for (int m = 0; m + 1 < static_cast<int>(g.members.size()); ++m)
      add_temporal(scene, first + m, mid, first + m + 1, mid);
  }
}

// ---------------------------------------------------------------- the kinds

// Thesis table 4.2: `batches` of (characters, points each), in groups of
// about 10 on a jittered grid.
Scene table_scene(const std::vector<std::array<int, 2>>& batches, Rng& rng, double fps) {
  constexpr int kGroupSize = 10;
  struct Slot {
    int size, points;
  };
  std::vector<Slot> slots;
  for (const auto& [count, points] : batches) {
    const int groups = (count + kGroupSize - 1) / kGroupSize;
    for (int k = 0; k < groups; ++k) slots.push_back({count / groups + (k < count % groups ? 1 : 0), points});
  }
  int max_points = 0;
  for (const Slot& s : slots) max_points = std::max(max_points, s.points);
  const double travel = 1.4 * (max_points - 1) / fps;  // metres at the fastest group speed
  const double cell = travel + 4.5;
  const int grid = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(slots.size()))));

  Scene scene;
  scene.fps = fps;
  long next_id = 1;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    GroupSpec g;
    g.points = slots[k].points;
    g.spacing = 1.0;
    const int cols = rng.uniform() < 0.5 ? 2 : 3;
    g.members = formation(slots[k].size, cols, g.spacing);
    add_wander(g.members, 0.06, rng);
    Spine& s = g.spine;
    s.speed = rng.uniform(1.2, 1.4);
    s.heading0 = rng.uniform(0, 2 * kPi);
    s.wobble = rng.uniform(0.15, 0.3);
    s.omega = 0.1 / s.wobble * rng.uniform(0.6, 1.0);  // turning rate ≤ 0.1 rad/s
    s.phase = rng.uniform(0, 2 * kPi);
    // The middle of the walk near the centre of the group's grid cell.
    const double jx = std::clamp(rng.normal(), -2.0, 2.0) * 0.5, jy = std::clamp(rng.normal(), -2.0, 2.0) * 0.5;
    const double cx = (static_cast<double>(k % static_cast<std::size_t>(grid)) + 0.5) * cell + jx;
    const double cy = (static_cast<double>(k / static_cast<std::size_t>(grid)) + 0.5) * cell + jy;
    const double half = 0.5 * s.speed * (g.points - 1) / fps;
    s.start = {cx - half * std::cos(s.heading0), cy - half * std::sin(s.heading0)};
    const int first = add_group(scene, g, next_id);
    next_id += static_cast<long>(g.members.size());
    add_group_interactions(scene, g, first, 1.0, 0.0);
  }
  return scene;
}

Obstacle square(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}; }

// Fig. 4.8: four groups of 5 × 5 cross a 10 m square from the four sides.
Scene crossing_scene(Rng& rng, double fps) {
  constexpr double kDuration = 12.0, kHalf = 5.0, kBlock = 12.0;
  Scene scene;
  scene.fps = fps;
  const int points = std::max(2, static_cast<int>(std::lround(kDuration * fps)));
  long next_id = 1;
  // West (heading east), east, south (heading north), north.
  constexpr std::array<double, 4> kHeadings{0.0, kPi, 0.5 * kPi, -0.5 * kPi};
  for (const double heading : kHeadings) {
    GroupSpec g;
    g.points = points;
    g.spacing = 1.0;
    g.members = formation(25, 5, g.spacing);
    add_wander(g.members, 0.06, rng);
    Spine& s = g.spine;
    s.speed = rng.uniform(1.2, 1.35);
    s.heading0 = heading + rng.uniform(-0.02, 0.02);
    s.wobble = 0.05;
    s.omega = 0.03 / s.wobble * rng.uniform(0.6, 1.0);
    s.phase = rng.uniform(0, 2 * kPi);
    const double back = rng.uniform(7.5, 8.5);   // start this far before the middle
    const double side = rng.uniform(-0.5, 0.5);  // off the street's axis
    const double cs = std::cos(heading), sn = std::sin(heading);
    s.start = {-back * cs - side * sn, -back * sn + side * cs};
    add_group(scene, g, next_id);
    next_id += static_cast<long>(g.members.size());
  }
  // The blocks at the four corners of the crossing.
  scene.obstacles.push_back(square(kHalf, kHalf, kBlock, kBlock));
  scene.obstacles.push_back(square(-kBlock, kHalf, -kHalf, kBlock));
  scene.obstacles.push_back(square(-kBlock, -kBlock, -kHalf, -kHalf));
  scene.obstacles.push_back(square(kHalf, -kBlock, kBlock, -kHalf));
  return scene;
}

// One group of 5 × 8, 0.9 m apart, turning left over 20 s, densely tied.
Scene dense_group_scene(Rng& rng, double fps) {
  constexpr double kDuration = 20.0;
  Scene scene;
  scene.fps = fps;
  GroupSpec g;
  g.points = std::max(2, static_cast<int>(std::lround(kDuration * fps)));
  g.spacing = 0.9;
  g.members = formation(40, 5, g.spacing);
  add_wander(g.members, 0.04, rng);
  Spine& s = g.spine;
  s.speed = rng.uniform(1.28, 1.32);
  s.heading0 = rng.uniform(-0.1, 0.1);
  s.turn_period = kDuration;
  s.turn = 0.08 * kDuration / kPi * rng.uniform(0.9, 1.0);  // peak turning rate ≤ 0.08 rad/s, 2·turn ≈ 60°
  const int first = add_group(scene, g, 1);
  add_group_interactions(scene, g, first, 0.5, 0.5);
  return scene;
}

// ---------------------------------------------------------------- group clips

// The group motion clips Small Town is built from (thesis §4.6): one group
// at the origin heading +x from t = 0, 20 s, tied by interactions every
// 0.5 s between neighbours. `kind` picks formation, speed and spine.
Scene group_clip_scene(GeneratedKind kind, Rng& rng, double fps) {
  constexpr double kDuration = 20.0;
  Scene scene;
  scene.fps = fps;
  GroupSpec g;
  g.points = std::max(2, static_cast<int>(std::lround(kDuration * fps)));
  Spine& s = g.spine;
  s.heading0 = rng.uniform(-0.02, 0.02);
  s.phase = rng.uniform(0, 2 * kPi);
  // The formation, its wander and the speed range of each clip; then its spine.
  struct Formation {
    int members, columns;
    double spacing, wander, slowest, fastest;  // metres, metres, m/s
  };
  Formation f{};
  switch (kind) {
    case GeneratedKind::walk_straight:  // 12 in 4 rows of 3, 1 m apart
    case GeneratedKind::walk_turn:      // the same group, turning
      f = {12, 3, 1.0, 0.05, 1.2, 1.4};
      break;
    case GeneratedKind::chatting:  // three side by side, strolling
      f = {3, 3, 0.8, 0.08, 0.7, 0.9};
      break;
    case GeneratedKind::straight_run:  // 60 runners in 12 rows of 5
      f = {60, 5, 1.2, 0.03, 3.2, 3.4};
      break;
    case GeneratedKind::loiterers:  // two idling along together
      f = {2, 2, 1.0, 0.1, 0.4, 0.5};
      break;
    default:
      throw base::Error("generate: not a group clip kind");
  }
  g.spacing = f.spacing;
  g.members = formation(f.members, f.columns, g.spacing);
  add_wander(g.members, f.wander, rng);
  s.speed = rng.uniform(f.slowest, f.fastest);
  if (kind == GeneratedKind::walk_turn) {  // left by 90° over the 20 s
    s.turn_period = kDuration;
    s.turn = 0.25 * kPi;  // 2·turn = 90°
  } else if (kind == GeneratedKind::straight_run) {
    s.heading0 = 0;  // dead straight
  } else {
    // A gentle wobble: at most 0.02 rad/s walking, 0.05 chatting, 0.12 idling back and forth.
    s.wobble = kind == GeneratedKind::walk_straight ? 0.03 : kind == GeneratedKind::chatting ? 0.2 : 1.2;
    s.omega = (kind == GeneratedKind::walk_straight ? 0.02 : kind == GeneratedKind::chatting ? 0.05 : 0.12) / s.wobble;
  }
  // The group's middle at the origin.
  const double half = 0.5 * s.speed * (g.points - 1) / fps;
  s.start = kind == GeneratedKind::walk_turn || kind == GeneratedKind::loiterers ? Vec2{0, 0} : Vec2{-half, 0};
  const int first = add_group(scene, g, 1);
  // Runners are tied to those beside them only: the rows of a race may fall apart.
  add_group_interactions(scene, g, first, 0.5, 0.5, kind == GeneratedKind::straight_run);
  return scene;
}

constexpr std::array<GeneratedKindInfo, 11> kKinds{{
    {GeneratedKind::table_4_2_a, "table-4.2a",
     "thesis table 4.2 (a): 78 characters, 14,040 path points, groups of ~10"},
    {GeneratedKind::table_4_2_b, "table-4.2b", "thesis table 4.2 (b): 118 characters, 21,240 path points"},
    {GeneratedKind::table_4_2_c, "table-4.2c", "thesis table 4.2 (c): 398 characters, 71,640 path points"},
    {GeneratedKind::table_4_2_d, "table-4.2d", "thesis table 4.2 (d): 600 characters, 230,600 path points"},
    {GeneratedKind::crossing, "crossing",
     "thesis fig. 4.8: 100 characters crossing a 10 m square from four directions, 12 s, many collisions"},
    {GeneratedKind::dense_group, "dense-group",
     "40 characters 0.9 m apart turning together for 20 s, interactions every 0.5 s between neighbours"},
    {GeneratedKind::walk_straight, "walk-straight", "group clip: 12 walking straight along +x in 4 rows of 3, 20 s"},
    {GeneratedKind::walk_turn, "walk-turn", "group clip: 12 walking and turning left by 90 degrees, 20 s"},
    {GeneratedKind::chatting, "chatting", "group clip: 3 strolling and chatting side by side at 0.8 m/s, 20 s"},
    {GeneratedKind::loiterers, "loiterers", "group clip: 2 idling back and forth together at 0.45 m/s, 20 s"},
    {GeneratedKind::straight_run, "straight-run",
     "group clip: 60 running straight along +x in 12 rows of 5, 3.3 m/s, 20 s"},
}};

}  // namespace

std::span<const GeneratedKindInfo> generated_kinds() { return kKinds; }

std::optional<GeneratedKind> parse_generated_kind(std::string_view name) {
  for (const GeneratedKindInfo& k : kKinds)
    if (k.name == name) return k.kind;
  return std::nullopt;
}

std::string_view generated_kind_name(GeneratedKind kind) {
  for (const GeneratedKindInfo& k : kKinds)
    if (k.kind == kind) return k.name;
  return "unknown";
}

std::string generated_kind_names() {
  std::string s;
  for (const GeneratedKindInfo& k : kKinds) {
    if (!s.empty()) s += ", ";
    s += k.name;
  }
  return s;
}

Scene generate_scene(GeneratedKind kind, const GenerateOptions& o) {
  if (!(o.fps >= 1.0 && o.fps <= 1000.0)) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", o.fps);
    throw base::Error(std::string("generate: fps must be between 1 and 1000, got ") + got);
  }
  Rng rng(o.seed);
  Scene scene;
  switch (kind) {
    case GeneratedKind::table_4_2_a:
      scene = table_scene({{78, 180}}, rng, o.fps);
      break;
    case GeneratedKind::table_4_2_b:
      scene = table_scene({{118, 180}}, rng, o.fps);
      break;
    case GeneratedKind::table_4_2_c:
      scene = table_scene({{398, 180}}, rng, o.fps);
      break;
    case GeneratedKind::table_4_2_d:
      scene = table_scene({{400, 384}, {200, 385}}, rng, o.fps);
      break;
    case GeneratedKind::crossing:
      scene = crossing_scene(rng, o.fps);
      break;
    case GeneratedKind::dense_group:
      scene = dense_group_scene(rng, o.fps);
      break;
    case GeneratedKind::walk_straight:
    case GeneratedKind::walk_turn:
    case GeneratedKind::chatting:
    case GeneratedKind::loiterers:
    case GeneratedKind::straight_run:
      scene = group_clip_scene(kind, rng, o.fps);
      break;
    default:
      throw base::Error("generate: unknown scene kind " + std::to_string(static_cast<int>(kind)));
  }
  scene.source = "generated " + std::string(generated_kind_name(kind)) + " (seed " + std::to_string(o.seed) + ")";
  validate(scene);
  return scene;
}

}  // namespace troupe::crowd
