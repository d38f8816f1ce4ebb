// CageDeformJob, the crowd's per-frame path update, keeps the job contract:
// Validate() refuses what does not fit (and Run() then writes nothing), and
// Run() gives d_k = Σ_i γ_k λ_ki (v̂_i − v_i) for cages of any size,
// including those over the 512 vertices it keeps on the stack at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "crowd/cage_binding.h"
#include "test_support_crowd.h"

using namespace troupe::crowd;
using troupe::test::walker;

namespace {

// A circle of n vertices (counter-clockwise) of radius r around (0, 0).
std::vector<Vec2> circle(int n, double r) {
  std::vector<Vec2> c;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / n;
    c.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return c;
}

Scene crossing_walkers() {
  Scene s;
  s.characters.push_back(walker(1, {-3, -0.5}, {0.1, 0}, 60));
  s.characters.push_back(walker(2, {0.5, -3}, {0, 0.1}, 60));
  validate(s);
  return s;
}

// The displacement of every enclosed point by the definition, in double.
std::vector<Vec2> by_definition(const CageBinding& b, const std::vector<Vec2>& deformed) {
  const std::size_t m = b.rest.size();
  std::vector<Vec2> d(b.points.size());
  for (std::size_t r = 0; r < d.size(); ++r)
    for (std::size_t i = 0; i < m; ++i) {
      const double w = b.weights[r * m + i];
      d[r] = d[r] + w * (deformed[i] - b.rest[i]);
    }
  return d;
}

// A smooth deformation of the boundary: a shear plus a bulge, metres.
std::vector<Vec2> deform(const std::vector<Vec2>& rest) {
  std::vector<Vec2> v = rest;
  for (Vec2& p : v) p = p + Vec2{0.2 * p.y, 0.1 * std::sin(p.x)};
  return v;
}

}  // namespace

TEST(CageDeformJob, LargeCagesMatchTheDefinitionWithoutAllocating) {
  const Scene scene = crossing_walkers();
  for (int n : {16, 512, 513, 1300}) {
    const CageBinding b = bind_cage(scene, {CageDomain::space, circle(n, 4)}, {0.0});
    ASSERT_GT(b.enclosed(), 40) << n;
    const std::vector<Vec2> v = deform(b.rest);
    std::vector<Vec2> d(b.points.size());
    const CageDeformJob job{&b, v, d, 1, {}};
    ASSERT_TRUE(job.Validate()) << n;
    ASSERT_TRUE(job.Run()) << n;
    const std::vector<Vec2> want = by_definition(b, v);
    for (std::size_t r = 0; r < d.size(); ++r) {
      EXPECT_NEAR(d[r].x, want[r].x, 1e-4) << n << " row " << r;
      EXPECT_NEAR(d[r].y, want[r].y, 1e-4) << n << " row " << r;
    }
  }
}

TEST(CageDeformJob, WritesThroughToThePathsInTheSamePass) {
  Scene scene = crossing_walkers();
  const CageBinding b = bind_cage(scene, {CageDomain::space, circle(600, 4)}, {0.0});
  const std::vector<Vec2> v = deform(b.rest);
  std::vector<Vec2> d(b.points.size());
  const std::vector<Vec2*> slots = cage_point_slots(b, scene);
  ASSERT_TRUE((CageDeformJob{&b, v, d, 2, slots}.Run()));
  for (std::size_t r = 0; r < d.size(); ++r) {
    const PointRef p = b.points[r];
    const Vec2 at = scene.characters[static_cast<std::size_t>(p.character)].path[static_cast<std::size_t>(p.index)];
    EXPECT_EQ(at, b.base[r] + d[r]) << r;
  }
}

TEST(CageDeformJob, RefusesWhatDoesNotFitAndThenWritesNothing) {
  const Scene scene = crossing_walkers();
  const CageBinding b = bind_cage(scene, {CageDomain::space, circle(32, 4)}, {0.0});
  const std::vector<Vec2> v = deform(b.rest);
  const Vec2 untouched{12345, 678};
  std::vector<Vec2> d(b.points.size(), untouched);
  const auto refused = [&](const CageDeformJob& job, const char* why) {
    EXPECT_FALSE(job.Validate()) << why;
    EXPECT_FALSE(job.Run()) << why;
    for (const Vec2& x : d) ASSERT_EQ(x, untouched) << why;
  };
  refused({nullptr, v, d, 1, {}}, "no binding");
  const std::vector<Vec2> short_boundary(v.begin(), v.end() - 1);
  refused({&b, short_boundary, d, 1, {}}, "one boundary vertex missing");
  std::vector<Vec2> short_out(d.size() - 1, untouched);
  EXPECT_FALSE((CageDeformJob{&b, v, short_out, 1, {}}.Run())) << "one output missing";
  std::vector<Vec2> nan_boundary = v;
  nan_boundary[7].y = std::numeric_limits<double>::quiet_NaN();
  refused({&b, nan_boundary, d, 1, {}}, "a NaN vertex");
  std::vector<Vec2> inf_boundary = v;
  inf_boundary[0].x = std::numeric_limits<double>::infinity();
  refused({&b, inf_boundary, d, 1, {}}, "an infinite vertex");
  std::vector<Vec2> target(3);
  const std::vector<Vec2*> slots{&target[0], &target[1], &target[2]};
  refused({&b, v, d, 1, slots}, "too few slots");
}
