// Collision avoidance (crowd/collision_avoidance.h) and obstacle push-out
// (crowd/obstacle_push.h) on hand-built scenes and on the generated
// crossing of thesis fig. 4.8.
#include "crowd/collision_avoidance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/collision.h"
#include "crowd/generate.h"
#include "crowd/obstacle_push.h"
#include "crowd/polygon.h"

namespace troupe::crowd {
namespace {

constexpr double kFps = 30;

// A character walking from `from` at `velocity` (m/s) for `seconds`,
// starting at scene frame 0; its time track is its own time.
Character walker(long id, Vec2 from, Vec2 velocity, double seconds) {
  Character c;
  c.id = id;
  const int frames = static_cast<int>(std::lround(seconds * kFps)) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = k / kFps;
    c.path.push_back({from.x + velocity.x * t, from.y + velocity.y * t});
    c.time.push_back(t);
  }
  return c;
}

// The largest change of a frame-to-frame step, ‖(p̂_{k+1} − p̂_k) − (p_{k+1} − p_k)‖, metres.
double largest_step_change(const Scene& before, const Scene& after) {
  double worst = 0;
  for (std::size_t c = 0; c < after.characters.size(); ++c) {
    const auto& p = before.characters[c].path;
    const auto& q = after.characters[c].path;
    for (std::size_t k = 1; k < q.size(); ++k) worst = std::max(worst, norm((q[k] - q[k - 1]) - (p[k] - p[k - 1])));
  }
  return worst;
}

bool all_finite(const Scene& s) {
  for (const Character& c : s.characters)
    for (const Vec2& p : c.path)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
}

// The largest relative change |d̂/d − 1| of the distance between two
// members of `group` over all their frames.
double largest_spacing_change(const Scene& before, const Scene& after, const std::vector<int>& group) {
  double worst = 0;
  for (std::size_t i = 0; i < group.size(); ++i)
    for (std::size_t j = i + 1; j < group.size(); ++j) {
      const auto& a0 = before.characters[group[i]].path;
      const auto& b0 = before.characters[group[j]].path;
      const auto& a1 = after.characters[group[i]].path;
      const auto& b1 = after.characters[group[j]].path;
      for (std::size_t k = 0; k < a0.size(); ++k)
        worst = std::max(worst, std::abs(norm(a1[k] - b1[k]) / norm(a0[k] - b0[k]) - 1));
    }
  return worst;
}

Scene head_on_pair() {
  Scene s;
  s.fps = kFps;
  // On one line, meeting at x = 10.4 m after 8 s.
  s.characters.push_back(walker(1, {0, 0}, {1.3, 0}, 16));
  s.characters.push_back(walker(2, {20.8, 0}, {-1.3, 0}, 16));
  return s;
}

// Two groups of 3 abreast × 2 rows, 1 m apart, walking towards each other;
// their outer lanes overlap (0.2 m apart).
Scene passing_groups() {
  Scene s;
  s.fps = kFps;
  long id = 1;
  for (int row = 0; row < 2; ++row)
    for (int lane = 0; lane < 3; ++lane) s.characters.push_back(walker(id++, {-1.0 * row, 1.0 * lane}, {1.3, 0}, 16));
  for (int row = 0; row < 2; ++row)
    for (int lane = 0; lane < 3; ++lane)
      s.characters.push_back(walker(id++, {20.8 + 1.0 * row, 2.2 + 1.0 * lane}, {-1.3, 0}, 16));
  return s;
}

TEST(CollisionAvoidance, HeadOnPairIsPartedSmoothly) {
  Scene s = head_on_pair();
  const Scene before = s;
  ASSERT_EQ(count_collisions(s, 0.5, true), 1);
  const CollisionStats st = resolve_collisions(s);
  EXPECT_TRUE(st.converged);
  EXPECT_EQ(st.collisions_before, 1);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_EQ(count_collisions(s, 0.5, true), 0);
  EXPECT_GE(min_separation(s), 0.5);
  EXPECT_GE(st.iterations, 1);
  EXPECT_LT(st.iterations, CollisionOptions{}.max_iterations);
  EXPECT_GE(st.cages, 2);
  EXPECT_GT(st.max_deviation_m, 0.2);  // each moved at least about r/2 at the meeting
  EXPECT_LT(st.max_deviation_m, 2.0);
  EXPECT_GT(st.mean_deviation_m, 0);
  EXPECT_LT(st.mean_deviation_m, st.max_deviation_m);
  EXPECT_GE(st.seconds, 0);
  EXPECT_LT(largest_step_change(before, s), 0.03);
  EXPECT_TRUE(all_finite(s));
  // The paths are bent around the meeting only: the first and last second
  // stay where they were, and so do the time tracks and everything else.
  for (int c = 0; c < 2; ++c) {
    const auto& p = s.characters[c].path;
    const auto& q = before.characters[c].path;
    for (int k = 0; k <= 30; ++k) EXPECT_EQ(p[k], q[k]) << "character " << c << " frame " << k;
    for (std::size_t k = p.size() - 31; k < p.size(); ++k) EXPECT_EQ(p[k], q[k]) << "character " << c;
    EXPECT_EQ(s.characters[c].time, before.characters[c].time);
  }
  // They step aside in opposite directions, across their walk.
  const double ya = s.characters[0].path[240].y, yb = s.characters[1].path[240].y;
  EXPECT_GT(std::abs(ya - yb), 0.5);
  EXPECT_LT(ya * yb, 0);
  EXPECT_NEAR(s.characters[0].path[240].x, 10.4, 0.1);
}

TEST(CollisionAvoidance, GroupsPassingEachOtherKeepTheirSpacing) {
  Scene s = passing_groups();
  const Scene before = s;
  ASSERT_GT(count_collisions(s, 0.5, true), 0);
  const CollisionStats st = resolve_collisions(s);
  EXPECT_TRUE(st.converged);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_EQ(count_collisions(s, 0.5, true), 0);
  EXPECT_LT(st.max_deviation_m, 2.0);
  // The colliders' neighbours moved with them: each group as a block.
  EXPECT_LE(largest_spacing_change(before, s, {0, 1, 2, 3, 4, 5}), 0.10);
  EXPECT_LE(largest_spacing_change(before, s, {6, 7, 8, 9, 10, 11}), 0.10);
  // The far lanes moved too (they were in the cages), away from the other group.
  EXPECT_LT(s.characters[0].path[240].y, -0.05);
  EXPECT_GT(s.characters[8].path[240].y, 4.2 + 0.05);
  EXPECT_LT(largest_step_change(before, s), 0.03);
}

TEST(CollisionAvoidance, CrossingGroupsAreResolvedAtEveryFrame) {
  Scene s;
  s.fps = kFps;
  long id = 1;
  // 3 abreast eastwards and 3 abreast northwards, meeting at the origin.
  for (int lane = 0; lane < 3; ++lane) s.characters.push_back(walker(id++, {-10.4, lane - 1.0}, {1.3, 0}, 16));
  for (int lane = 0; lane < 3; ++lane) s.characters.push_back(walker(id++, {lane - 1.0, -10.4}, {0, 1.3}, 16));
  const Scene before = s;
  ASSERT_GT(count_collisions(s, 0.5, true), 2);
  const CollisionStats st = resolve_collisions(s);
  EXPECT_TRUE(st.converged);
  EXPECT_EQ(count_collisions(s, 0.5, true), 0);
  EXPECT_GE(min_separation(s), 0.5);
  EXPECT_LT(st.max_deviation_m, 3.0);
  EXPECT_TRUE(all_finite(s));
}

TEST(CollisionAvoidance, InteractingPairsAreNotCollisionsAndMoveTogether) {
  // Two characters walking 0.3 m apart, tied by interactions (walking
  // together), and a third crossing them.
  Scene s;
  s.fps = kFps;
  s.characters.push_back(walker(1, {0, 0}, {1.2, 0}, 10));
  s.characters.push_back(walker(2, {0, 0.3}, {1.2, 0}, 10));
  s.characters.push_back(walker(3, {6, -6}, {0, 1.2}, 10));
  for (int k = 0; k < 300; k += 30) {
    SpatialInteraction it;
    ASSERT_TRUE(exact_spatial_interaction(s, 0, k, 1, k, it));
    s.spatial.push_back(it);
  }
  const Scene before = s;
  CollisionOptions o;
  o.exempt_interacting = false;
  Scene apart = s;
  const CollisionStats forced = resolve_collisions(apart, o);
  EXPECT_GE(forced.collisions_before, 2);  // contact runs: the pair itself counts when not exempt
  const CollisionStats st = resolve_collisions(s, {});
  EXPECT_GT(st.collisions_before, 0);
  EXPECT_LT(st.collisions_before, forced.collisions_before);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_TRUE(st.converged);
  EXPECT_LT(largest_spacing_change(before, s, {0, 1}), 0.05);     // the pair kept its spacing
  EXPECT_GT(largest_spacing_change(before, apart, {0, 1}), 0.5);  // pushed apart when not exempt
}

TEST(CollisionAvoidance, AGroupJoinedLateMovesAsOneWithoutSteps) {
  // Character 2 joins character 1 (0.4 m beside it) 2 s into the walk,
  // just before a third crosses them: the push window reaches over
  // character 2's first frame. Both are moved alike at every frame they
  // share, and nobody's path gets a step where the other's life begins.
  Scene s;
  s.fps = kFps;
  s.characters.push_back(walker(1, {0, 0}, {1.2, 0}, 10));
  Character late = walker(2, {2.4, 0.4}, {1.2, 0}, 8);
  late.start_frame = 60;
  for (double& t : late.time) t += 2.0;
  s.characters.push_back(late);
  s.characters.push_back(walker(3, {3.6, -3.6}, {0, 1.2}, 10));
  for (int k = 60; k <= 300; k += 30) {
    SpatialInteraction it;
    ASSERT_TRUE(exact_spatial_interaction(s, 0, k, 1, k - 60, it));
    s.spatial.push_back(it);
  }
  validate(s);
  const Scene before = s;
  const CollisionStats st = resolve_collisions(s, {});
  EXPECT_GT(st.collisions_before, 0);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_GT(st.max_deviation_m, 0.1);  // they were pushed
  const auto& a0 = before.characters[0].path;
  const auto& a1 = s.characters[0].path;
  const auto& b0 = before.characters[1].path;
  const auto& b1 = s.characters[1].path;
  for (std::size_t k = 0; k < b1.size(); ++k)
    ASSERT_NEAR(norm((a1[k + 60] - b1[k]) - (a0[k + 60] - b0[k])), 0.0, 1e-12) << "frame " << k + 60;
  EXPECT_LT(max_partner_distance_change(before, s), 1e-12);
  EXPECT_LT(largest_step_change(before, s), 0.02);  // 1.2 m/s walks 4 cm a frame
  EXPECT_TRUE(all_finite(s));
}

TEST(CollisionAvoidance, SameInputSameResult) {
  Scene a = passing_groups(), b = passing_groups();
  const CollisionStats sa = resolve_collisions(a), sb = resolve_collisions(b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(sa.iterations, sb.iterations);
  EXPECT_EQ(sa.cages, sb.cages);
  EXPECT_EQ(sa.mean_deviation_m, sb.mean_deviation_m);
}

TEST(CollisionAvoidance, LargerRadiusPartsFurther) {
  Scene s = head_on_pair();
  CollisionOptions o;
  o.radius = 1.0;
  const CollisionStats st = resolve_collisions(s, o);
  EXPECT_TRUE(st.converged);
  EXPECT_EQ(count_collisions(s, 1.0, true), 0);
  EXPECT_GE(min_separation(s), 1.0);
}

TEST(CollisionAvoidance, BadOptionsAndScenesAreRefusedAndLeaveTheSceneAlone) {
  const Scene original = head_on_pair();
  for (const double r : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    Scene s = original;
    CollisionOptions o;
    o.radius = r;
    try {
      (void)resolve_collisions(s, o);
      ADD_FAILURE() << "radius " << r << " accepted";
    } catch (const troupe::base::Error& e) {
      EXPECT_NE(std::string(e.what()).find("collision avoidance: radius r must be a positive finite number"),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(s, original);
  }
  const auto refused = [&](CollisionOptions o, const std::string& what) {
    Scene s = original;
    try {
      (void)resolve_collisions(s, o);
      ADD_FAILURE() << what << " accepted";
    } catch (const troupe::base::Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
    EXPECT_EQ(s, original);
  };
  CollisionOptions o;
  o.shrink = 0;
  refused(o, "shrink must be in (0, 1]");
  o = {};
  o.max_iterations = 0;
  refused(o, "max_iterations must be ≥ 1");
  o = {};
  o.min_window_s = 5;
  refused(o, "minimum window must be in (0, window]");
  o = {};
  o.sample_interval_s = std::nan("");
  refused(o, "sample interval must be positive seconds");
  o = {};
  o.parallel_angle_deg = 120;
  refused(o, "parallel angle must be in [0, 90] degrees");

  Scene bad = original;
  bad.characters[1].path.resize(1);
  bad.characters[1].time.resize(1);
  EXPECT_THROW((void)resolve_collisions(bad), SceneError);
}

TEST(CollisionAvoidance, IterationCapIsReported) {
  Scene s = generate_scene(GeneratedKind::crossing);
  CollisionOptions o;
  o.max_iterations = 2;
  const CollisionStats st = resolve_collisions(s, o);
  EXPECT_EQ(st.iterations, 2);
  EXPECT_FALSE(st.converged);
  EXPECT_GT(st.collisions_before, 100);
  EXPECT_GT(st.collisions_after, 0);
  EXPECT_LT(st.collisions_after, st.collisions_before);
  EXPECT_EQ(st.collisions_after, count_collisions(s, 0.5, true));
  EXPECT_TRUE(all_finite(s));
}

// Thesis fig. 4.8 (100 characters from four directions in a crossroads)
// at 10 frames per second, so it stays quick under the sanitizers; the
// 30-fps scene and its timing are in test_it_collision_crossing.cpp.
TEST(CollisionAvoidance, GeneratedCrossingAt10FpsIsResolved) {
  GenerateOptions g;
  g.fps = 10;
  Scene s = generate_scene(GeneratedKind::crossing, g);
  const Scene before = s;
  const CollisionStats st = resolve_collisions(s);
  EXPECT_GT(st.collisions_before, 100);
  EXPECT_TRUE(st.converged);
  EXPECT_LT(st.iterations, CollisionOptions{}.max_iterations);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_EQ(count_collisions(s, 0.5, true), 0);
  EXPECT_GE(min_separation(s), 0.5);
  EXPECT_EQ(st.obstacle_contacts_after, 0);
  EXPECT_EQ(count_obstacle_contacts(s, 0.25), 0);
  EXPECT_GT(st.mean_deviation_m, 0.1);
  EXPECT_LT(st.mean_deviation_m, 2.5);
  EXPECT_TRUE(all_finite(s));
  for (std::size_t c = 0; c < s.characters.size(); ++c) EXPECT_EQ(s.characters[c].time, before.characters[c].time);
}

// ---------------------------------------------------------------- obstacles

Obstacle box(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}; }

bool any_inside(const Scene& s) {
  for (const Character& c : s.characters)
    for (const Vec2& p : c.path)
      for (const Obstacle& o : s.obstacles)
        if (point_in_polygon(o.polygon, p)) return true;
  return false;
}

double closest_to_obstacles(const Scene& s) {
  double best = std::numeric_limits<double>::infinity();
  for (const Character& c : s.characters)
    for (const Vec2& p : c.path)
      for (const Obstacle& o : s.obstacles) best = std::min(best, distance_to_boundary(o.polygon, p));
  return best;
}

TEST(ObstaclePush, PathThroughABoxIsPushedOutOfIt) {
  for (const bool clockwise : {false, true}) {
    Scene s;
    s.fps = kFps;
    s.characters.push_back(walker(1, {0, 0}, {1.25, 0}, 8));
    // The path runs 0.5 m inside the bottom edge of a 2 m × 2 m box.
    Obstacle ob = box(4, -0.5, 6, 1.5);
    if (clockwise) std::reverse(ob.polygon.begin(), ob.polygon.end());
    s.obstacles.push_back(ob);
    const Scene before = s;
    ASSERT_TRUE(any_inside(s));
    ObstaclePushOptions o;
    const ObstaclePushStats st = push_out_of_obstacles(s, o);
    EXPECT_GT(st.contacts_before, 40);
    EXPECT_EQ(st.contacts_after, 0);
    EXPECT_GE(st.iterations, 1);
    EXPECT_GE(st.pushes, 1);
    EXPECT_FALSE(any_inside(s));
    EXPECT_GE(closest_to_obstacles(s), o.clearance);
    EXPECT_EQ(count_obstacle_contacts(s, o.clearance), 0);
    // Out through the nearest edge (the bottom), not the far one.
    for (const Vec2& p : s.characters[0].path) EXPECT_LT(p.y, 0.01);
    EXPECT_NEAR(s.characters[0].path[120].y, -0.5 - 1.02 * o.clearance, 1e-3);
    // Blended: smooth, and the path away from the box is left alone.
    EXPECT_LT(largest_step_change(before, s), 0.05);
    for (int k = 0; k <= 30; ++k) EXPECT_EQ(s.characters[0].path[k], before.characters[0].path[k]);
    EXPECT_EQ(s.characters[0].path.back(), before.characters[0].path.back());
  }
}

TEST(ObstaclePush, ConcaveObstacleAndAGrazingPathAreCleared) {
  Scene s;
  s.fps = kFps;
  // An L-shaped block; one path through its corner, one grazing its side
  // 0.1 m away (closer than the clearance).
  s.obstacles.push_back({{{2, -2}, {4, -2}, {4, 0}, {6, 0}, {6, 2}, {2, 2}}});
  s.characters.push_back(walker(1, {0, 1}, {1.25, 0}, 8));
  s.characters.push_back(walker(2, {0, -2.1}, {1.25, 0}, 8));
  const ObstaclePushStats st = push_out_of_obstacles(s);
  EXPECT_EQ(st.contacts_after, 0);
  EXPECT_FALSE(any_inside(s));
  EXPECT_GE(closest_to_obstacles(s), 0.25);
  EXPECT_TRUE(all_finite(s));
}

TEST(ObstaclePush, ResolverClearsObstaclesToo) {
  Scene s;
  s.fps = kFps;
  s.characters.push_back(walker(1, {0, 0}, {1.25, 0}, 8));
  s.obstacles.push_back(box(4, -0.5, 6, 1.5));
  const CollisionStats st = resolve_collisions(s);
  EXPECT_GT(st.obstacle_contacts_before, 0);
  EXPECT_EQ(st.obstacle_contacts_after, 0);
  EXPECT_TRUE(st.converged);
  EXPECT_FALSE(any_inside(s));
  // Without obstacles, the resolver leaves that path alone.
  Scene t = s;
  t.characters[0] = walker(1, {0, 0}, {1.25, 0}, 8);
  const Scene before = t;
  CollisionOptions o;
  o.obstacles = false;
  const CollisionStats none = resolve_collisions(t, o);
  EXPECT_EQ(t, before);
  EXPECT_EQ(none.obstacle_contacts_before, 0);
  EXPECT_EQ(none.mean_deviation_m, 0);
}

TEST(ObstaclePush, BadOptionsAreRefused) {
  Scene s;
  s.characters.push_back(walker(1, {0, 0}, {1.25, 0}, 2));
  s.obstacles.push_back(box(1, -1, 2, 1));
  const Scene before = s;
  ObstaclePushOptions o;
  o.clearance = -1;
  EXPECT_THROW((void)push_out_of_obstacles(s, o), troupe::base::Error);
  o.clearance = std::nan("");
  EXPECT_THROW((void)push_out_of_obstacles_once(s, o), troupe::base::Error);
  o = {};
  o.blend_s = 0;
  try {
    (void)push_out_of_obstacles(s, o);
    ADD_FAILURE() << "blend 0 accepted";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("blend must be a positive finite number of seconds"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(s, before);
  EXPECT_THROW((void)count_obstacle_contacts(s, -0.1), troupe::base::Error);
}

}  // namespace
}  // namespace troupe::crowd
