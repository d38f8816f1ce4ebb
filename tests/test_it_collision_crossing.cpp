// Collision avoidance on the generated crossing of thesis fig. 4.8: 100
// characters in four groups of 25 entering a crossroads from the four
// sides at 30 fps (36,000 path points, about 740 per-frame contacts at
// r = 0.5 m). Resolved to no contact at any frame; prints the figures
// docs/crowd.md quotes (deviation, iterations, time).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "crowd/collision.h"
#include "crowd/collision_avoidance.h"
#include "crowd/generate.h"
#include "crowd/import.h"
#include "crowd/obstacle_push.h"
#include "crowd/polygon.h"
#include "test_support.h"

namespace troupe::crowd {
namespace {

TEST(CollisionCrossing, Fig48SceneHasNoCollisionLeft) {
  Scene s = generate_scene(GeneratedKind::crossing);
  const Scene before = s;
  ASSERT_EQ(s.characters.size(), 100u);
  const CollisionStats st = resolve_collisions(s);
  std::printf(
      "crossing (100 characters, %lld path points): %lld contacts before, %lld after, %d iterations, "
      "%lld cages, mean deviation %.3f m, max %.3f m, %.3f s wall (%.3f s processor)\n",
      s.path_points(), st.collisions_before, st.collisions_after, st.iterations, st.cages, st.mean_deviation_m,
      st.max_deviation_m, st.seconds, st.cpu_seconds);
  EXPECT_GT(st.collisions_before, 500);
  EXPECT_TRUE(st.converged);
  EXPECT_LT(st.iterations, CollisionOptions{}.max_iterations);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_EQ(count_collisions(s, 0.5, true), 0);
  EXPECT_GE(min_separation(s), 0.5);
  EXPECT_EQ(count_obstacle_contacts(s, 0.25), 0);
  EXPECT_LT(st.mean_deviation_m, 2.0);
  // Processor time, not wall time: the machine is shared. The thesis took 4 s.
  EXPECT_LT(st.cpu_seconds, 4.0);
  double worst = 0;
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    EXPECT_EQ(s.characters[c].time, before.characters[c].time);
    for (const Vec2& p : s.characters[c].path) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    for (std::size_t k = 1; k < s.characters[c].path.size(); ++k)
      worst = std::max(worst, norm((s.characters[c].path[k] - s.characters[c].path[k - 1]) -
                                   (before.characters[c].path[k] - before.characters[c].path[k - 1])));
  }
  std::printf("largest change of a frame-to-frame step: %.3f m\n", worst);
  // Same input, same output.
  Scene again = before;
  const CollisionStats st2 = resolve_collisions(again);
  EXPECT_EQ(again, s);
  EXPECT_EQ(st2.iterations, st.iterations);
}

// The pedestrian trajectories: real crowds, where the contacts are mostly
// members of a walking group closer than r.
TEST(CollisionCrossing, RecordedCrowdsHaveNoCollisionLeft) {
  TROUPE_REQUIRE_DATA();
  for (const char* name : {"ucy/students03", "ucy/zara01", "eth/seq_eth"}) {
    Scene s = import_trajectories(test::data_dir() + "/crowd/" + name + "/obsmat.txt", {});
    const CollisionStats st = resolve_collisions(s);
    std::printf(
        "%s (%zu characters, %lld path points): %lld contacts before, %lld after, %d iterations, "
        "mean deviation %.3f m, max %.3f m, %.3f s wall (%.3f s processor)\n",
        name, s.characters.size(), s.path_points(), st.collisions_before, st.collisions_after, st.iterations,
        st.mean_deviation_m, st.max_deviation_m, st.seconds, st.cpu_seconds);
    EXPECT_GT(st.collisions_before, 10) << name;
    EXPECT_TRUE(st.converged) << name;
    EXPECT_EQ(count_collisions(s, 0.5, true), 0) << name;
    EXPECT_LT(st.mean_deviation_m, 0.2) << name;
  }
}

// With their groups read (groups.txt, walking together as eq. 4.1 ties
// every second), the recorded crowds keep every tie through collision
// avoidance: each group moves as one and holds still over the frames
// around its ties, so the tangents there do not turn (docs/crowd.md).
TEST(CollisionCrossing, RecordedGroupsKeepTheirInteractionsWithinACentimetre) {
  TROUPE_REQUIRE_DATA();
  struct Case {
    const char* name;
    double radius;
  };
  for (const Case& c : {Case{"ucy/students03", 0.3}, Case{"ucy/zara01", 0.5}, Case{"ucy/zara01", 0.3}}) {
    const std::string dir = test::data_dir() + "/crowd/" + c.name;
    ImportOptions io;
    io.groups_path = dir + "/groups.txt";
    Scene s = import_trajectories(dir + "/obsmat.txt", io);
    ASSERT_GT(s.spatial.size(), 500u) << c.name;
    ASSERT_LT(max_spatial_residual(s), 1e-9) << c.name;
    CollisionOptions co;
    co.radius = c.radius;
    const CollisionStats st = resolve_collisions(s, co);
    std::printf("%s, r = %.1f m: %lld contacts -> %lld, eq. 4.1 residual %.3f cm (%zu ties)\n", c.name, c.radius,
                st.collisions_before, st.collisions_after, 100 * max_spatial_residual(s), s.spatial.size());
    EXPECT_GT(st.collisions_before, 0) << c.name;
    EXPECT_TRUE(st.converged) << c.name;
    EXPECT_LE(max_spatial_residual(s), 0.01) << c.name << " r = " << c.radius;
  }
}

}  // namespace
}  // namespace troupe::crowd
