// Cage operations (cage_ops.h) on hand-built scenes: polygon split, cut
// (each enclosed point in exactly one side, seam points included), merge,
// append, crop and delete, and their errors (the scene then unchanged).
#include "crowd/cage_ops.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "crowd/cage_binding.h"
#include "crowd/polygon.h"
#include "crowd/selection.h"
#include "test_support.h"
#include "test_support_crowd.h"

namespace troupe::crowd {
namespace {

using troupe::test::box;
using troupe::test::error_of;
using troupe::test::walker;

// Walkers along y = 0..4 at x = 0, 0.5, …, 10 (group A), and along y = 0..4
// at x = 30 … 40 (group B, far to the right).
Scene two_groups() {
  Scene s;
  for (int r = 0; r < 5; ++r) s.characters.push_back(walker(r + 1, {0, double(r)}, {0.5, 0}, 21));
  for (int r = 0; r < 5; ++r) s.characters.push_back(walker(r + 11, {30, double(r)}, {0.5, 0}, 21));
  validate(s);
  return s;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void expect_simple_ccw(const std::vector<Vec2>& poly) {
  ASSERT_GE(poly.size(), 3u);
  EXPECT_TRUE(first_self_intersection(poly).none());
  EXPECT_GT(signed_area2(poly), 0);
}

std::vector<PointRef> enclosed_by(const Scene& s, int k) { return bind_cage(s, s.cages[k], {0}).points; }

TEST(SplitPolygon, StraightCutHalvesASquare) {
  const std::vector<Vec2> sq = box(0, 0, 4, 4);
  const auto side = split_polygon(sq, {{1, -1}, {1, 5}});  // upward at x = 1: left is x < 1
  expect_simple_ccw(side[0]);
  expect_simple_ccw(side[1]);
  EXPECT_NEAR(signed_area2(side[0]), 2 * 4.0, 1e-12);
  EXPECT_NEAR(signed_area2(side[1]), 2 * 12.0, 1e-12);
  EXPECT_TRUE(point_in_polygon(side[0], {0.5, 2}));
  EXPECT_TRUE(point_in_polygon(side[1], {3, 2}));
  // The seam: the same two vertices in both, (1,0) and (1,4).
  EXPECT_EQ(side[0][0], (Vec2{1, 0}));
  EXPECT_EQ(side[1][0], (Vec2{1, 4}));
  EXPECT_NE(std::find(side[1].begin(), side[1].end(), Vec2{1, 0}), side[1].end());
  EXPECT_NE(std::find(side[0].begin(), side[0].end(), Vec2{1, 4}), side[0].end());
  // A clockwise input gives the same sides.
  std::vector<Vec2> cw(sq.rbegin(), sq.rend());
  const auto side_cw = split_polygon(cw, {{1, -1}, {1, 5}});
  EXPECT_NEAR(signed_area2(side_cw[0]), 8, 1e-12);
}

TEST(SplitPolygon, DiagonalThroughTwoVertices) {
  const auto side = split_polygon(box(0, 0, 4, 4), {{-1, -1}, {5, 5}});
  ASSERT_EQ(side[0].size(), 3u);
  ASSERT_EQ(side[1].size(), 3u);
  expect_simple_ccw(side[0]);
  expect_simple_ccw(side[1]);
  EXPECT_NEAR(signed_area2(side[0]), 16, 1e-12);
  EXPECT_NEAR(signed_area2(side[1]), 16, 1e-12);
  EXPECT_EQ(side[0][0], (Vec2{0, 0}));  // the crossings snap onto the corners
  EXPECT_EQ(side[1][0], (Vec2{4, 4}));
}

TEST(SplitPolygon, PolylineWithBendsAndDanglingEnds) {
  // Enters through the bottom, bends twice inside, leaves through the
  // bottom again, then wanders outside: the seam is the inside part.
  const auto side = split_polygon(box(0, 0, 4, 4), {{1, -1}, {1, 3}, {3, 3}, {3, -1}, {6, -2}});
  expect_simple_ccw(side[0]);
  expect_simple_ccw(side[1]);
  ASSERT_EQ(side[1].size(), 4u);  // the pocket (1,0) (1,3) (3,3) (3,0) …
  EXPECT_NEAR(signed_area2(side[1]), 2 * 6.0, 1e-12);
  EXPECT_NEAR(signed_area2(side[0]), 2 * 10.0, 1e-12);
  // Starting inside and leaving once is a cut that ends inside: no seam.
  EXPECT_EQ(error_of([&] {
              split_polygon(box(0, 0, 4, 4), {{2, 2}, {2, 6}});
            }),
            "cut: the polyline does not cross the cage (it meets its boundary 1 time)");
}

TEST(SplitPolygon, Errors) {
  const std::vector<Vec2> sq = box(0, 0, 4, 4);
  EXPECT_EQ(error_of([&] {
              split_polygon(sq, {{5, -1}, {5, 5}});
            }),
            "cut: the polyline does not cross the cage (it meets its boundary 0 times)");
  EXPECT_EQ(error_of([&] { split_polygon(sq, {{5, 5}}); }), "cut: the polyline needs at least 2 vertices, got 1");
  EXPECT_EQ(error_of([&] {
              split_polygon(sq, {{1, -1}, {1, std::numeric_limits<double>::quiet_NaN()}});
            }),
            "cut: polyline vertex 1 is not finite");
  // Running along an edge is no cut either.
  EXPECT_EQ(error_of([&] {
              split_polygon(sq, {{-1, 0}, {5, 0}});
            }),
            "cut: the polyline does not cross the cage (it meets its boundary 2 times)");
  // Touching a corner from outside is no cut.
  EXPECT_EQ(error_of([&] {
              split_polygon(sq, {{-1, 1}, {1, -1}});
            }),
            "cut: the polyline does not cross the cage (it meets its boundary 1 time)");
  // Through a U: in and out twice.
  const std::vector<Vec2> u{{0, 0}, {6, 0}, {6, 4}, {4, 4}, {4, 1}, {2, 1}, {2, 4}, {0, 4}};
  EXPECT_EQ(error_of([&] {
              split_polygon(u, {{-1, 3}, {7, 3}});
            }),
            "cut: the polyline crosses the cage 2 times; it must enter and leave it once");
  // Crossing itself inside: a side is not simple.
  EXPECT_TRUE(contains(error_of([&] {
                         split_polygon(sq, {{1, -1}, {3, 3}, {3, 1}, {1, 3}, {1, 5}});
                       }),
                       "is not a simple polygon"));
}

TEST(CutCage, SidesPartitionTheEnclosedPointsIncludingTheSeam) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 11, 5), CageDomain::space, {0.5, 40}));
  s.cages.push_back(make_cage(s, box(29, -1, 41, 5), CageDomain::space, {0.5, 40}));
  const std::vector<PointRef> before = enclosed_by(s, 0);
  ASSERT_EQ(before.size(), 5u * 21u);
  // Vertical cut at x = 5 through a column of path points, then a bend.
  const auto idx = cut_cage(s, 0, {{5, -3}, {5, 2}, {7, 7}});
  EXPECT_EQ(idx[0], 0);
  EXPECT_EQ(idx[1], 1);
  ASSERT_EQ(s.cages.size(), 3u);
  EXPECT_EQ(s.cages[2].boundary.front().x > 20, true);  // the other cage moved up by one
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(s.cages[k].domain, CageDomain::space);
    expect_simple_ccw(s.cages[k].boundary);
  }
  const auto left = enclosed_by(s, 0), right = enclosed_by(s, 1);
  EXPECT_EQ(left.size() + right.size(), before.size());
  for (const PointRef& p : before) {
    const bool l = std::find(left.begin(), left.end(), p) != left.end();
    const bool r = std::find(right.begin(), right.end(), p) != right.end();
    EXPECT_NE(l, r) << "character " << p.character << " point " << p.index;
    const Vec2 q = s.characters[p.character].path[p.index];
    if (q.x < 5 - 1e-9) {
      EXPECT_TRUE(l);
    }
    if (q.x == 5 && q.y <= 2) {
      EXPECT_TRUE(l) << "seam point (" << q.x << ", " << q.y << ") goes left";
    }
  }
  // Points at x = 5, y ≤ 2 are on the seam: 3 of them; right of the bend
  // (x ≥ 5.5 below y = 2) goes right.
  EXPECT_EQ(std::count_if(right.begin(), right.end(),
                          [&](const PointRef& p) { return s.characters[p.character].path[p.index].x < 5.25; }),
            0);
}

TEST(CutCage, TimeCage) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(0.1, 0.5, 0.5, 3.5), CageDomain::time, {0.1, 40}));
  const auto before = enclosed_by(s, 0);
  cut_cage(s, 0, {{0.3, -1}, {0.3, 10}});
  ASSERT_EQ(s.cages.size(), 2u);
  EXPECT_EQ(s.cages[1].domain, CageDomain::time);
  EXPECT_EQ(enclosed_by(s, 0).size() + enclosed_by(s, 1).size(), before.size());
}

TEST(CutCage, ErrorsLeaveTheSceneUnchanged) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 11, 5), CageDomain::space, {0.5, 40}));
  const Scene kept = s;
  EXPECT_TRUE(contains(error_of([&] {
                         cut_cage(s, 0, {{20, -5}, {20, 10}});
                       }),
                       "cut: cage 0: the polyline does not cross the cage"));
  EXPECT_EQ(error_of([&] { cut_cage(s, 1, {{5, -5}, {5, 10}}); }), "cut: no cage 1 (the scene has 1 cage)");
  EXPECT_EQ(error_of([&] { cut_cage(s, -1, {{5, -5}, {5, 10}}); }), "cut: no cage -1 (the scene has 1 cage)");
  // A cut through the margin only: one side has no path point.
  // The lowest path is y = 0, the cage at least 0.2 m below it.
  EXPECT_EQ(error_of([&] {
              cut_cage(s, 0, {{-5, -0.1}, {15, -0.1}});
            }),
            "cut: cage 0: the side on the polyline's right encloses no path point");
  EXPECT_EQ(s, kept);
}

TEST(MergeCages, EnclosesTheUnion) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 4, 5), CageDomain::space, {0.5, 40}));
  s.cages.push_back(make_cage(s, box(29, -1, 41, 5), CageDomain::space, {0.5, 40}));
  s.cages.push_back(make_cage(s, box(6, 1.5, 11, 5), CageDomain::space, {0.5, 40}));
  auto a = enclosed_by(s, 0), b = enclosed_by(s, 2);
  const int merged = merge_cages(s, 2, 0, {0.5, 40});
  EXPECT_EQ(merged, 0);
  ASSERT_EQ(s.cages.size(), 2u);
  expect_simple_ccw(s.cages[0].boundary);
  const auto m = enclosed_by(s, 0);
  for (const auto* part : {&a, &b})
    for (const PointRef& p : *part) EXPECT_NE(std::find(m.begin(), m.end(), p), m.end());
  EXPECT_GE(m.size(), a.size() + b.size());
  EXPECT_GT(s.cages[1].boundary.front().x, 20);  // the group B cage kept its place
}

TEST(MergeCages, Errors) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 4, 5), CageDomain::space, {0.5, 40}));
  s.cages.push_back(make_cage(s, box(0.1, 0.5, 0.5, 3.5), CageDomain::time, {0.1, 40}));
  const Scene kept = s;
  EXPECT_EQ(error_of([&] { merge_cages(s, 0, 1, {}); }),
            "merge: cage 0 is a space cage and cage 1 a time cage; only cages of the same domain merge");
  EXPECT_EQ(error_of([&] { merge_cages(s, 0, 0, {}); }), "merge: cage 0 cannot be merged with itself");
  EXPECT_EQ(error_of([&] { merge_cages(s, 0, 2, {}); }), "merge: no cage 2 (the scene has 2 cages)");
  // A cage that lost its points (the paths moved away).
  s.cages.push_back(CageShape{CageDomain::space, box(100, 100, 101, 101)});
  const Scene kept3 = s;
  EXPECT_EQ(error_of([&] { merge_cages(s, 0, 2, {}); }), "merge: cage 2: cage: encloses no path point");
  EXPECT_EQ(s, kept3);
  s.cages.pop_back();
  EXPECT_EQ(s, kept);
}

TEST(AppendToCage, AddsTheLassoedPoints) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 4, 1.5), CageDomain::space, {0.3, 40}));
  const auto had = enclosed_by(s, 0);
  const auto extra = select_points(s, box(6, 2.5, 9, 4.5), CageDomain::space);
  append_to_cage(s, 0, box(6, 2.5, 9, 4.5), {0.3, 40});
  ASSERT_EQ(s.cages.size(), 1u);
  expect_simple_ccw(s.cages[0].boundary);
  const auto now = enclosed_by(s, 0);
  for (const auto* part : {&had, &extra})
    for (const PointRef& p : *part) EXPECT_NE(std::find(now.begin(), now.end(), p), now.end());
  const Scene kept = s;
  EXPECT_EQ(error_of([&] {
              append_to_cage(s, 0, box(6, 2.5, 9, 4.5), {0.3, 40});
            }),
            "append to cage 0: the lasso selects no path point outside the cage");
  EXPECT_EQ(error_of([&] {
              append_to_cage(s, 0, box(50, 50, 60, 60), {0.3, 40});
            }),
            "append to cage 0: the lasso encloses no path point");
  EXPECT_EQ(error_of([&] {
              append_to_cage(s, 3, box(6, 2.5, 9, 4.5), {0.3, 40});
            }),
            "append: no cage 3 (the scene has 1 cage)");
  EXPECT_EQ(s, kept);
}

TEST(CropCage, RemovesTheLassoedPoints) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 11, 5), CageDomain::space, {0.4, 40}));
  // Crop the top two rows (y = 3, 4).
  const int left_inside = crop_cage(s, 0, box(-2, 2.5, 12, 6), {0.4, 40});
  EXPECT_EQ(left_inside, 0);
  expect_simple_ccw(s.cages[0].boundary);
  const auto now = enclosed_by(s, 0);
  EXPECT_EQ(now.size(), 3u * 21u);
  for (const PointRef& p : now) EXPECT_LE(s.characters[p.character].path[p.index].y, 2.0);

  // Cropping the middle of the kept rows: the hull of the two remaining
  // ends closes over the gap, and the count says so.
  Scene t = two_groups();
  t.cages.push_back(make_cage(t, box(-1, -1, 11, 0.5), CageDomain::space, {0.4, 40}));
  const int still = crop_cage(t, 0, box(4.75, -1, 5.25, 1), {0.4, 40});
  int counted = 0;
  for (const PointRef& p : select_points(t, box(4.75, -1, 5.25, 1), CageDomain::space))
    counted += point_in_polygon(t.cages[0].boundary, t.characters[p.character].path[p.index]) ? 1 : 0;
  EXPECT_EQ(still, counted);
}

TEST(CropCage, Errors) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 11, 5), CageDomain::space, {0.4, 40}));
  const Scene kept = s;
  EXPECT_EQ(error_of([&] {
              crop_cage(s, 0, box(29, -1, 41, 5), {0.4, 40});
            }),
            "crop cage 0: the lasso selects none of the cage's path points");
  EXPECT_EQ(error_of([&] {
              crop_cage(s, 0, box(-5, -5, 45, 10), {0.4, 40});
            }),
            "crop cage 0: the lasso selects every path point of the cage (delete it instead)");
  EXPECT_EQ(error_of([&] {
              crop_cage(s, 0, {{0, 0}, {1, 1}}, {0.4, 40});
            }),
            "crop cage 0: lasso: needs at least 3 distinct vertices, got 2");
  EXPECT_EQ(error_of([&] {
              crop_cage(s, 0, box(-2, 2.5, 12, 6), {0, 40});
            }),
            "crop cage 0: concave hull: margin must be positive and finite, got 0.000000");
  EXPECT_EQ(s, kept);
}

TEST(DeleteCage, RemovesOneAndShiftsTheRest) {
  Scene s = two_groups();
  s.cages.push_back(make_cage(s, box(-1, -1, 11, 5), CageDomain::space, {0.4, 40}));
  s.cages.push_back(make_cage(s, box(29, -1, 41, 5), CageDomain::space, {0.4, 40}));
  const CageShape second = s.cages[1];
  delete_cage(s, 0);
  ASSERT_EQ(s.cages.size(), 1u);
  EXPECT_EQ(s.cages[0], second);
  EXPECT_EQ(error_of([&] { delete_cage(s, 1); }), "delete: no cage 1 (the scene has 1 cage)");
  delete_cage(s, 0);
  EXPECT_TRUE(s.cages.empty());
  EXPECT_EQ(error_of([&] { delete_cage(s, 0); }), "delete: no cage 0 (the scene has 0 cages)");
}

}  // namespace
}  // namespace troupe::crowd
