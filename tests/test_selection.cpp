// Lasso selection and cages made from it (selection.h): which path points a
// lasso selects in space and in the time-track plane, self-intersecting
// lassos (even-odd rule), bad lassos, and cages around awkward selections
// (one point, a straight line, repeated points).
#include "crowd/selection.h"
#include "test_support_crowd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/polygon.h"
#include "test_support.h"

namespace troupe::crowd {
namespace {

using troupe::test::box;
using troupe::test::error_of;
using troupe::test::walker;

// Four walkers along y = 0, 1, 2, 3, each at x = 0, 1, …, 10.
Scene rows_scene() {
  Scene s;
  for (int r = 0; r < 4; ++r) s.characters.push_back(walker(r + 1, {0, double(r)}, {1, 0}, 11));
  validate(s);
  return s;
}

TEST(Selection, BoxSelectsExactlyThePointsInside) {
  const Scene s = rows_scene();
  const auto sel = select_points(s, box(2.5, 0.5, 7.5, 2.5), CageDomain::space);
  ASSERT_EQ(sel.size(), 10u);  // characters 1 and 2, points 3..7
  for (const PointRef& p : sel) {
    EXPECT_TRUE(p.character == 1 || p.character == 2);
    EXPECT_GE(p.index, 3);
    EXPECT_LE(p.index, 7);
  }
  // By character, then index.
  EXPECT_EQ(sel.front(), (PointRef{1, 3}));
  EXPECT_EQ(sel.back(), (PointRef{2, 7}));
}

TEST(Selection, PointsOnTheLassoCountAsInside) {
  const Scene s = rows_scene();
  // Edges through x = 3 and x = 5 and along y = 1: points (3..5, 1) lie on it.
  const auto sel = select_points(s, box(3, 1, 5, 1.5), CageDomain::space);
  ASSERT_EQ(sel.size(), 3u);
  EXPECT_EQ(sel[0], (PointRef{1, 3}));
  EXPECT_EQ(sel[2], (PointRef{1, 5}));
}

TEST(Selection, ClosingVertexAndRepeatsAreDropped) {
  const Scene s = rows_scene();
  std::vector<Vec2> lasso = box(2.5, 0.5, 7.5, 2.5);
  lasso.insert(lasso.begin() + 1, lasso[1]);  // a repeated vertex
  lasso.push_back(lasso.front());             // closed explicitly
  EXPECT_EQ(clean_lasso(lasso).size(), 4u);
  EXPECT_EQ(select_points(s, lasso, CageDomain::space).size(), 10u);
}

TEST(Selection, SelfIntersectingLassoUsesTheEvenOddRule) {
  Scene s;
  s.characters.push_back(walker(1, {1, 1}, {2, 0}, 2));      // (1,1) in the left lobe, (3,1) in the right
  s.characters.push_back(walker(2, {2, 0.2}, {0, 1.6}, 2));  // (2,0.2), (2,1.8): between the lobes
  validate(s);
  // A bow tie: its edges cross at (2, 1).
  const std::vector<Vec2> bowtie{{0, 0}, {4, 2}, {4, 0}, {0, 2}};
  EXPECT_FALSE(first_self_intersection(bowtie).none());
  const auto sel = select_points(s, bowtie, CageDomain::space);
  ASSERT_EQ(sel.size(), 2u);
  EXPECT_EQ(sel[0], (PointRef{0, 0}));
  EXPECT_EQ(sel[1], (PointRef{0, 1}));

  // A pentagram winds twice around its centre: even-odd leaves the centre
  // out and keeps the tips.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) {
    const double a = M_PI / 2 + 2 * M_PI * (2 * k % 5) / 5;
    star.push_back({10 * std::cos(a), 10 * std::sin(a)});
  }
  Scene t;
  t.characters.push_back(walker(1, {0, 0}, {0, 0.5}, 2));    // centre region
  t.characters.push_back(walker(2, {0, 8.5}, {0, 0.5}, 2));  // the top tip
  validate(t);
  const auto in_star = select_points(t, star, CageDomain::space);
  ASSERT_EQ(in_star.size(), 2u);
  EXPECT_EQ(in_star[0].character, 1);
  EXPECT_EQ(in_star[1].character, 1);
}

TEST(Selection, BadLassosAreRefused) {
  const Scene s = rows_scene();
  EXPECT_EQ(error_of([&] { select_points(s, box(20, 20, 30, 30), CageDomain::space); }),
            "the lasso encloses no path point");
  std::vector<Vec2> nan_lasso = box(0, 0, 5, 5);
  nan_lasso[2].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { select_points(s, nan_lasso, CageDomain::space); }), "lasso: vertex 2 is not finite");
  std::vector<Vec2> inf_lasso = box(0, 0, 5, 5);
  inf_lasso[0].x = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of([&] { select_points(s, inf_lasso, CageDomain::space); }), "lasso: vertex 0 is not finite");
  EXPECT_EQ(error_of([&] {
              select_points(s, {{0, 0}, {1, 1}, {0, 0}}, CageDomain::space);
            }),
            "lasso: needs at least 3 distinct vertices, got 2");
  EXPECT_EQ(error_of([&] { select_points(s, {}, CageDomain::space); }),
            "lasso: needs at least 3 distinct vertices, got 0");
  EXPECT_EQ(error_of([&] {
              select_points(s, {{0, 0}, {1, 1}, {3, 3}, {2, 2}}, CageDomain::space);
            }),
            "lasso: its vertices are collinear, it encloses no area");
  EXPECT_EQ(error_of([&] { make_cage(s, box(20, 20, 30, 30), CageDomain::space, {}); }),
            "the lasso encloses no path point");
}

TEST(Selection, TimePlaneRowsFollowTheTrackOrder) {
  Scene s = rows_scene();
  s.track_order = {2, 0, 3, 1};  // character 2 is row 0, character 1 row 3
  validate(s);
  // Row 0 between 0.1 s and 0.2 s: frames 3..6 of character 2.
  const auto sel = select_points(s, box(0.1, -0.5, 0.2, 0.5), CageDomain::time);
  ASSERT_EQ(sel.size(), 4u);  // 0.1 s and 0.2 s are frames 3 and 6 exactly: on the lasso
  for (const PointRef& p : sel) EXPECT_EQ(p.character, 2);
  EXPECT_EQ(sel[0].index, 3);
  EXPECT_EQ(sel[3].index, 6);
  const auto pos = plane_positions(s, sel, CageDomain::time);
  EXPECT_DOUBLE_EQ(pos[0].x, 0.1);
  EXPECT_DOUBLE_EQ(pos[0].y, 0.0);
  // Rows 2..3 (characters 3 and 1), every frame.
  EXPECT_EQ(select_points(s, box(-1, 1.5, 1, 3.5), CageDomain::time).size(), 22u);
  EXPECT_EQ(error_of([&] { select_points(s, box(-1, 4.5, 1, 5.5), CageDomain::time); }),
            "the lasso encloses no path point (time-track plane)");
}

// The cage is simple, counter-clockwise, encloses every selected point with
// margin/2 clearance, and can be triangulated and bound.
void expect_good_cage(const Scene& s, const CageShape& cage, const std::vector<PointRef>& sel, double margin) {
  ASSERT_GE(cage.boundary.size(), 3u);
  EXPECT_TRUE(first_self_intersection(cage.boundary).none());
  EXPECT_GT(signed_area2(cage.boundary), 0);
  for (const Vec2& p : plane_positions(s, sel, cage.domain)) {
    EXPECT_TRUE(point_in_polygon(cage.boundary, p));
    EXPECT_GE(distance_to_boundary(cage.boundary, p), 0.5 * margin - 1e-9);
  }
  const CageMesh mesh = triangulate_cage(cage.boundary);
  EXPECT_EQ(mesh.boundary_count, static_cast<int>(cage.boundary.size()));
  const CageBinding b = bind_cage(s, cage, {0});
  for (const PointRef& p : sel) EXPECT_GE(b.row(p), 0);
}

TEST(Selection, CageAroundOneStraightPath) {
  const Scene s = rows_scene();
  const HullOptions hull{0.4, 40};
  const auto sel = select_points(s, box(-0.5, -0.5, 10.5, 0.5), CageDomain::space);
  ASSERT_EQ(sel.size(), 11u);  // collinear points
  const CageShape cage = make_cage(s, box(-0.5, -0.5, 10.5, 0.5), CageDomain::space, hull);
  EXPECT_EQ(cage.domain, CageDomain::space);
  expect_good_cage(s, cage, sel, hull.margin);
  // Narrow enough not to reach the next path (1 m away).
  for (const Vec2& v : cage.boundary) EXPECT_LT(std::abs(v.y), 1.0);
}

TEST(Selection, CageAroundOnePointAndRepeatedPoints) {
  const Scene s = rows_scene();
  const HullOptions hull{0.3, 40};
  const auto one = select_points(s, box(4.5, 1.5, 5.5, 2.5), CageDomain::space);
  ASSERT_EQ(one.size(), 1u);
  expect_good_cage(s, cage_around(s, one, CageDomain::space, hull), one, hull.margin);

  // A character standing still: every path point the same.
  Scene still = s;
  still.characters.push_back(walker(9, {5, 5}, {0, 0}, 20));
  validate(still);
  const auto same = select_points(still, box(4, 4, 6, 6), CageDomain::space);
  ASSERT_EQ(same.size(), 20u);
  expect_good_cage(still, cage_around(still, same, CageDomain::space, hull), same, hull.margin);
}

TEST(Selection, TimeCageAroundPartOfTwoTracks) {
  const Scene s = rows_scene();
  const HullOptions hull{0.1, 40};
  const auto sel = select_points(s, box(0.05, 0.5, 0.2, 2.5), CageDomain::time);
  ASSERT_EQ(sel.size(), 10u);  // rows 1 and 2, frames 2..6
  const CageShape cage = cage_around(s, sel, CageDomain::time, hull);
  EXPECT_EQ(cage.domain, CageDomain::time);
  expect_good_cage(s, cage, sel, hull.margin);
  EXPECT_EQ(error_of([&] { cage_around(s, {}, CageDomain::time, hull); }), "cage: no path point to enclose");
  EXPECT_EQ(error_of([&] {
              cage_around(s, sel, CageDomain::time, {-1, 40});
            }),
            "concave hull: margin must be positive and finite, got -1.000000");
}

}  // namespace
}  // namespace troupe::crowd
