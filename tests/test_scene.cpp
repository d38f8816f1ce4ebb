// The crowd scene (src/crowd/scene.h) and its JSON file format
// (src/crowd/scene_json.h): validation, path tangents, bit-exact round trips,
// atomic saves and the reader's messages on malformed files.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "crowd/scene.h"
#include "crowd/scene_json.h"
#include "test_support.h"

namespace troupe::crowd {
namespace {

using troupe::base::ParseError;

Character make_character(long id, std::vector<Vec2> path, std::vector<double> time) {
  Character c;
  c.id = id;
  c.path = std::move(path);
  c.time = std::move(time);
  return c;
}

// Two characters of three points walking side by side, tied in space and
// time at their middle points, and a triangle obstacle.
Scene small_scene() {
  Scene s;
  s.fps = 30;
  s.source = "hand-made";
  s.characters.push_back(make_character(1, {{0, 0}, {1, 0}, {2, 0}}, {0, 0.1, 0.2}));
  s.characters.push_back(make_character(2, {{0, 1}, {1, 1}, {2, 1}}, {0.5, 0.6, 0.7}));
  s.characters[1].clip = "mocap/bandai1/dataset-1_walk_normal_001.bvh";
  s.characters[1].heading_offset_deg = -12.5;
  s.characters[1].clip_phase_s = 0.375;
  s.characters[1].start_frame = 15;
  s.spatial.push_back({0, 1, 1, 1, 0, -0.5, 0, 0.5});
  s.temporal.push_back({0, 1, 1, 1, -0.5});
  s.obstacles.push_back({{{5, 5}, {6, 5}, {5.5, 6}}});
  return s;
}

std::string validate_message(const Scene& s) {
  try {
    validate(s);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string validate_where(const Scene& s) {
  try {
    validate(s);
  } catch (const SceneError& e) {
    return e.where();
  }
  return "(accepted)";
}

// Every double of a scene, in order, as bits, so -0.0 and 0.0 differ.
std::vector<std::uint64_t> bits(const Scene& s) {
  std::vector<std::uint64_t> b;
  const auto d = [&](double v) { b.push_back(std::bit_cast<std::uint64_t>(v)); };
  d(s.fps);
  for (const Character& c : s.characters) {
    d(c.heading_offset_deg);
    d(c.clip_phase_s);
    for (Vec2 p : c.path) d(p.x), d(p.y);
    for (double t : c.time) d(t);
  }
  for (const SpatialInteraction& i : s.spatial) d(i.cx), d(i.cy), d(i.dx), d(i.dy);
  for (const TemporalInteraction& i : s.temporal) d(i.g);
  for (const Obstacle& o : s.obstacles)
    for (Vec2 p : o.polygon) d(p.x), d(p.y);
  return b;
}

void expect_identical(const Scene& a, const Scene& b) {
  EXPECT_TRUE(a == b);
  EXPECT_EQ(bits(a), bits(b));
}

// ------------------------------------------------------------ validate

TEST(SceneValidate, AcceptsAGoodScene) {
  EXPECT_NO_THROW(validate(small_scene()));
  Scene empty;
  EXPECT_NO_THROW(validate(empty));
  EXPECT_EQ(small_scene().path_points(), 6);
}

TEST(SceneValidate, RejectsEachBadCaseNamingIt) {
  struct Case {
    const char* name;
    std::function<void(Scene&)> spoil;
    const char* message;
    const char* where;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"fps zero", [](Scene& s) { s.fps = 0; }, "fps must be positive and finite, got 0", "fps"},
      {"fps negative", [](Scene& s) { s.fps = -30; }, "fps must be positive and finite, got -30", "fps"},
      {"fps nan", [&](Scene& s) { s.fps = nan; }, "fps must be positive and finite, got nan", "fps"},
      {"fps inf", [&](Scene& s) { s.fps = inf; }, "fps must be positive and finite, got inf", "fps"},
      {"one path point",
       [](Scene& s) {
         s.characters[1].path.resize(1);
         s.characters[1].time.resize(1);
         s.spatial.clear();
         s.temporal.clear();
       },
       "character 1 (id 2): 1 path point, expected at least 2", "characters[1].path"},
      {"no path points",
       [](Scene& s) {
         s.characters[0].path.clear();
         s.characters[0].time.clear();
       },
       "character 0 (id 1): 0 path points, expected at least 2", "characters[0].path"},
      {"time track too short", [](Scene& s) { s.characters[0].time.pop_back(); },
       "character 0 (id 1): time track has 2 values for 3 path points", "characters[0].time"},
      {"time track too long", [](Scene& s) { s.characters[0].time.push_back(9); },
       "character 0 (id 1): time track has 4 values for 3 path points", "characters[0].time"},
      {"time track repeats", [](Scene& s) { s.characters[1].time[2] = 0.6; },
       "character 1 (id 2): time track not strictly increasing at point 2 (0.6 s after 0.6 s)",
       "characters[1].time[2]"},
      {"time track goes back", [](Scene& s) { s.characters[1].time[1] = 0.25; },
       "character 1 (id 2): time track not strictly increasing at point 1 (0.25 s after 0.5 s)",
       "characters[1].time[1]"},
      {"nan time", [&](Scene& s) { s.characters[0].time[1] = nan; },
       "character 0 (id 1): time of point 1 is not finite (nan)", "characters[0].time[1]"},
      {"infinite time", [&](Scene& s) { s.characters[0].time[2] = inf; },
       "character 0 (id 1): time of point 2 is not finite (inf)", "characters[0].time[2]"},
      {"nan x", [&](Scene& s) { s.characters[0].path[1].x = nan; },
       "character 0 (id 1): path point 1 is not finite (nan, 0)", "characters[0].path[1]"},
      {"infinite y", [&](Scene& s) { s.characters[1].path[0].y = -inf; },
       "character 1 (id 2): path point 0 is not finite (0, -inf)", "characters[1].path[0]"},
      {"x beyond the bound", [&](Scene& s) { s.characters[0].path[1].x = 2e9; },
       "character 0 (id 1): path point 1 reaches beyond ±1e9 m (2e+09, 0)", "characters[0].path[1]"},
      {"time beyond the bound", [&](Scene& s) { s.characters[0].time[2] = 1e300; },
       "character 0 (id 1): time of point 2 reaches beyond ±1e9 s (1e+300)", "characters[0].time[2]"},
      {"nan heading", [&](Scene& s) { s.characters[1].heading_offset_deg = nan; },
       "character 1 (id 2): heading_offset_deg is not finite (nan)", "characters[1].heading_offset_deg"},
      {"nan clip phase", [&](Scene& s) { s.characters[0].clip_phase_s = nan; },
       "character 0 (id 1): clip_phase_s is not a finite number of seconds within ±1e9 (nan)",
       "characters[0].clip_phase_s"},
      {"clip phase beyond the bound", [&](Scene& s) { s.characters[1].clip_phase_s = -2e9; },
       "character 1 (id 2): clip_phase_s is not a finite number of seconds within ±1e9 (-2e+09)",
       "characters[1].clip_phase_s"},
      {"duplicate id", [](Scene& s) { s.characters[1].id = 1; }, "character 1 (id 1): id already used by character 0",
       "characters[1].id"},
      {"spatial a missing character", [](Scene& s) { s.spatial[0].a = 5; },
       "spatial interaction 0: a = 5 names no character (the scene has 2)", "spatial[0].a"},
      {"spatial b negative", [](Scene& s) { s.spatial[0].b = -1; },
       "spatial interaction 0: b = -1 names no character (the scene has 2)", "spatial[0].b"},
      {"spatial i past the path", [](Scene& s) { s.spatial[0].i = 3; },
       "spatial interaction 0: i = 3 is not a path point of character 0 (id 1, 3 points)", "spatial[0].i"},
      {"spatial j negative", [](Scene& s) { s.spatial[0].j = -1; },
       "spatial interaction 0: j = -1 is not a path point of character 1 (id 2, 3 points)", "spatial[0].j"},
      {"spatial with itself", [](Scene& s) { s.spatial[0].b = 0; },
       "spatial interaction 0: ties character 0 (id 1) to itself", "spatial[0]"},
      {"spatial nan c", [&](Scene& s) { s.spatial[0].cx = nan; },
       "spatial interaction 0: c = (nan, -0.5) is not finite", "spatial[0].c"},
      {"spatial infinite d", [&](Scene& s) { s.spatial[0].dy = inf; },
       "spatial interaction 0: d = (0, inf) is not finite", "spatial[0].d"},
      {"temporal b missing character", [](Scene& s) { s.temporal[0].b = 2; },
       "temporal interaction 0: b = 2 names no character (the scene has 2)", "temporal[0].b"},
      {"temporal j past the path", [](Scene& s) { s.temporal[0].j = 7; },
       "temporal interaction 0: j = 7 is not a path point of character 1 (id 2, 3 points)", "temporal[0].j"},
      {"temporal with itself", [](Scene& s) { s.temporal[0].a = 1; },
       "temporal interaction 0: ties character 1 (id 2) to itself", "temporal[0]"},
      {"temporal nan g", [&](Scene& s) { s.temporal[0].g = nan; }, "temporal interaction 0: g = nan is not finite",
       "temporal[0].g"},
      {"obstacle of two vertices", [](Scene& s) { s.obstacles[0].polygon.pop_back(); },
       "obstacle 0: 2 vertices, expected at least 3", "obstacles[0].polygon"},
      {"obstacle nan vertex", [&](Scene& s) { s.obstacles[0].polygon[2].y = nan; },
       "obstacle 0: vertex 2 is not finite (5.5, nan)", "obstacles[0].polygon[2]"},
      {"obstacle vertex beyond the bound", [&](Scene& s) { s.obstacles[0].polygon[1].y = -1e12; },
       "obstacle 0: vertex 1 reaches beyond ±1e9 m (6, -1e+12)", "obstacles[0].polygon[1]"},
  };
  for (const Case& c : cases) {
    Scene s = small_scene();
    c.spoil(s);
    EXPECT_THROW(validate(s), troupe::base::Error) << c.name;
    EXPECT_NE(validate_message(s).find(c.message), std::string::npos)
        << c.name << ": got \"" << validate_message(s) << "\", expected \"" << c.message << "\"";
    EXPECT_EQ(validate_where(s), c.where) << c.name;
  }
}

// ------------------------------------------------------------ tangents

TEST(ScenePath, TangentIsCentralInsideAndOneSidedAtTheEnds) {
  const Character c = make_character(7, {{0, 0}, {1, 0}, {3, 1}, {6, 3}}, {0, 1, 2, 3});
  EXPECT_EQ(path_tangent(c, 0), (Vec2{1, 0}));  // p1 - p0
  EXPECT_EQ(path_tangent(c, 1), (Vec2{3, 1}));  // p2 - p0
  EXPECT_EQ(path_tangent(c, 2), (Vec2{5, 3}));  // p3 - p1
  EXPECT_EQ(path_tangent(c, 3), (Vec2{3, 2}));  // p3 - p2
}

TEST(ScenePath, TangentOfShortPaths) {
  const Character two = make_character(1, {{1, 2}, {4, 6}}, {0, 1});
  EXPECT_EQ(path_tangent(two, 0), (Vec2{3, 4}));
  EXPECT_EQ(path_tangent(two, 1), (Vec2{3, 4}));
  const Character one = make_character(2, {{1, 2}}, {0});
  EXPECT_EQ(path_tangent(one, 0), (Vec2{0, 0}));
}

TEST(ScenePath, TangentOutsideThePathThrows) {
  const Character c = make_character(1, {{0, 0}, {1, 0}}, {0, 1});
  EXPECT_THROW(path_tangent(c, -1), troupe::base::Error);
  EXPECT_THROW(path_tangent(c, 2), troupe::base::Error);
  EXPECT_THROW(path_tangent(Character{}, 0), troupe::base::Error);
}

TEST(ScenePath, PathPointsCountsEveryCharacter) {
  Scene s = small_scene();
  s.characters.push_back(make_character(3, std::vector<Vec2>(10), std::vector<double>(10)));
  EXPECT_EQ(s.path_points(), 16);
}

// ------------------------------------------------------------ round trip

TEST(SceneJson, RoundTripOfASmallSceneIsExact) {
  const Scene s = small_scene();
  const std::string text = scene_to_json(s);
  expect_identical(scene_from_json(text, "small.json"), s);
  EXPECT_EQ(text.rfind("{\n  \"format\": \"troupe-scene\",\n  \"version\": 1,\n  \"fps\": 30,", 0), 0u) << text;
  EXPECT_EQ(text.back(), '\n');
  // Writing what was read gives the same text.
  EXPECT_EQ(scene_to_json(scene_from_json(text, "small.json")), text);
}

TEST(SceneJson, ClipPhaseIsWrittenOnlyWhenSetSoScenesWithoutPhasesKeepTheirText) {
  Scene s = small_scene();
  const std::string with = scene_to_json(s);
  EXPECT_NE(with.find("\"heading_offset_deg\": -12.5, \"clip_phase_s\": 0.375,"), std::string::npos) << with;
  EXPECT_EQ(with.find("clip_phase_s"), with.rfind("clip_phase_s"));  // character 0 has none
  s.characters[1].clip_phase_s = 0;
  const std::string without = scene_to_json(s);
  EXPECT_EQ(without.find("clip_phase_s"), std::string::npos) << without;
  expect_identical(scene_from_json(without, "old.json"), s);
}

TEST(SceneJson, EmptySceneRoundTrips) {
  Scene s;
  s.fps = 25;
  expect_identical(scene_from_json(scene_to_json(s), "empty.json"), s);
}

TEST(SceneJson, TrickyDoublesReadBackBitIdentical) {
  const double tricky[] = {0.1,
                           0.2,
                           0.30000000000000004,
                           1.0 / 3.0,
                           1e-300,
                           -1e-300,
                           5e-324,  // smallest subnormal
                           2.2250738585072014e-308,
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           1e21,
                           1e22,
                           12345678901234567890.0,  // written as an integer beyond int64
                           123456789012345678901234567890.0,
                           9007199254740993.0,
                           -9223372036854775808.0,
                           3.141592653589793,
                           -2.718281828459045,
                           1.0,
                           -1.0,
                           100.0,
                           0.0,
                           -0.0};
  Scene s = small_scene();
  Character& c = s.characters[0];
  c.path.clear();
  c.time.clear();
  // Coordinates and times are bounded (±kMaxSceneExtent): a value beyond it
  // is scaled down into the bound there, and every value is also written
  // whole as a temporal coefficient, which is not bounded.
  double t = -kMaxSceneExtent;
  for (double v : tricky) {
    const double x = std::abs(v) <= kMaxSceneExtent ? v : v * 1e-300;
    c.path.push_back({x, -x});
    c.time.push_back(t);
    t = t < 0 ? t / 1e10 + 1 : t * 1.8 + 0.1;  // strictly increasing, through many magnitudes
    TemporalInteraction g = s.temporal[0];
    g.g = v;
    s.temporal.push_back(g);
  }
  c.heading_offset_deg = -0.0;
  c.clip_phase_s = -0.0;
  s.fps = 29.97;
  s.spatial[0] = {0, 3, 1, 1, 0.1, -0.0, 1e-300, 5e-324};
  s.temporal[0].g = -0.0;
  s.obstacles[0].polygon = {{0.1, 0.2}, {-0.0, 1e-300}, {kMaxSceneExtent, -5e-324}};
  const Scene back = scene_from_json(scene_to_json(s), "tricky.json");
  expect_identical(back, s);
  EXPECT_TRUE(std::signbit(back.characters[0].heading_offset_deg));
  EXPECT_TRUE(std::signbit(back.characters[0].clip_phase_s));
  EXPECT_TRUE(std::signbit(back.temporal[0].g));
  EXPECT_TRUE(std::signbit(back.characters[0].path.back().x));
}

TEST(SceneJson, RandomBitPatternsReadBackBitIdentical) {
  std::mt19937_64 rng(20240917);
  Scene s;
  s.fps = 30;
  for (long id = 0; id < 10; ++id) {
    Character c;
    c.id = id * 1000 - 5000;
    c.start_frame = static_cast<int>(id * 37) - 100;
    c.heading_offset_deg = static_cast<double>(id) * 36.0 - 180.0;
    c.clip = "mocap/ünïcödé/clip \"" + std::to_string(id) + "\"\\tab\t.bvh";
    double t = 0;
    for (int k = 0; k < 1000; ++k) {  // 10k points in all
      double v[2];
      for (double& x : v) {
        do x = std::bit_cast<double>(rng());
        while (!(std::isfinite(x) && std::abs(x) <= kMaxSceneExtent));
      }
      c.path.push_back({v[0], v[1]});
      t += 1.0 / 30.0 + static_cast<double>(rng() % 1000) * 1e-9;
      c.time.push_back(t);
    }
    s.characters.push_back(std::move(c));
  }
  for (int n = 0; n < 100; ++n) {
    const int a = n % 10, b = (n + 3) % 10;
    s.spatial.push_back({a, n, b, 999 - n, std::ldexp(1.0, -n), -0.1 * n, 1e-3 / (n + 1), std::sqrt(n + 0.5)});
    s.temporal.push_back({a, 2 * n, b, n, 0.1 * n - 3});
  }
  ASSERT_EQ(s.path_points(), 10000);
  const std::string text = scene_to_json(s);
  expect_identical(scene_from_json(text, "random.json"), s);
}

TEST(SceneJson, SaveLoadFile) {
  test::ScratchDir dir("scene");
  const Scene s = small_scene();
  const std::string path = dir.file("s.json");
  save_scene(s, path);
  expect_identical(load_scene(path), s);
  EXPECT_EQ(troupe::base::read_file(path), scene_to_json(s));
}

TEST(SceneJson, FailedSaveThrowsAndLeavesTheFileAsItWas) {
  test::ScratchDir dir("scene");
  const std::string path = dir.file("s.json");
  save_scene(small_scene(), path);
  const std::string before = troupe::base::read_file(path);

  // Into a folder that does not exist.
  EXPECT_THROW(save_scene(small_scene(), dir.file("missing/s.json")), troupe::base::Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing")));

  // An invalid scene never reaches the disk.
  Scene bad = small_scene();
  bad.characters[0].path[0].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(save_scene(bad, path), troupe::base::Error);

  // A string JSON cannot hold.
  Scene not_utf8 = small_scene();
  not_utf8.characters[1].clip = "clip\xff.bvh";
  try {
    save_scene(not_utf8, path);
    ADD_FAILURE() << "saved a clip name that is not UTF-8";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("the clip of character 1 is not valid UTF-8"), std::string::npos) << e.what();
  }

  // A target that cannot be replaced (a folder in its place).
  std::filesystem::create_directory(dir.file("taken.json"));
  std::filesystem::create_directory(dir.file("taken.json/inside"));
  EXPECT_THROW(save_scene(small_scene(), dir.file("taken.json")), troupe::base::Error);

  EXPECT_EQ(troupe::base::read_file(path), before);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"s.json", "taken.json"})) << "no temporary files left behind";
}

// ------------------------------------------------------------ malformed files

// Lines: 1 {, 2 format, 3 version, 4 fps, 5 characters, 6 character 0,
// 7 character 1, 8 ], 9 spatial, 10 temporal, 11 obstacles, 12 }.
const char* const kGood = R"({
  "format": "troupe-scene",
  "version": 1,
  "fps": 30,
  "characters": [
    {"id": 1, "start_frame": 0, "path": [[0,0],[1,0],[2,0]], "time": [0,0.1,0.2]},
    {"id": 2, "start_frame": 0, "clip": "walk.bvh", "path": [[0,1],[1,1],[2,1]], "time": [0.5,0.6,0.7]}
  ],
  "spatial": [{"a": 0, "i": 1, "b": 1, "j": 1, "c": [0, -0.5], "d": [0, 0.5]}],
  "temporal": [{"a": 0, "i": 1, "b": 1, "j": 1, "g": 0}],
  "obstacles": [{"polygon": [[5,5],[6,5],[5.5,6]]}]
}
)";

std::string spoiled(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(s.find(from, at + 1), std::string::npos) << from << " is not unique";
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The ParseError of reading `text` as bad.json ("(accepted)" if none).
std::string parse_message(const std::string& text, long* line = nullptr) {
  try {
    scene_from_json(text, "bad.json");
  } catch (const troupe::base::ParseError& e) {
    if (line != nullptr) *line = e.line();
    EXPECT_EQ(e.file(), "bad.json");
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ParseError: " << e.what();
    return e.what();
  }
  return "(accepted)";
}

TEST(SceneJsonMalformed, TheGoodTextIsAccepted) {
  const Scene s = scene_from_json(kGood, "good.json");
  ASSERT_EQ(s.characters.size(), 2u);
  EXPECT_EQ(s.characters[1].clip, "walk.bvh");
  EXPECT_EQ(s.characters[0].clip, "");
  EXPECT_EQ(s.characters[0].heading_offset_deg, 0);
  EXPECT_EQ(s.characters[1].clip_phase_s, 0);  // a scene from before phases: every phase 0
  EXPECT_EQ(s.source, "");
  EXPECT_EQ(s.spatial[0].cy, -0.5);
  EXPECT_EQ(s.obstacles[0].polygon[2], (Vec2{5.5, 6}));
}

TEST(SceneJsonMalformed, OptionalKeysMayBeLeftOut) {
  const Scene s =
      scene_from_json(R"({"format": "troupe-scene", "version": 1, "fps": 24, "characters": []})", "min.json");
  EXPECT_EQ(s.fps, 24);
  EXPECT_TRUE(s.characters.empty() && s.spatial.empty() && s.temporal.empty() && s.obstacles.empty());
}

TEST(SceneJsonMalformed, EachGivesFileLineAndLocation) {
  struct Case {
    const char* name;
    std::string text;
    long line;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"syntax error on line 3", spoiled("\"version\": 1,", "\"version\": 1,,"), 3, "bad.json:3: invalid JSON: "},
      {"unterminated", spoiled("\"obstacles\"", "\"obstacles"), 11, "bad.json:11: invalid JSON: "},
      {"NaN literal", spoiled("[1,0]", "[NaN,0]"), 6, "bad.json:6: invalid JSON: "},
      {"truncated after line 6", std::string(kGood).substr(0, std::string(kGood).find("    {\"id\": 2")), 6,
       "bad.json:6: invalid JSON: syntax error while parsing value - unexpected end of input"},
      {"empty", "", 1, "bad.json:1: invalid JSON: "},
      {"wrong format", spoiled("troupe-scene", "troupe-cage"), 2,
       "bad.json:2: format: expected \"troupe-scene\", got \"troupe-cage\""},
      {"format not a string", spoiled("\"troupe-scene\"", "1"), 2,
       "bad.json:2: format: expected \"troupe-scene\", got 1"},
      {"no format", spoiled("\"format\": \"troupe-scene\",", ""), 0, "bad.json: missing required key \"format\""},
      {"newer version", spoiled("\"version\": 1", "\"version\": 2"), 3,
       "bad.json:3: version: version 2 is newer than this troupe reads (1)"},
      {"version zero", spoiled("\"version\": 1", "\"version\": 0"), 3,
       "bad.json:3: version: version 0 is not a scene version"},
      {"version as text", spoiled("\"version\": 1", "\"version\": \"1\""), 3,
       "bad.json:3: version: expected a whole number, got \"1\""},
      {"missing fps", spoiled("\"fps\": 30,", ""), 0, "bad.json: missing required key \"fps\""},
      {"missing start_frame", spoiled("\"id\": 2, \"start_frame\": 0, ", "\"id\": 2, "), 7,
       "bad.json:7: characters[1]: missing required key \"start_frame\""},
      {"missing time", spoiled(", \"time\": [0,0.1,0.2]", ""), 6,
       "bad.json:6: characters[0]: missing required key \"time\""},
      {"missing g", spoiled(", \"g\": 0", ""), 10, "bad.json:10: temporal[0]: missing required key \"g\""},
      {"string instead of number", spoiled("[1,0]", "[\"1\",0]"), 6,
       "bad.json:6: characters[0].path[1]: expected [x, y] of two finite numbers, got [\"1\",0]"},
      {"string fps", spoiled("\"fps\": 30", "\"fps\": \"30\""), 4,
       "bad.json:4: fps: expected a finite number, got \"30\""},
      {"three coordinates", spoiled("[2,1]", "[2,1,0]"), 7,
       "bad.json:7: characters[1].path[2]: expected [x, y] of two finite numbers, got [2,1,0]"},
      {"1e999 fps", spoiled("\"fps\": 30", "\"fps\": 1e999"), 4,
       "bad.json:4: fps: number overflow parsing '1e999' (expected a finite number)"},
      {"1e999 in a path", spoiled("[2,1]", "[2,-1e999]"), 7,
       "bad.json:7: characters[1].path[2][1]: number overflow parsing '-1e999' (expected a finite number)"},
      {"null time", spoiled("[0,0.1,0.2]", "[0,null,0.2]"), 6,
       "bad.json:6: characters[0].time[1]: expected a finite number (seconds), got null"},
      {"null coordinate", spoiled("[5.5,6]", "[5.5,null]"), 11,
       "bad.json:11: obstacles[0].polygon[2]: expected [x, y] of two finite numbers, got [5.5,null]"},
      {"null c", spoiled("\"c\": [0, -0.5]", "\"c\": null"), 9,
       "bad.json:9: spatial[0].c: expected [cx, cy] of two finite numbers, got null"},
      {"fractional id", spoiled("\"id\": 2", "\"id\": 2.5"), 7,
       "bad.json:7: characters[1].id: expected a whole number, got 2.5"},
      {"huge start_frame", spoiled("\"id\": 2, \"start_frame\": 0", "\"id\": 2, \"start_frame\": 9999999999"), 7,
       "bad.json:7: characters[1].start_frame: expected a whole number from -2147483648 to 2147483647, got 9999999999"},
      {"unknown key", spoiled("\"clip\": \"walk.bvh\"", "\"clip\": \"walk.bvh\", \"heading\": 3"), 7,
       "bad.json:7: characters[1]: unknown key \"heading\" (expected id, start_frame, clip, heading_offset_deg, "
       "clip_phase_s, path, time)"},
      {"clip phase not a number", spoiled("\"clip\": \"walk.bvh\"", "\"clip\": \"walk.bvh\", \"clip_phase_s\": \"x\""),
       7, "bad.json:7: characters[1].clip_phase_s: expected a finite number, got \"x\""},
      {"duplicate key", spoiled("\"fps\": 30,", "\"fps\": 30, \"fps\": 25,"), 0, "bad.json: duplicate key \"fps\""},
      {"duplicate key inside", spoiled("\"g\": 0", "\"g\": 0, \"g\": 1"), 10,
       "bad.json:10: temporal[0]: duplicate key \"g\""},
      {"top level array", "[1, 2]", 0, "bad.json: expected a JSON object (a troupe scene), got [1,2]"},
      {"bad interaction index", spoiled("\"b\": 1, \"j\": 1, \"c\"", "\"b\": 7, \"j\": 1, \"c\""), 9,
       "bad.json:9: spatial interaction 0: b = 7 names no character (the scene has 2) (at spatial[0].b)"},
      {"bad point index", spoiled("\"j\": 1, \"g\"", "\"j\": 3, \"g\""), 10,
       "bad.json:10: temporal interaction 0: j = 3 is not a path point of character 1 (id 2, 3 points) (at "
       "temporal[0].j)"},
      {"time not increasing", spoiled("0.6,0.7", "0.6,0.6"), 7,
       "bad.json:7: character 1 (id 2): time track not strictly increasing at point 2 (0.6 s after 0.6 s) (at "
       "characters[1].time[2])"},
      {"time track short", spoiled("[0.5,0.6,0.7]", "[0.5,0.6]"), 7,
       "bad.json:7: character 1 (id 2): time track has 2 values for 3 path points (at characters[1].time)"},
      {"duplicate id", spoiled("\"id\": 2", "\"id\": 1"), 7,
       "bad.json:7: character 1 (id 1): id already used by character 0 (at characters[1].id)"},
      {"zero fps", spoiled("\"fps\": 30", "\"fps\": 0"), 4,
       "bad.json:4: fps must be positive and finite, got 0 (at fps)"},
      {"obstacle of two vertices", spoiled("[[5,5],[6,5],[5.5,6]]", "[[5,5],[6,5]]"), 11,
       "bad.json:11: obstacle 0: 2 vertices, expected at least 3 (at obstacles[0].polygon)"},
  };
  for (const Case& c : cases) {
    long line = -1;
    const std::string m = parse_message(c.text, &line);
    EXPECT_NE(m.find(c.message), std::string::npos)
        << c.name << ": got \"" << m << "\", expected \"" << c.message << "\"";
    EXPECT_EQ(line, c.line) << c.name << ": " << m;
  }
  const std::string not_array = parse_message(R"({"format": "troupe-scene", "version": 1, "fps": 30,
    "characters": {"id": 1}})");
  EXPECT_NE(not_array.find("bad.json:2: characters: expected an array, got {\"id\":1}"), std::string::npos)
      << not_array;
}

TEST(SceneJsonMalformed, NaNIsNeverAccepted) {
  for (const char* bad : {"NaN", "nan", "-nan", "Infinity", "-Infinity", "1e999", "-1e999", "null", "\"nan\""}) {
    const std::string text = spoiled("[1,0]", std::string("[") + bad + ",0]");
    EXPECT_THROW(scene_from_json(text, "bad.json"), troupe::base::ParseError) << bad;
  }
}

TEST(SceneJsonMalformed, LoadNamesTheFile) {
  test::ScratchDir dir("scene");
  const std::string path = dir.file("broken.json");
  troupe::base::write_file_atomic(path, spoiled("\"version\": 1,", "\"version\": 1,,"));
  try {
    load_scene(path);
    ADD_FAILURE() << "accepted a broken file";
  } catch (const troupe::base::ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(std::string(e.what()).rfind(path + ":3: invalid JSON", 0), 0u) << e.what();
  }
  try {
    load_scene(dir.file("absent.json"));
    ADD_FAILURE() << "loaded a missing file";
  } catch (const troupe::base::ParseError& e) {
    EXPECT_EQ(e.file(), dir.file("absent.json"));
  }
}

// ------------------------------------------------------------ speed

// The size of the thesis's largest benchmark scene (table 4.2: 600
// characters, 230k path points). Prints the times; asserts only the round trip.
TEST(SceneJsonSpeed, SaveAndLoad600CharactersOf384Points) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-50, 50);
  Scene s;
  s.fps = 30;
  s.source = "generated";
  for (int n = 0; n < 600; ++n) {
    Character c;
    c.id = n + 1;
    c.start_frame = n % 50;
    c.clip = "mocap/bandai1/dataset-1_walk_normal_001.bvh";
    Vec2 p{u(rng), u(rng)};
    for (int k = 0; k < 384; ++k) {
      p.x += 0.04 + u(rng) * 1e-4;
      p.y += u(rng) * 1e-3;
      c.path.push_back(p);
      c.time.push_back((c.start_frame + k) / 30.0);
    }
    s.characters.push_back(std::move(c));
  }
  for (int n = 0; n + 1 < 600; n += 2) {
    s.spatial.push_back({n, 100, n + 1, 100, u(rng), u(rng), u(rng), u(rng)});
    s.temporal.push_back({n, 100, n + 1, 100, 0});
  }
  ASSERT_EQ(s.path_points(), 230400);
  test::ScratchDir dir("scene");
  const std::string path = dir.file("big.json");
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  save_scene(s, path);
  const auto t1 = clock::now();
  const Scene back = load_scene(path);
  const auto t2 = clock::now();
  const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::cout << "scene of 600 characters x 384 points (230400 points), " << mb << " MB: save " << ms(t1 - t0)
            << " ms, load " << ms(t2 - t1) << " ms\n";
  RecordProperty("save_ms", std::to_string(ms(t1 - t0)));
  RecordProperty("load_ms", std::to_string(ms(t2 - t1)));
  expect_identical(back, s);
}

}  // namespace
}  // namespace troupe::crowd

namespace troupe::crowd {

TEST(SceneCages, CagesAndTrackOrderRoundTripAndValidate) {
  Scene s = small_scene();
  s.cages.push_back({CageDomain::space, {{-1, -1}, {3, -1}, {3, 2}, {-1, 2}}});
  s.cages.push_back({CageDomain::time, {{0.05, -0.5}, {0.65, -0.5}, {0.65, 1.5}, {0.05, 1.5}}});
  s.track_order = {1, 0};
  EXPECT_EQ(s.track_row(0), 1);
  EXPECT_EQ(s.track_row(1), 0);
  expect_identical(scene_from_json(scene_to_json(s), "mem.json"), s);

  Scene bad = s;
  bad.track_order = {1, 1};
  EXPECT_NE(validate_message(bad).find("track_order[1] = 1 is listed twice"), std::string::npos)
      << validate_message(bad);
  bad.track_order = {0};
  EXPECT_NE(validate_message(bad).find("track_order lists 1 tracks for 2 characters"), std::string::npos);
  bad = s;
  bad.cages[0].boundary = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_NE(validate_message(bad).find("cage 0: the boundary encloses no area"), std::string::npos);
  bad.cages[0].boundary = {{0, 0}, {1, 1}};
  EXPECT_EQ(validate_where(bad), "cages[0].boundary");
  const std::string text = scene_to_json(s);
  std::string wrong = text;
  wrong.replace(wrong.find("\"time\", \"boundary\""), 6, "\"tyme\"");
  try {
    scene_from_json(wrong, "w.json");
    ADD_FAILURE();
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected \"space\" or \"time\""), std::string::npos) << e.what();
  }
}

TEST(SceneInteractions, ExactInteractionHasZeroResidualAndStandingStillHasNone) {
  Scene s = small_scene();
  SpatialInteraction it;
  ASSERT_TRUE(exact_spatial_interaction(s, 0, 1, 1, 1, it));
  EXPECT_LT(spatial_residual(s, it), 1e-12);
  s.characters[1].path[1] = {1.3, 1.2};
  EXPECT_GT(spatial_residual(s, it), 0.2);
  s.characters[0].path = {{0, 0}, {0, 0}, {0, 0}};
  EXPECT_FALSE(exact_spatial_interaction(s, 0, 1, 1, 1, it));
}

// Regions (the Racing Track's low ceiling) read back exactly, are written
// only when a scene has some, and are checked.
TEST(SceneJson, RegionsRoundTripAndBadOnesAreRefused) {
  Scene s = small_scene();
  const std::string before = scene_to_json(s);
  EXPECT_EQ(before.find("regions"), std::string::npos);
  s.regions.push_back({{{0, 0}, {2, 0}, {2, 1.5}}, 0.3, 2.0, "walk"});
  s.regions.push_back({{{5, 5}, {6, 5}, {6, 6}, {5, 6}}, 1.0, 0.0, ""});
  validate(s);
  const std::string text = scene_to_json(s);
  EXPECT_NE(text.find("\"speed_factor\": 0.3, \"ramp\": 2, \"gait\": \"walk\""), std::string::npos) << text;
  expect_identical(scene_from_json(text, "regions.json"), s);
  Scene bad = s;
  bad.regions[0].speed_factor = 0;
  try {
    validate(bad);
    ADD_FAILURE() << "a speed factor of 0 was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("region 0: speed_factor = 0"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), "regions[0].speed_factor");
  }
  bad = s;
  bad.regions[1].polygon.resize(2);
  EXPECT_THROW(validate(bad), SceneError);
}

}  // namespace troupe::crowd
