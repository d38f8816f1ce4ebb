// The Laplacian curve editing baseline (crowd/laplacian_editor.h): no drag
// leaves the scene as it is, a straight path bends smoothly and keeps its
// segment lengths, a common translation of every handle is rigid,
// interactions hold after a drag, bad handles and targets are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/laplacian_editor.h"
#include "crowd/scene.h"

namespace troupe::crowd {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec2 sub(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 add(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// A character of n points at 30 fps whose path point i is at(i), metres.
Character character(long id, int n, const std::function<Vec2(int)>& at) {
  Character c;
  c.id = id;
  for (int i = 0; i < n; ++i) {
    c.path.push_back(at(i));
    c.time.push_back(i / 30.0);
  }
  return c;
}

// Eq. 4.1 both ways between point i of a and point j of b, holding exactly in `s`.
SpatialInteraction exact_interaction(const Scene& s, int a, int i, int b, int j) {
  SpatialInteraction it;
  EXPECT_TRUE(exact_spatial_interaction(s, a, i, b, j, it));
  return it;
}

double residual(const Scene& s, const SpatialInteraction& it) { return spatial_residual(s, it); }

// Two characters of n points walking side by side 0.6 m apart along a
// gentle curve, 1.3 m/s, with interactions every `every` frames.
Scene side_by_side(int n, int every) {
  Scene s;
  s.source = "side by side";
  const auto walker = [](double offset) {
    return [offset](int i) {
      const double x = 1.3 * i / 30.0;
      const double y = 0.4 * std::sin(0.25 * x);
      const double dy = 0.1 * std::cos(0.25 * x);  // dy/dx
      const double len = std::hypot(1.0, dy);
      return Vec2{x - offset * dy / len, y + offset / len};
    };
  };
  s.characters.push_back(character(1, n, walker(0)));
  s.characters.push_back(character(2, n, walker(0.6)));
  for (int i = 0; i < n; i += every) s.spatial.push_back(exact_interaction(s, 0, i, 1, i));
  return s;
}

double max_point_distance(const Scene& a, const Scene& b) {
  double m = 0;
  for (std::size_t c = 0; c < a.characters.size(); ++c)
    for (std::size_t k = 0; k < a.characters[c].path.size(); ++k)
      m = std::max(m, dist(a.characters[c].path[k], b.characters[c].path[k]));
  return m;
}

Vec2 point(const Scene& s, PointRef p) {
  return s.characters[static_cast<std::size_t>(p.character)].path[static_cast<std::size_t>(p.index)];
}

// Handles on these points, each with its target where the point is.
std::vector<LaplacianHandle> handles_at(const Scene& s, const std::vector<PointRef>& points) {
  std::vector<LaplacianHandle> h;
  for (const PointRef p : points) h.push_back({p, point(s, p)});
  return h;
}

// Expects `f` to throw base::Error whose message contains `part`.
template <typename F>
void expect_error(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing \"" << part << "\"";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(LaplacianEditor, NoDragLeavesThePathsUnchanged) {
  Scene s = side_by_side(240, 10);
  // A third character on its own, zigzagging, with one handle.
  s.characters.push_back(character(3, 90, [](int i) { return Vec2{0.05 * i, 3 + 0.1 * (i % 2)}; }));
  const std::vector<LaplacianHandle> handles = handles_at(s, {{0, 0}, {1, 239}, {0, 120}, {2, 45}});
  LaplacianEditor editor;
  const LaplacianSetup setup = editor.begin_drag(s, handles);
  EXPECT_EQ(setup.unknowns, 2 * (240 + 240 + 90));
  EXPECT_EQ(setup.groups, 2);
  EXPECT_EQ(setup.gauge_handles, 89);  // the lone character's other points follow its one handle
  Scene out = s;
  const LaplacianDragResult r =
      editor.drag({point(s, {0, 0}), point(s, {1, 239}), point(s, {0, 120}), point(s, {2, 45})}, out);
  EXPECT_LE(max_point_distance(s, out), 1e-9);
  EXPECT_LE(r.max_handle_error_m, 1e-9);
  EXPECT_LE(r.max_interaction_residual_m, 1e-9);
  EXPECT_LE(r.max_edge_length_change, 1e-9);
}

// A straight path of 100 points (0.05 m apart) with its first two points
// pinned and its end dragged to where a 60° arc of the same length ends.
TEST(LaplacianEditor, StraightPathBendsSmoothlyAndKeepsItsLength) {
  Scene s;
  s.characters.push_back(character(1, 100, [](int i) { return Vec2{0.05 * i, 0}; }));
  const double length = 0.05 * 99, theta = kPi / 3, radius = length / theta;
  const Vec2 target{radius * std::sin(theta), radius * (1 - std::cos(theta))};
  LaplacianEditor editor;
  editor.begin_drag(s, handles_at(s, {{0, 0}, {0, 1}, {0, 99}}));
  Scene out = s;
  const LaplacianDragResult r = editor.drag({point(s, {0, 0}), point(s, {0, 1}), target}, out);
  const std::vector<Vec2>& p = out.characters[0].path;
  const std::vector<Vec2>& p0 = s.characters[0].path;
  EXPECT_LE(dist(p[99], target), 0.01);
  EXPECT_LE(r.max_edge_length_change, 0.03);
  double prev = 0;
  for (std::size_t i = 2; i < p.size(); ++i) {
    const double d = dist(p[i], p0[i]);
    EXPECT_GT(d, 1e-4) << "point " << i << " did not move";
    EXPECT_GE(d, prev - 1e-12) << "displacement not monotone at point " << i;
    prev = d;
  }
  // Smooth: every edge turns left, by no more than three times the mean turn.
  const double mean_turn = theta / 98;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec2 e0 = sub(p[i], p[i - 1]), e1 = sub(p[i + 1], p[i]);
    const double turn = std::atan2(e0.x * e1.y - e0.y * e1.x, dot(e0, e1));
    EXPECT_GE(turn, -1e-9) << "at point " << i;
    EXPECT_LE(turn, 3 * mean_turn) << "at point " << i;
  }
}

TEST(LaplacianEditor, TranslatingEveryHandleTranslatesRigidly) {
  Scene s = side_by_side(150, 10);
  s.characters.push_back(character(3, 60, [](int i) { return Vec2{2 + 0.04 * i, -2 + 0.002 * i * i}; }));
  const std::vector<LaplacianHandle> handles = handles_at(s, {{0, 10}, {0, 140}, {1, 75}, {2, 30}});
  const Vec2 v{1.7, -0.4};
  std::vector<Vec2> targets;
  for (const LaplacianHandle& h : handles) targets.push_back(add(point(s, h.point), v));
  LaplacianEditor editor;
  editor.begin_drag(s, handles);
  Scene out = s;
  const LaplacianDragResult r = editor.drag(targets, out);
  double worst = 0;
  for (std::size_t c = 0; c < s.characters.size(); ++c)
    for (std::size_t k = 0; k < s.characters[c].path.size(); ++k)
      worst = std::max(worst, dist(out.characters[c].path[k], add(s.characters[c].path[k], v)));
  EXPECT_LE(worst, 1e-7);
  EXPECT_LE(r.max_interaction_residual_m, 1e-7);
  EXPECT_LE(r.max_edge_length_change, 1e-7);
}

// Two characters of 8 s walking side by side, interactions every 10 frames;
// both start points pinned, both end points dragged 1.5 m sideways and
// 0.5 m back. (Their segment lengths must change here: on a bend the outer
// walker covers more ground than the inner one in the same frames.)
TEST(LaplacianEditor, InteractionsHoldWithinOneCentimetreAfterADrag) {
  const Scene s = side_by_side(240, 10);
  ASSERT_EQ(s.spatial.size(), 24u);
  LaplacianEditor editor;
  editor.begin_drag(s, handles_at(s, {{0, 0}, {1, 0}, {0, 239}, {1, 239}}));
  const Vec2 v{-0.5, 1.5};
  Scene out = s;
  const LaplacianDragResult r =
      editor.drag({point(s, {0, 0}), point(s, {1, 0}), add(point(s, {0, 239}), v), add(point(s, {1, 239}), v)}, out);
  EXPECT_LE(r.max_interaction_residual_m, 0.01);
  double worst = 0;
  for (const SpatialInteraction& it : s.spatial) worst = std::max(worst, residual(out, it));
  EXPECT_LE(worst, 0.01);
  EXPECT_NEAR(worst, r.max_interaction_residual_m, 1e-12);
  EXPECT_LE(dist(point(out, {0, 239}), add(point(s, {0, 239}), v)), 0.05);
  EXPECT_LE(dist(point(out, {1, 239}), add(point(s, {1, 239}), v)), 0.05);
  EXPECT_LE(dist(point(out, {0, 0}), point(s, {0, 0})), 0.01);
  EXPECT_GT(dist(point(out, {0, 120}), point(s, {0, 120})), 0.3);  // the middle moved along
  // Nothing but the paths changed.
  Scene paths_back = out;
  for (std::size_t c = 0; c < s.characters.size(); ++c) paths_back.characters[c].path = s.characters[c].path;
  EXPECT_EQ(paths_back, s);
}

TEST(LaplacianEditor, ACharacterWithoutHandlesOrInteractionsStaysExactlyWhereItIs) {
  Scene s = side_by_side(120, 10);
  s.characters.push_back(character(3, 80, [](int i) { return Vec2{0.03 * i, 5 + 0.5 * std::sin(0.1 * i)}; }));
  LaplacianEditor editor;
  const LaplacianSetup setup = editor.begin_drag(s, handles_at(s, {{0, 0}, {1, 119}}));
  EXPECT_EQ(setup.gauge_handles, 80);
  Scene out = s;
  editor.drag({point(s, {0, 0}), add(point(s, {1, 119}), Vec2{0.3, 0.8})}, out);
  for (std::size_t k = 0; k < s.characters[2].path.size(); ++k)
    EXPECT_LE(dist(out.characters[2].path[k], s.characters[2].path[k]), 1e-9) << "point " << k;
  EXPECT_GT(dist(point(out, {1, 119}), point(s, {1, 119})), 0.5);
}

// A character standing still (every path point the same) has no local
// frames; it stays put without a handle and follows its one handle.
TEST(LaplacianEditor, StandingCharactersStayOrFollowTheirHandle) {
  Scene s = side_by_side(60, 10);
  s.characters.push_back(character(3, 40, [](int) { return Vec2{4, -1}; }));
  s.characters.push_back(character(4, 40, [](int) { return Vec2{-2, 3}; }));
  LaplacianEditor editor;
  editor.begin_drag(s, handles_at(s, {{0, 0}, {0, 59}, {3, 12}}));
  Scene out = s;
  const LaplacianDragResult r =
      editor.drag({point(s, {0, 0}), add(point(s, {0, 59}), Vec2{0, 0.5}), Vec2{-1.5, 3.25}}, out);
  EXPECT_LE(r.max_handle_error_m, 1e-3);
  for (std::size_t k = 0; k < 40; ++k) {
    EXPECT_LE(dist(out.characters[2].path[k], Vec2{4, -1}), 1e-9) << "point " << k;
    EXPECT_LE(dist(out.characters[3].path[k], Vec2{-1.5, 3.25}), 1e-9) << "point " << k;
  }
}

// What real pedestrians do: two walking together for 80 s, stopping every
// 8 s (speed 1.2·sin²(πt/8) m/s plus 0.1 mm/s), so their local frames shrink
// to micrometres and eq. 4.1's offsets grow to 10⁵ tangents; the drag must
// still be solvable and exact when nothing moves.
TEST(LaplacianEditor, StopAndGoWalkersStaySolvable) {
  const int n = 2400;
  std::vector<double> along(n, 0.0);
  for (int i = 1; i < n; ++i) {
    const double t = i / 30.0;
    along[static_cast<std::size_t>(i)] =
        along[static_cast<std::size_t>(i - 1)] + (1.2 * std::pow(std::sin(kPi * t / 8), 2) + 1e-4) / 30.0;
  }
  const auto walker = [&](double offset) {
    return [&along, offset](int i) {
      const double x = along[static_cast<std::size_t>(i)];
      return Vec2{x + 0.2 * offset * std::cos(0.1 * x), offset + 2 * std::sin(0.1 * x)};
    };
  };
  Scene s;
  s.characters.push_back(character(1, n, walker(0)));
  s.characters.push_back(character(2, n, walker(0.7)));
  double max_offset = 0;
  for (int i = 0; i < n; i += 30) {
    s.spatial.push_back(exact_interaction(s, 0, i, 1, i));
    max_offset = std::max({max_offset, std::hypot(s.spatial.back().cx, s.spatial.back().cy),
                           std::hypot(s.spatial.back().dx, s.spatial.back().dy)});
  }
  ASSERT_GT(max_offset, 1e4);
  LaplacianEditor editor;
  editor.begin_drag(s, handles_at(s, {{0, 0}, {1, 0}, {0, n - 1}}));
  Scene out = s;
  const Vec2 start0 = point(s, {0, 0}), start1 = point(s, {1, 0}), end = point(s, {0, n - 1});
  LaplacianDragResult r = editor.drag({start0, start1, end}, out);
  EXPECT_LE(max_point_distance(s, out), 1e-9);
  r = editor.drag({start0, start1, add(end, Vec2{-1, 2})}, out);
  EXPECT_LE(r.max_handle_error_m, 0.01);
  EXPECT_GT(dist(point(out, {1, n - 1}), point(s, {1, n - 1})), 1.0);  // the partner came along
  for (const Character& c : out.characters)
    for (const Vec2& p : c.path) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

TEST(LaplacianEditor, UpdatesDependOnlyOnTheTargets) {
  const Scene s = side_by_side(200, 10);
  LaplacianEditor editor;
  editor.begin_drag(s, handles_at(s, {{0, 0}, {0, 199}}));
  Scene first = s, second = s, again = s;
  const Vec2 p = point(s, {0, 0}), q = point(s, {0, 199});
  editor.drag({p, add(q, Vec2{0.2, 1.0})}, first);
  editor.drag({p, add(q, Vec2{-1.0, -0.5})}, second);
  editor.drag({p, add(q, Vec2{0.2, 1.0})}, again);
  EXPECT_EQ(first, again);
  EXPECT_NE(first, second);
}

TEST(LaplacianEditor, BadHandlesAndTargetsAreRefusedAndTheSceneIsLeftAlone) {
  const Scene s = side_by_side(50, 10);
  LaplacianEditor editor;
  Scene out = s;
  expect_error([&] { editor.drag({}, out); }, "no drag begun");
  EXPECT_FALSE(editor.dragging());
  expect_error([&] { editor.begin_drag(s, {{{2, 0}, {}}}); }, "handle 0 (character 2 point 0): names no character");
  expect_error([&] { editor.begin_drag(s, {{{-1, 0}, {}}}); }, "names no character");
  expect_error(
      [&] {
        editor.begin_drag(s, {{{0, 0}, {}}, {{1, 50}, {}}});
      },
      "handle 1 (character 1 point 50): is not a path point (the character has 50 points)");
  expect_error([&] { editor.begin_drag(s, {{{1, -3}, {}}}); }, "is not a path point");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_error(
      [&] {
        editor.begin_drag(s, {{{0, 0}, {}}, {{1, 7}, {2, nan}}});
      },
      "handle 1 (character 1 point 7): the target is not finite");
  expect_error(
      [&] {
        editor.begin_drag(s, handles_at(s, {{0, 3}, {1, 4}, {1, 4}}));
      },
      "handle 2 (character 1 point 4): the same point is already handle 1");
  Scene bad = s;
  bad.characters[1].path[7].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(editor.begin_drag(bad, {{{0, 0}, {}}}), SceneError);
  EXPECT_FALSE(editor.dragging());

  editor.begin_drag(s, handles_at(s, {{0, 0}, {0, 49}, {1, 49}}));
  expect_error([&] { editor.drag({{nan, 0}, {1, 1}, {2, 2}}, out); }, "target 0 is not finite");
  expect_error([&] { editor.drag({{0, 0}, {1, 1}, {2, inf}}, out); }, "target 2 is not finite");
  expect_error([&] { editor.drag({{0, 0}, {1, 1}}, out); }, "drag: 2 targets for 3 handles");
  expect_error([&] { editor.drag({{0, 0}, {1e305, 0}, {1, 1}}, out); }, "the solution is not finite");
  Scene wrong = s;
  wrong.characters[1].path.pop_back();
  wrong.characters[1].time.pop_back();
  expect_error(
      [&] {
        editor.drag({{0, 0}, {1, 1}, {2, 2}}, wrong);
      },
      "character 1 of the output scene has 49 path points");
  EXPECT_EQ(out, s);

  // A refused begin_drag keeps the drag that was going on.
  expect_error([&] { editor.begin_drag(s, {{{0, 99}, {}}}); }, "is not a path point");
  ASSERT_TRUE(editor.dragging());
  EXPECT_EQ(editor.setup().unknowns, 200);
  const LaplacianDragResult r = editor.drag({point(s, {0, 0}), point(s, {0, 49}), point(s, {1, 49})}, out);
  EXPECT_LE(max_point_distance(s, out), 1e-9);
  EXPECT_LE(r.max_handle_error_m, 1e-9);
}

}  // namespace
}  // namespace troupe::crowd
