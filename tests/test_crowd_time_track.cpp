// Time tracks drive where a character is when (crowd/time_track.h): the
// scene frames of a track, the place and position at a time, the frame
// sampler's fast path, and collision detection and resolution by time.
#include <gtest/gtest.h>

#include <cmath>

#include "crowd/collision.h"
#include "crowd/collision_avoidance.h"
#include "crowd/proximity.h"
#include "crowd/scene.h"
#include "crowd/time_track.h"
#include "test_support_crowd.h"

using namespace troupe;
using crowd::Character;
using crowd::Vec2;

namespace {

// Three points 1 m apart at times 1, 1.5 and 3 s.
Character uneven() {
  Character c;
  c.id = 9;
  c.start_frame = 30;
  c.path = {{0, 0}, {1, 0}, {2, 0}};
  c.time = {1.0, 1.5, 3.0};
  return c;
}

}  // namespace

TEST(TimeTrack, AnUneditedTrackHasItsPathPointsAsItsFrames) {
  const Character c = test::walker(1, {0, 0}, {0.1, 0}, 40, 17);
  const crowd::FrameSpan span = crowd::scene_frames(c, 30);
  EXPECT_EQ(span.first, 17);
  EXPECT_EQ(span.last, 17 + 39);
  const crowd::FrameSampler at(c, 30);
  EXPECT_TRUE(at.on_frames());
  for (int k = 0; k < 40; ++k) {
    Vec2 p;
    ASSERT_TRUE(crowd::position_at_frame(c, 17 + k, 30, p));
    EXPECT_EQ(p.x, c.path[static_cast<std::size_t>(k)].x) << k;  // the point itself, not an interpolation
    EXPECT_EQ(at.at(17 + k).x, c.path[static_cast<std::size_t>(k)].x) << k;
  }
  Vec2 p;
  EXPECT_FALSE(crowd::position_at_frame(c, 16, 30, p));
  EXPECT_FALSE(crowd::position_at_frame(c, 57, 30, p));
}

TEST(TimeTrack, BetweenPointsTheCharacterMovesLinearlyInTime) {
  const Character c = uneven();
  const crowd::FrameSpan span = crowd::scene_frames(c, 10);  // frames at 0.1 s
  EXPECT_EQ(span.first, 10);
  EXPECT_EQ(span.last, 30);
  crowd::PathPlace at;
  ASSERT_TRUE(crowd::place_at_time(c, 1.25, at));
  EXPECT_EQ(at.k, 0);
  EXPECT_DOUBLE_EQ(at.alpha, 0.5);
  ASSERT_TRUE(crowd::place_at_time(c, 2.25, at));
  EXPECT_EQ(at.k, 1);
  EXPECT_DOUBLE_EQ(at.alpha, 0.5);
  Vec2 p;
  ASSERT_TRUE(crowd::position_at_time(c, 2.25, p));
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  ASSERT_TRUE(crowd::position_at_time(c, 3.0, p));
  EXPECT_DOUBLE_EQ(p.x, 2.0);
  EXPECT_FALSE(crowd::position_at_time(c, 0.99, p));
  EXPECT_FALSE(crowd::position_at_time(c, 3.01, p));
  EXPECT_FALSE(crowd::position_at_time(c, NAN, p));
  // The sampler agrees with the direct lookup off the fast path.
  const crowd::FrameSampler s(c, 10);
  EXPECT_FALSE(s.on_frames());
  for (int f = span.first; f <= span.last; ++f) {
    ASSERT_TRUE(crowd::position_at_frame(c, f, 10, p));
    EXPECT_DOUBLE_EQ(s.at(f).x, p.x) << f;
  }
  // A track between two frames is in none.
  Character brief = c;
  brief.time = {1.01, 1.02, 1.03};
  EXPECT_EQ(crowd::scene_frames(brief, 10).count(), 0);
  // A path and track of other lengths are in no frame, never read out of bounds.
  Character broken = c;
  broken.time.pop_back();
  EXPECT_EQ(crowd::scene_frames(broken, 10).count(), 0);
  EXPECT_FALSE(crowd::position_at_time(broken, 1.2, p));
}

TEST(TimeTrack, TheScenesSpanIsTheUnionOfItsCharacters) {
  crowd::Scene s;
  s.fps = 10;
  s.characters = {uneven(), test::walker(2, {0, 5}, {0.1, 0}, 5, 50)};
  s.characters[1].time = {5.0, 5.1, 5.2, 5.3, 5.4};
  const crowd::FrameSpan all = crowd::scene_frames(s);
  EXPECT_EQ(all.first, 10);
  EXPECT_EQ(all.last, 54);
  EXPECT_EQ(crowd::scene_frames(crowd::Scene{}).count(), 0);
}

TEST(TimeTrack, CharactersMeetWhenTheirTimeTracksSayNotWhenTheirIndicesDo) {
  // Two walkers cross the same point 2 s apart: no collision. Shift the
  // second's time track 2 s earlier (its path and indices unchanged): they
  // meet there, and the detection sees it.
  crowd::Scene s;
  s.fps = 30;
  s.characters = {test::walker(1, {-3, 0}, {0.05, 0}, 121, 0), test::walker(2, {0, -3}, {0, 0.05}, 121, 60)};
  crowd::validate(s);
  EXPECT_EQ(crowd::count_collisions(s, 0.5, true), 0);
  EXPECT_EQ(crowd::detect_collisions(s).size(), 0u);
  EXPECT_GT(crowd::min_separation(s), 0.5);
  for (double& t : s.characters[1].time) t -= 2.0;
  EXPECT_EQ(crowd::count_collisions(s, 0.5, true), 1);
  const auto cs = crowd::detect_collisions(s);
  ASSERT_FALSE(cs.empty());
  EXPECT_NEAR(cs.front().frame, 60, 3);  // both at the crossing at 2 s
  EXPECT_LT(crowd::min_separation(s), 0.05);
  EXPECT_EQ(crowd::colliding_pairs(crowd::find_contacts(s, 0.5)), 1u);
}

TEST(TimeTrack, CollisionsOfEditedTracksAreResolvedAsTheScenePlays) {
  crowd::Scene s;
  s.fps = 30;
  s.characters = {test::walker(1, {-3, 0}, {0.05, 0}, 121, 0), test::walker(2, {0, -3}, {0, 0.05}, 121, 60)};
  for (double& t : s.characters[1].time) t -= 2.0;  // now they meet at the crossing
  // And a warped track: the first walker's second half at half speed.
  for (std::size_t k = 61; k < s.characters[0].time.size(); ++k)
    s.characters[0].time[k] = s.characters[0].time[60] + (static_cast<double>(k) - 60) * 2 / 30;
  const crowd::Scene before = s;
  ASSERT_GT(crowd::count_collisions(s, 0.5, true), 0);
  const crowd::CollisionStats st = crowd::resolve_collisions(s);
  EXPECT_GT(st.collisions_before, 0);
  EXPECT_EQ(st.collisions_after, 0);
  EXPECT_EQ(crowd::count_collisions(s, 0.5, true), 0);
  EXPECT_GT(st.max_deviation_m, 0.1);
  // Only the paths move: the time tracks are as they were.
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    EXPECT_EQ(s.characters[c].time, before.characters[c].time) << c;
    EXPECT_EQ(s.characters[c].path.size(), before.characters[c].path.size()) << c;
  }
}
