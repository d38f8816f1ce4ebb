// Cage geometry: mean value coordinates (eq. 4.3), the concave hull of a
// selection, and the constrained Delaunay triangulation of a cage.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "crowd/cage.h"
#include "crowd/concave_hull.h"
#include "crowd/mvc.h"
#include "crowd/polygon.h"

using namespace troupe::crowd;

namespace {

std::vector<Vec2> star(int spikes, double r_in, double r_out) {
  std::vector<Vec2> p;
  for (int k = 0; k < 2 * spikes; ++k) {
    const double a = M_PI * k / spikes, r = k % 2 ? r_in : r_out;
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

void expect_reproduces(const std::vector<Vec2>& cage, Vec2 p) {
  std::vector<double> l(cage.size());
  mean_value_coordinates(cage.data(), static_cast<int>(cage.size()), p, l.data());
  double sum = 0;
  Vec2 q{0, 0};
  for (std::size_t i = 0; i < cage.size(); ++i) {
    ASSERT_TRUE(std::isfinite(l[i]));
    sum += l[i];
    q = q + l[i] * cage[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(q.x, p.x, 1e-9);
  EXPECT_NEAR(q.y, p.y, 1e-9);
}

}  // namespace

TEST(MeanValueCoordinates, ReproduceLinearFunctionsInsideAConcaveCage) {
  const auto cage = star(5, 1.0, 3.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  int inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{u(rng), u(rng)};
    if (!point_in_polygon(cage, p)) continue;
    ++inside;
    expect_reproduces(cage, p);
  }
  EXPECT_GT(inside, 300);
}

TEST(MeanValueCoordinates, AreTheIndicatorAtAVertexAndLinearOnAnEdge) {
  const std::vector<Vec2> sq{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<double> l(4);
  mean_value_coordinates(sq.data(), 4, {2, 2}, l.data());
  EXPECT_EQ(l[2], 1.0);
  EXPECT_EQ(l[0] + l[1] + l[3], 0.0);
  mean_value_coordinates(sq.data(), 4, {0.5, 0}, l.data());
  EXPECT_NEAR(l[0], 0.75, 1e-15);
  EXPECT_NEAR(l[1], 0.25, 1e-15);
  EXPECT_EQ(l[2], 0.0);
  // Very near the boundary and collinear with an edge's extension: still finite, still reproduces.
  expect_reproduces(sq, {1e-13, 1.0});
  expect_reproduces(sq, {1.0, 2.0 - 1e-11});
  const std::vector<Vec2> notch{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 1}, {1, 1}, {1, 4}, {0, 4}};
  expect_reproduces(notch, {3.5, 1.0});  // on the line of edge (3,1)-(1,1), outside that segment
}

TEST(MeanValueCoordinates, ArePositiveOnAConvexCage) {
  const std::vector<Vec2> hex = star(3, 2.0, 2.0);
  std::vector<double> l(hex.size());
  mean_value_coordinates(hex.data(), static_cast<int>(hex.size()), {0.3, -0.7}, l.data());
  for (double v : l) EXPECT_GT(v, 0);
}

TEST(ConcaveHull, EnclosesEveryPointWithHalfTheMarginAndStaysSimple) {
  // Two rows of points forming an L: the hull must follow the notch, not the convex hull.
  std::vector<Vec2> pts;
  for (int k = 0; k <= 100; ++k) pts.push_back({0.1 * k, 0.0}), pts.push_back({0.0, 0.1 * k});
  const auto hull = concave_hull(pts, {0.5, 40});
  EXPECT_LE(hull.size(), 40u);
  EXPECT_GT(signed_area2(hull), 0);
  EXPECT_TRUE(first_self_intersection(hull).none());
  for (const Vec2& p : pts) {
    ASSERT_TRUE(point_in_polygon(hull, p));
    EXPECT_GE(distance_to_boundary(hull, p), 0.25 - 1e-9);
  }
  // Concave: the corner of the L's bounding box is far outside.
  EXPECT_FALSE(point_in_polygon(hull, {7, 7}));
  EXPECT_LT(std::abs(signed_area2(hull)) / 2, 0.5 * 100);  // well below the 10×10 box
}

TEST(ConcaveHull, HandlesOnePointCollinearPointsAndSeparatePieces) {
  const auto one = concave_hull({{3, 4}}, {1.0, 12});
  EXPECT_TRUE(point_in_polygon(one, {3, 4}));
  EXPECT_GE(distance_to_boundary(one, {3, 4}), 0.5 - 1e-9);
  std::vector<Vec2> line;
  for (int k = 0; k < 50; ++k) line.push_back({k * 0.2, k * 0.1});
  const auto l = concave_hull(line, {0.4, 20});
  for (const Vec2& p : line) EXPECT_TRUE(point_in_polygon(l, p));
  EXPECT_TRUE(first_self_intersection(l).none());
  // Two clusters 6 m apart: one simple polygon around both.
  std::vector<Vec2> two{{0, 0}, {0.5, 0.2}, {6, 0}, {6.4, 0.3}};
  const auto t = concave_hull(two, {0.5, 20});
  EXPECT_TRUE(first_self_intersection(t).none());
  for (const Vec2& p : two) EXPECT_TRUE(point_in_polygon(t, p));
}

TEST(ConcaveHull, RejectsNoPointsNaNAndBadOptions) {
  EXPECT_THROW(concave_hull({}, {}), troupe::base::Error);
  EXPECT_THROW(concave_hull({{0, 0}, {NAN, 1}}, {}), troupe::base::Error);
  EXPECT_THROW(concave_hull({{0, 0}}, {0.0, 10}), troupe::base::Error);
  EXPECT_THROW(concave_hull({{0, 0}}, {1.0, 3}), troupe::base::Error);
}

TEST(CageTriangulation, CoversTheConcavePolygonWithCounterClockwiseTriangles) {
  const auto cage = star(6, 1.5, 4.0);
  const CageMesh mesh = triangulate_cage(cage, {0});
  EXPECT_EQ(mesh.boundary_count, 12);
  EXPECT_GT(mesh.vertices.size(), 12u);  // interior vertices
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const double a2 = cross(mesh.vertices[t[1]] - mesh.vertices[t[0]], mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    EXPECT_GT(a2, 0);
    area += a2 / 2;
  }
  EXPECT_NEAR(area, signed_area2(cage) / 2, 1e-9);
  for (int i = 0; i < mesh.boundary_count; ++i) EXPECT_EQ(mesh.vertices[i], cage[i]);
  // Euler: V − E + F = 1 for a disc.
  EXPECT_EQ(static_cast<long>(mesh.vertices.size()) - static_cast<long>(mesh.edges.size()) +
                static_cast<long>(mesh.triangles.size()),
            1);
  const auto none = triangulate_cage(cage);
  EXPECT_EQ(none.vertices.size(), 12u);
  EXPECT_EQ(none.triangles.size(), 10u);
}

TEST(CageTriangulation, AcceptsClockwiseAndRejectsBadPolygonsClearly) {
  std::vector<Vec2> cw{{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  const CageMesh m = triangulate_cage(cw);
  EXPECT_GT(signed_area2({m.vertices.begin(), m.vertices.begin() + 4}), 0);
  try {
    triangulate_cage({{0, 0}, {2, 2}, {2, 0}, {0, 2}});
    FAIL();
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("intersect"), std::string::npos) << e.what();
  }
  EXPECT_THROW(triangulate_cage({{0, 0}, {1, 0}}), troupe::base::Error);
  EXPECT_THROW(triangulate_cage({{0, 0}, {1, 0}, {2, 0}}), troupe::base::Error);
  EXPECT_THROW(triangulate_cage({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), troupe::base::Error);
  EXPECT_THROW(triangulate_cage({{0, 0}, {1, NAN}, {0, 1}}), troupe::base::Error);
}

TEST(ConcaveHull, SimplifiesAGridSelectionToTheVertexLimit) {
  // Rows of regularly spaced points (a group walking in formation): the
  // traced outline is a staircase that must simplify to the limit (8 is
  // the fewest a rounded rectangle keeps with margin/2 clearance).
  std::vector<Vec2> pts;
  for (int r = 0; r < 5; ++r)
    for (int k = 0; k <= 20; ++k) pts.push_back({0.5 * k, 0.8 * r});
  for (int limit : {40, 12, 8}) {
    const auto hull = concave_hull(pts, {0.5, limit});
    EXPECT_LE(static_cast<int>(hull.size()), limit) << limit;
    EXPECT_TRUE(first_self_intersection(hull).none());
    for (const Vec2& p : pts) EXPECT_GE(distance_to_boundary(hull, p), 0.25 - 1e-9);
    for (const Vec2& p : pts) EXPECT_TRUE(point_in_polygon(hull, p));
  }
}
