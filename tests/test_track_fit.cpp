// The Racing Track's pieces (crowd/track_fit.h): a straight layout carried
// along a curve, a polygon's edges subdivided, a region slowing who runs
// through it.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "base/math.h"
#include "crowd/polygon.h"
#include "crowd/track_fit.h"

using namespace troupe::crowd;
using troupe::base::kPi;

namespace {

// A quarter circle of radius 10 about (0, 10), from the origin heading +x.
std::vector<Vec2> quarter() {
  std::vector<Vec2> c;
  for (int k = 0; k <= 90; ++k) {
    const double a = k * kPi / 180;
    c.push_back({10 * std::sin(a), 10 - 10 * std::cos(a)});
  }
  return c;
}

}  // namespace

TEST(TrackFit, PointsAlongTheAxisLandOnTheCurveAndOffsetsAlongItsNormal) {
  const double L = 10 * kPi / 2;  // the quarter circle's length
  const std::vector<Vec2> pts = {{0, 0}, {L / 2, 0}, {L / 2, 2}, {L, -1}};
  const std::vector<Vec2> out = carry_along_curve(pts, {0, 0}, {1, 0}, quarter());
  EXPECT_NEAR(out[0].x, 0, 1e-9);
  EXPECT_NEAR(out[0].y, 0, 1e-9);
  // Halfway round: 45°, on the circle; 2 m to the left is 2 m towards the centre.
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(out[1].x, 10 * h, 0.02);
  EXPECT_NEAR(out[1].y, 10 - 10 * h, 0.02);
  EXPECT_NEAR(std::hypot(out[2].x, out[2].y - 10), 8, 0.02);
  // The end, 1 m to the right: outside the circle, near (11, 10) (the
  // normal there is the curve's direction over its last metre, 2.9° short
  // of the end's).
  EXPECT_NEAR(out[3].x, 11, 0.06);
  EXPECT_NEAR(out[3].y, 10, 0.06);
  // Past the end the last segment goes on straight (+y).
  const Vec2 past = carry_along_curve({{L + 3, 0}}, {0, 0}, {1, 0}, quarter())[0];
  EXPECT_NEAR(past.x, 10, 0.06);
  EXPECT_NEAR(past.y, 13, 0.06);
  EXPECT_THROW(carry_along_curve(pts, {0, 0}, {0, 0}, quarter()), troupe::base::Error);
  EXPECT_THROW(carry_along_curve(pts, {0, 0}, {1, 0}, {{1, 1}, {1, 1}}), troupe::base::Error);
}

TEST(TrackFit, SubdividingKeepsThePolygonAndBoundsTheEdges) {
  const std::vector<Vec2> strip = {{0, 0}, {80, 0}, {80, 6}, {0, 6}};
  const std::vector<Vec2> fine = subdivide_polygon(strip, 2.0);
  EXPECT_EQ(fine.size(), 40u + 3u + 40u + 3u);
  for (std::size_t k = 0; k < fine.size(); ++k) {
    EXPECT_LE(norm(fine[(k + 1) % fine.size()] - fine[k]), 2.0 + 1e-12);
    EXPECT_NEAR(distance_to_boundary(strip, fine[k]), 0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(signed_area2(fine), signed_area2(strip));
}

TEST(TrackFit, ARegionSlowsWhoRunsThroughItAndDelaysTheRest) {
  Scene s;
  Character c;
  c.id = 1;
  for (int k = 0; k <= 300; ++k) {  // 0.1 m a frame along x, 3 m/s, 10 s
    c.path.push_back({0.1 * k, 0});
    c.time.push_back(k / 30.0);
  }
  Character other = c;
  other.id = 2;
  for (Vec2& p : other.path) p.y = 20;  // passes north of the region
  s.characters = {c, other};
  const std::vector<Vec2> region = {{10, -2}, {20, -2}, {20, 2}, {10, 2}};
  EXPECT_EQ(slow_down_in_region(s, region, 0.25, 0.0), 1);
  const Character& a = s.characters[0];
  // 10 m at a quarter of 3 m/s: 13.3 s instead of 3.3 s, so 10 s later.
  EXPECT_NEAR(a.time[100], 100 / 30.0, 1e-9);
  EXPECT_NEAR(a.time[200] - a.time[100], 4 * 100 / 30.0, 1e-9);
  EXPECT_NEAR(a.time[300], 300 / 30.0 + 10.0, 1e-9);
  EXPECT_EQ(s.characters[1].time, other.time);
  for (std::size_t k = 1; k < a.time.size(); ++k) EXPECT_GT(a.time[k], a.time[k - 1]);
  EXPECT_THROW(slow_down_in_region(s, region, 0.0, 0.0), troupe::base::Error);
  EXPECT_THROW(slow_down_in_region(s, region, 1.5, 0.0), troupe::base::Error);
  EXPECT_THROW(slow_down_in_region(s, {{0, 0}, {1, 1}}, 0.5, 0.0), troupe::base::Error);
}
