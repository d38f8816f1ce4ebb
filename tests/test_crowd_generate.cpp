// Generated scenes (src/crowd/generate.h): the exact sizes of thesis table
// 4.2, determinism, validity, walking speeds and smoothness, interactions
// that hold exactly (eq. 4.1 and 4.2), groups that never collide within
// themselves, the fig. 4.8 crossing with its collisions, the options' errors,
// and `troupe crowd generate`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/generate.h"
#include "crowd/proximity.h"
#include "crowd/scene.h"
#include "crowd/scene_json.h"
#include "test_support.h"

namespace crowd = troupe::crowd;
using crowd::GeneratedKind;
using crowd::Scene;
using crowd::Vec2;

namespace {

constexpr GeneratedKind kAllKinds[] = {
    GeneratedKind::table_4_2_a, GeneratedKind::table_4_2_b, GeneratedKind::table_4_2_c,   GeneratedKind::table_4_2_d,
    GeneratedKind::crossing,    GeneratedKind::dense_group, GeneratedKind::walk_straight, GeneratedKind::walk_turn,
    GeneratedKind::chatting,    GeneratedKind::loiterers,   GeneratedKind::straight_run};

const Scene& generated(GeneratedKind kind) {
  static std::map<GeneratedKind, Scene> cache;
  auto it = cache.find(kind);
  if (it == cache.end()) it = cache.emplace(kind, crowd::generate_scene(kind)).first;
  return it->second;
}

// Connected components of the spatial interactions: the groups that walk together.
std::vector<int> interaction_groups(const Scene& s) {
  std::vector<int> parent(s.characters.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)];
    return x;
  };
  for (const auto& si : s.spatial) parent[static_cast<std::size_t>(find(si.a))] = find(si.b);
  std::vector<int> group(s.characters.size());
  for (std::size_t c = 0; c < group.size(); ++c) group[c] = find(static_cast<int>(c));
  return group;
}

double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Even-odd point in polygon.
bool inside(const std::vector<Vec2>& poly, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

}  // namespace

// ---------------------------------------------------------------- sizes

TEST(CrowdGenerate, TableSizesAreExact) {
  struct Row {
    GeneratedKind kind;
    std::size_t characters;
    long long points;
  };
  for (const Row& r : {Row{GeneratedKind::table_4_2_a, 78, 14040}, Row{GeneratedKind::table_4_2_b, 118, 21240},
                       Row{GeneratedKind::table_4_2_c, 398, 71640}, Row{GeneratedKind::table_4_2_d, 600, 230600}}) {
    const Scene& s = generated(r.kind);
    SCOPED_TRACE(std::string(crowd::generated_kind_name(r.kind)));
    EXPECT_EQ(s.characters.size(), r.characters);
    EXPECT_EQ(s.path_points(), r.points);
    EXPECT_EQ(s.fps, 30.0);
    EXPECT_TRUE(s.obstacles.empty());
  }
  for (GeneratedKind k : {GeneratedKind::table_4_2_a, GeneratedKind::table_4_2_b, GeneratedKind::table_4_2_c})
    for (const auto& c : generated(k).characters) ASSERT_EQ(c.path.size(), 180u);
  std::map<std::size_t, int> lengths;
  for (const auto& c : generated(GeneratedKind::table_4_2_d).characters) ++lengths[c.path.size()];
  EXPECT_EQ(lengths, (std::map<std::size_t, int>{{384, 400}, {385, 200}}));
}

TEST(CrowdGenerate, TableCountsDoNotDependOnFps) {
  const Scene s = crowd::generate_scene(GeneratedKind::table_4_2_a, {.fps = 24, .seed = 1});
  EXPECT_EQ(s.fps, 24.0);
  EXPECT_EQ(s.characters.size(), 78u);
  EXPECT_EQ(s.path_points(), 14040);
  // The crossing and the dense group last a fixed time instead.
  EXPECT_EQ(crowd::generate_scene(GeneratedKind::dense_group, {.fps = 24, .seed = 1}).characters[0].path.size(), 480u);
  EXPECT_EQ(generated(GeneratedKind::dense_group).characters[0].path.size(), 600u);
  EXPECT_EQ(generated(GeneratedKind::crossing).characters[0].path.size(), 360u);
}

// ---------------------------------------------------------------- determinism and validity

TEST(CrowdGenerate, SameSeedSameSceneBitForBit) {
  for (GeneratedKind k : {GeneratedKind::table_4_2_b, GeneratedKind::crossing, GeneratedKind::dense_group}) {
    const Scene a = crowd::generate_scene(k), b = crowd::generate_scene(k);
    EXPECT_TRUE(a == b) << crowd::generated_kind_name(k);
    EXPECT_EQ(crowd::scene_to_json(a), crowd::scene_to_json(b));
    const Scene other = crowd::generate_scene(k, {.fps = 30, .seed = 2});
    EXPECT_FALSE(a == other) << "seed 2 gave the scene of seed 1";
    EXPECT_EQ(other.characters.size(), a.characters.size());
    EXPECT_EQ(other.path_points(), a.path_points());
  }
  // Points of the seed-1 table (a) as first generated: fixed by std::mt19937_64 (whose output the standard defines)
  // and our own mapping of it, not by a standard library's distributions, so every platform gives them.
  const Scene& a = generated(GeneratedKind::table_4_2_a);
  EXPECT_NEAR(a.characters[0].path[0].x, 5.999493099308692, 1e-9);
  EXPECT_NEAR(a.characters[0].path[0].y, 5.583386298301583, 1e-9);
  EXPECT_NEAR(a.characters[5].path[100].x, 8.215732162850648, 1e-9);
  EXPECT_NEAR(a.characters[5].path[100].y, 6.175334391583946, 1e-9);
}

TEST(CrowdGenerate, EveryKindIsValidAndRoundTrips) {
  for (GeneratedKind k : kAllKinds) {
    const Scene& s = generated(k);
    SCOPED_TRACE(std::string(crowd::generated_kind_name(k)));
    EXPECT_NO_THROW(crowd::validate(s));
    EXPECT_EQ(s.source, "generated " + std::string(crowd::generated_kind_name(k)) + " (seed 1)");
    const Scene back = crowd::scene_from_json(crowd::scene_to_json(s), "generated.json");
    EXPECT_TRUE(back == s);
    std::set<long> ids;
    for (const auto& c : s.characters) {
      ids.insert(c.id);
      EXPECT_TRUE(c.clip.empty());
      EXPECT_EQ(c.heading_offset_deg, 0.0);
      for (std::size_t i = 0; i < c.time.size(); ++i)
        ASSERT_EQ(c.time[i], static_cast<double>(c.start_frame + static_cast<int>(i)) / s.fps) << "point " << i;
    }
    EXPECT_EQ(ids.size(), s.characters.size());
  }
}

// ---------------------------------------------------------------- motion

TEST(CrowdGenerate, WalkingSpeedAndSmoothPaths) {
  for (GeneratedKind k : kAllKinds) {
    const Scene& s = generated(k);
    SCOPED_TRACE(std::string(crowd::generated_kind_name(k)));
    double lo = 1e9, hi = 0, worst_turn = 0, worst_accel = 0;
    for (const auto& c : s.characters) {
      for (std::size_t i = 0; i + 1 < c.path.size(); ++i) {
        const double v = dist(c.path[i], c.path[i + 1]) * s.fps;
        lo = std::min(lo, v), hi = std::max(hi, v);
        if (i + 2 < c.path.size()) {
          const Vec2 d1{c.path[i + 1].x - c.path[i].x, c.path[i + 1].y - c.path[i].y};
          const Vec2 d2{c.path[i + 2].x - c.path[i + 1].x, c.path[i + 2].y - c.path[i + 1].y};
          worst_turn =
              std::max(worst_turn, std::fabs(std::atan2(d1.x * d2.y - d1.y * d2.x, d1.x * d2.x + d1.y * d2.y)));
          worst_accel = std::max(worst_accel, std::hypot(d2.x - d1.x, d2.y - d1.y) * s.fps * s.fps);
        }
      }
    }
    // Walking pace, but in the slower group clips.
    const bool run = k == GeneratedKind::straight_run;
    const double slowest = k == GeneratedKind::chatting ? 0.55 : k == GeneratedKind::loiterers ? 0.2 : run ? 3.0 : 1.0;
    const double fastest = k == GeneratedKind::chatting ? 1.05 : k == GeneratedKind::loiterers ? 0.7 : run ? 3.6 : 1.6;
    EXPECT_GE(lo, slowest);
    EXPECT_LE(hi, fastest);
    // Smooth: turning at most 0.5 degree a frame (15 degrees a second) and accelerating below 0.5 m/s².
    EXPECT_LT(worst_turn, 0.5 * 3.14159265358979 / 180) << worst_turn;
    EXPECT_LT(worst_accel, 0.5) << worst_accel;
  }
}

TEST(CrowdGenerate, GroupsNeverCollideWithinThemselves) {
  for (GeneratedKind k :
       {GeneratedKind::table_4_2_a, GeneratedKind::table_4_2_c, GeneratedKind::table_4_2_d, GeneratedKind::dense_group,
        GeneratedKind::walk_straight, GeneratedKind::walk_turn, GeneratedKind::chatting, GeneratedKind::loiterers}) {
    const Scene& s = generated(k);
    SCOPED_TRACE(std::string(crowd::generated_kind_name(k)));
    const auto group = interaction_groups(s);
    for (const auto& c : crowd::find_contacts(s, 0.5))
      EXPECT_NE(group[static_cast<std::size_t>(c.a)], group[static_cast<std::size_t>(c.b)])
          << "characters " << c.a << " and " << c.b << " of one group are " << c.distance << " m apart at frame "
          << c.closest_frame;
  }
  // The dense group is one group.
  const auto g = interaction_groups(generated(GeneratedKind::dense_group));
  EXPECT_EQ(std::set<int>(g.begin(), g.end()).size(), 1u);
  EXPECT_TRUE(crowd::find_contacts(generated(GeneratedKind::dense_group), 0.5).empty());
  // Groups of about 10 in the tables.
  const auto ga = interaction_groups(generated(GeneratedKind::table_4_2_a));
  std::map<int, int> sizes;
  for (int x : ga) ++sizes[x];
  EXPECT_EQ(sizes.size(), 8u);
  for (const auto& [root, n] : sizes) EXPECT_TRUE(n == 9 || n == 10) << n;
}

// ---------------------------------------------------------------- interactions

TEST(CrowdGenerate, InteractionsHoldExactly) {
  for (GeneratedKind k : kAllKinds) {
    const Scene& s = generated(k);
    SCOPED_TRACE(std::string(crowd::generated_kind_name(k)));
    double worst = 0, worst_time = 0, farthest = 0;
    for (const auto& si : s.spatial) {
      const auto& a = s.characters[static_cast<std::size_t>(si.a)];
      const auto& b = s.characters[static_cast<std::size_t>(si.b)];
      const Vec2 pa = a.path[static_cast<std::size_t>(si.i)], pb = b.path[static_cast<std::size_t>(si.j)];
      const Vec2 ta = crowd::path_tangent(a, si.i), tb = crowd::path_tangent(b, si.j);
      // Eq. 4.1 both ways, R90 (x, y) = (-y, x).
      const Vec2 ea{pb.x + si.cx * tb.x - si.cy * tb.y - pa.x, pb.y + si.cx * tb.y + si.cy * tb.x - pa.y};
      const Vec2 eb{pa.x + si.dx * ta.x - si.dy * ta.y - pb.x, pa.y + si.dx * ta.y + si.dy * ta.x - pb.y};
      worst = std::max({worst, std::hypot(ea.x, ea.y), std::hypot(eb.x, eb.y)});
      farthest = std::max(farthest, dist(pa, pb));
      EXPECT_EQ(si.i, si.j);  // neighbours walking together, tied at the same moment
    }
    for (const auto& ti : s.temporal) {
      const double e = s.characters[static_cast<std::size_t>(ti.a)].time[static_cast<std::size_t>(ti.i)] -
                       (s.characters[static_cast<std::size_t>(ti.b)].time[static_cast<std::size_t>(ti.j)] + ti.g);
      worst_time = std::max(worst_time, std::fabs(e));
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_EQ(worst_time, 0.0);
    if (!s.spatial.empty()) {
      EXPECT_LT(farthest, 1.5) << "an interaction between characters that are not neighbours";
    }
  }
  EXPECT_TRUE(generated(GeneratedKind::crossing).spatial.empty());
}

TEST(CrowdGenerate, InteractionCounts) {
  // Dense group: 5 × 8 formation, 8·4 side-by-side + 5·7 one-behind-the-other = 67 neighbour pairs, tied every
  // 0.5 s (15 frames) of its 600 points: 40 moments.
  const Scene& d = generated(GeneratedKind::dense_group);
  EXPECT_EQ(d.spatial.size(), 67u * 40u);
  EXPECT_EQ(d.temporal.size(), 67u * 40u);
  // Tables: every second (6 moments of 180 points) between neighbours, one temporal tie per consecutive members.
  const Scene& a = generated(GeneratedKind::table_4_2_a);
  EXPECT_EQ(a.spatial.size() % 6, 0u);
  EXPECT_GT(a.spatial.size(), 6u * 78u / 2);
  EXPECT_EQ(a.temporal.size(), 78u - 8u);
  for (const auto& si : a.spatial) EXPECT_EQ(si.i % 30, 0);
}

// ---------------------------------------------------------------- the crossing (fig. 4.8)

TEST(CrowdGenerate, CrossingFromFourDirectionsCollides) {
  const Scene& s = generated(GeneratedKind::crossing);
  ASSERT_EQ(s.characters.size(), 100u);
  std::map<std::string, int> directions;
  for (const auto& c : s.characters) {
    const Vec2 a = c.path.front(), b = c.path.back();
    const double dx = b.x - a.x, dy = b.y - a.y;
    const std::string dir = std::fabs(dx) > std::fabs(dy) ? (dx > 0 ? "east" : "west") : (dy > 0 ? "north" : "south");
    ++directions[dir];
    EXPECT_GT(std::hypot(dx, dy), 12.0) << "character " << c.id << " does not cross";
    // It starts outside the 10 m square and crosses it: its path passes near the middle line.
    const double start_out = std::max(std::fabs(a.x), std::fabs(a.y));
    EXPECT_GT(start_out, 5.0) << c.id;
    for (const auto& o : s.obstacles)
      for (const Vec2& p : c.path)
        ASSERT_FALSE(inside(o.polygon, p)) << "character " << c.id << " walks into an obstacle";
  }
  EXPECT_EQ(directions, (std::map<std::string, int>{{"east", 25}, {"north", 25}, {"south", 25}, {"west", 25}}));
  EXPECT_EQ(s.obstacles.size(), 4u);
  const auto contacts = crowd::find_contacts(s, 0.5);
  const std::size_t pairs = crowd::colliding_pairs(contacts);
  std::printf("crossing: %zu pairs closer than 0.5 m (%zu contacts)\n", pairs, contacts.size());
  EXPECT_GE(pairs, 20u);
  // Only members of different groups (ids 1-25, 26-50, ...) collide.
  for (const auto& c : contacts) EXPECT_NE(c.a / 25, c.b / 25) << c.a << " " << c.b;
}

// ---------------------------------------------------------------- names and errors

TEST(CrowdGenerate, KindNames) {
  ASSERT_EQ(crowd::generated_kinds().size(), 11u);
  for (const auto& k : crowd::generated_kinds()) {
    EXPECT_EQ(crowd::parse_generated_kind(k.name), k.kind);
    EXPECT_EQ(crowd::generated_kind_name(k.kind), k.name);
    EXPECT_FALSE(k.description.empty());
  }
  EXPECT_EQ(crowd::parse_generated_kind("table-4.2a"), GeneratedKind::table_4_2_a);
  EXPECT_EQ(crowd::parse_generated_kind("dense-group"), GeneratedKind::dense_group);
  EXPECT_FALSE(crowd::parse_generated_kind("Crossing"));
  EXPECT_FALSE(crowd::parse_generated_kind(""));
  EXPECT_EQ(crowd::generated_kind_names(),
            "table-4.2a, table-4.2b, table-4.2c, table-4.2d, crossing, dense-group, walk-straight, walk-turn, "
            "chatting, loiterers, straight-run");
}

TEST(CrowdGenerate, BadFpsIsRefused) {
  for (double fps : {0.0, -30.0, 0.5, 1001.0, std::nan("")}) {
    try {
      crowd::generate_scene(GeneratedKind::crossing, {.fps = fps, .seed = 1});
      ADD_FAILURE() << "fps " << fps << " accepted";
    } catch (const troupe::base::Error& e) {
      EXPECT_NE(std::string(e.what()).find("fps must be between 1 and 1000"), std::string::npos) << e.what();
    }
  }
}

// ---------------------------------------------------------------- the command

TEST(CrowdGenerateCli, WritesALoadableScene) {
  troupe::test::ScratchDir dir("crowd-generate");
  const std::string out = dir.file("dense.json");
  const auto r = troupe::test::run_troupe("crowd generate dense-group --out '" + out + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = troupe::test::parse_json(r.output);
  EXPECT_EQ(j["characters"], 40);
  EXPECT_EQ(j["path_points"], 24000);
  EXPECT_EQ(j["spatial_interactions"], 2680);
  EXPECT_EQ(j["temporal_interactions"], 2680);
  EXPECT_EQ(j["colliding_pairs"], 0);
  EXPECT_EQ(j["out"], out);
  const Scene loaded = crowd::load_scene(out);
  EXPECT_TRUE(loaded == generated(GeneratedKind::dense_group));

  const auto t =
      troupe::test::run_troupe("crowd generate table-4.2a --seed 7 --fps 25 --out '" + dir.file("a.json") + "'");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("78 characters, 14040 path points at 25 fps"), std::string::npos) << t.output;
  EXPECT_TRUE(crowd::load_scene(dir.file("a.json")) ==
              crowd::generate_scene(GeneratedKind::table_4_2_a, {.fps = 25, .seed = 7}));

  const auto c = troupe::test::run_troupe("crowd generate crossing --out '" + dir.file("c.json") + "'");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("4 obstacles"), std::string::npos) << c.output;
}

TEST(CrowdGenerateCli, RejectsAnUnknownKind) {
  troupe::test::ScratchDir dir("crowd-generate-bad");
  const std::string out = dir.file("x.json");
  const auto r = troupe::test::run_troupe("crowd generate table-4.2e --out '" + out + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(
      r.output.find("unknown scene kind 'table-4.2e' (expected one of: table-4.2a, table-4.2b, table-4.2c, "
                    "table-4.2d, crossing, dense-group, walk-straight, walk-turn, chatting, loiterers, straight-run)"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto f = troupe::test::run_troupe("crowd generate crossing --fps 0 --out '" + out + "'");
  EXPECT_NE(f.exit_code, 0);
  EXPECT_NE(f.output.find("--fps"), std::string::npos) << f.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}
