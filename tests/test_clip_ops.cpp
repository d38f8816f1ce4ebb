// Slicing, resampling and mirroring clips.
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.h"
#include "motion/clip.h"
#include "motion/clip_stats.h"
#include "motion/fk.h"
#include "motion/mirror.h"
#include "motion/quat.h"
#include "motion/resample.h"

using namespace troupe::motion;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A symmetric little body, L/R separated along x: pelvis → (hip_L, hip_R) →
// (knee_L, knee_R), and a spine.
Skeleton body() {
  Skeleton s;
  const std::vector<Channel> all = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                    Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  s.add_joint({"pelvis", -1, {0, 90, 0}, all});
  s.add_joint({"hip_L", 0, {10, 0, 0}, all});
  s.add_joint({"knee_L", 1, {0, -45, 2}, all});
  s.add_joint({"hip_R", 0, {-10, 0, 0}, all});
  s.add_joint({"knee_R", 3, {0, -45, 2}, all});
  s.add_joint({"spine", 0, {0, 20, 0}, all});
  return s;
}

// A clip whose joint j at frame f rotates by angle (f+1)·(j+1)·0.1 about a
// tilted axis and whose root walks along z.
Clip walking(int frames) {
  Clip c;
  c.skeleton = body();
  c.frame_time = 1.0 / 30;
  c.resize(frames);
  for (int f = 0; f < frames; ++f) {
    c.translation(f, 0) = {1.0 * f, 90, 5.0 * f};
    for (int j = 0; j < c.joint_count(); ++j)
      c.rotation(f, j) = quat_from_axis_angle({0.3, 1, 0.2 * j}, 0.1 * (f + 1) * (j + 1));
  }
  return c;
}

}  // namespace

TEST(Slice, KeepsTheRange) {
  const Clip c = walking(10);
  const Clip s = slice(c, 2, 5);
  ASSERT_EQ(s.frame_count(), 3);
  EXPECT_DOUBLE_EQ(s.translation(0, 0).z, 10);
  EXPECT_DOUBLE_EQ(s.translation(2, 0).z, 20);
  EXPECT_THROW(slice(c, 5, 5), troupe::base::Error);
  EXPECT_THROW(slice(c, -1, 3), troupe::base::Error);
  EXPECT_THROW(slice(c, 0, 11), troupe::base::Error);
}

TEST(Resample, SameRateKeepsEveryFrame) {
  const Clip c = walking(10);
  const Clip r = resample(c, 30);
  ASSERT_EQ(r.frame_count(), 10);
  for (int f = 0; f < 10; ++f)
    for (int j = 0; j < c.joint_count(); ++j) EXPECT_NEAR(geodesic_angle(r.rotation(f, j), c.rotation(f, j)), 0, 1e-9);
}

TEST(Resample, DoubleRateInterpolatesMidpoints) {
  const Clip c = walking(10);
  const Clip r = resample(c, 60);
  ASSERT_EQ(r.frame_count(), 19);  // 0.3 s at 60 fps, both ends included
  EXPECT_NEAR(r.frame_time, 1.0 / 60, 1e-15);
  EXPECT_NEAR(r.translation(3, 0).z, 7.5, 1e-9);  // halfway between frames 1 and 2
  const Quat mid = slerp(c.rotation(1, 2), c.rotation(2, 2), 0.5);
  EXPECT_NEAR(geodesic_angle(r.rotation(3, 2), mid), 0, 1e-9);
  EXPECT_NEAR(r.duration(), c.duration(), 1e-12);
}

TEST(Resample, HalfRateSamplesEveryOtherFrame) {
  const Clip c = walking(11);
  const Clip r = resample(c, 15);
  ASSERT_EQ(r.frame_count(), 6);
  EXPECT_NEAR(r.translation(5, 0).z, 50, 1e-9);
}

TEST(Resample, RejectsBadRates) {
  const Clip c = walking(3);
  EXPECT_THROW(resample(c, 0), troupe::base::Error);
  EXPECT_THROW(resample(c, -5), troupe::base::Error);
  EXPECT_THROW(resample(c, NAN), troupe::base::Error);
  Clip empty;
  empty.skeleton = body();
  EXPECT_THROW(resample(empty, 30), troupe::base::Error);
}

TEST(Mirror, NamesPairUp) {
  EXPECT_EQ(mirror_name("Hand_L"), "Hand_R");
  EXPECT_EQ(mirror_name("Hand_R"), "Hand_L");
  EXPECT_EQ(mirror_name("LeftUpLeg"), "RightUpLeg");
  EXPECT_EQ(mirror_name("RightHand"), "LeftHand");
  EXPECT_EQ(mirror_name("l_knee"), "r_knee");
  EXPECT_EQ(mirror_name("forearm.R"), "forearm.L");
  EXPECT_EQ(mirror_name("Spine"), "");
  EXPECT_EQ(mirror_name("Hips"), "");
}

TEST(Mirror, FindsPairsAndTheSymmetryPlane) {
  const MirrorMap m = mirror_map(body());
  EXPECT_EQ(m.pair_count, 2);
  const Reflection flip_x{-1, 1, 1};
  EXPECT_EQ(m.world, flip_x);
  EXPECT_EQ(m.reflection[0], flip_x);  // pelvis: hips at ±x, spine on the plane
  EXPECT_EQ(m.reflection[1], flip_x);  // hip: knee offsets identical on both sides
  EXPECT_EQ(m.reflection[3], flip_x);
  EXPECT_NEAR(m.offset_error, 0, 1e-12);
  EXPECT_EQ(m.partner[1], 3);
  EXPECT_EQ(m.partner[4], 2);
  EXPECT_EQ(m.partner[5], 5);
}

TEST(Mirror, PositionsAreReflectionsOfThePartners) {
  const Clip c = walking(5);
  const Clip m = mirror(c);
  const auto pc = joint_positions(c), pm = joint_positions(m);
  const MirrorMap map = mirror_map(c.skeleton);
  const int J = c.joint_count();
  for (int f = 0; f < 5; ++f)
    for (int j = 0; j < J; ++j) {
      const Vec3 a = pm[static_cast<std::size_t>(f * J + j)];
      const Vec3 b = pc[static_cast<std::size_t>(f * J + map.partner[static_cast<std::size_t>(j)])];
      EXPECT_NEAR(a.x, -b.x, 1e-9);
      EXPECT_NEAR(a.y, b.y, 1e-9);
      EXPECT_NEAR(a.z, b.z, 1e-9);
    }
}

// A rig like the Bandai one: the right side's joint frames are mirrored
// (bones of the right arm point along −x of their own frames) and the legs
// hang off the pelvis at ±y.
Skeleton maya_style() {
  Skeleton s;
  const std::vector<Channel> rot = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
  std::vector<Channel> root = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
  root.insert(root.end(), rot.begin(), rot.end());
  s.add_joint({"Hips", -1, {0, 90, 0}, root});
  s.add_joint({"Chest", 0, {15, 0, 0}, rot});
  s.add_joint({"Arm_L", 1, {12, 0, 5}, rot});
  s.add_joint({"Hand_L", 2, {25, 0, 0}, rot});
  s.add_joint({"Arm_R", 1, {12, 0, -5}, rot});
  s.add_joint({"Hand_R", 4, {-25, 0, 0}, rot});
  s.add_joint({"Leg_L", 0, {-2, -7, 0}, rot});
  s.add_joint({"Foot_L", 6, {40, 0, 0}, rot});
  s.add_joint({"Leg_R", 0, {-2, 7, 0}, rot});
  s.add_joint({"Foot_R", 8, {-40, 0, 0}, rot});
  s.add_end_site({3, {5, 0, 0}});
  s.add_end_site({5, {-5, 0, 0}});
  s.add_end_site({7, {10, 0, 0}});
  s.add_end_site({9, {-10, 0, 0}});
  return s;
}

TEST(Mirror, PerJointReflectionsFitRigsWithMirroredJointFrames) {
  Clip c;
  c.skeleton = maya_style();
  c.resize(6);
  for (int f = 0; f < 6; ++f) {
    c.translation(f, 0) = {2.0 * f, 90, 10.0 * f};
    for (int j = 0; j < c.joint_count(); ++j)
      c.rotation(f, j) = quat_from_axis_angle({0.2 * j, 1, 0.5}, 0.05 * (f + 1) * (j + 2));
  }
  const MirrorMap map = mirror_map(c.skeleton, &c);
  EXPECT_EQ(map.pair_count, 4);
  // Only translations that are offsets can be displaced, and none is.
  EXPECT_NEAR(map.offset_error, 0, 1e-12);
  const Reflection flip_z{1, 1, -1}, flip_y{1, -1, 1};
  EXPECT_EQ(map.reflection[1], flip_z);  // chest: arms at ±z
  EXPECT_EQ(map.reflection[0], flip_y);  // hips: chest on +x, legs at ±y
  const Clip m = mirror(c, map);
  // Every joint and end site lands on the reflection of its partner.
  const int J = c.joint_count();
  for (int f = 0; f < 6; ++f) {
    const auto gc = forward_kinematics(c.skeleton, c.pose(f));
    const auto gm = forward_kinematics(m.skeleton, m.pose(f));
    for (int j = 0; j < J; ++j) {
      const Vec3 a = gm[static_cast<std::size_t>(j)].translation;
      const Vec3 b = gc[static_cast<std::size_t>(map.partner[static_cast<std::size_t>(j)])].translation;
      EXPECT_NEAR(distance(a, {-b.x, b.y, b.z}), 0, 1e-9) << c.skeleton.joint(j).name;
      // Non-root translations stay equal to the rest offsets.
      if (j > 0) {
        EXPECT_NEAR(distance(m.translation(f, j), c.skeleton.joint(j).offset), 0, 1e-12);
      }
    }
    const auto ec = end_site_positions(c.skeleton, gc), em = end_site_positions(m.skeleton, gm);
    // End sites 0↔1 and 2↔3 are partners.
    for (std::size_t e = 0; e < 4; ++e) {
      const Vec3 b = ec[e ^ 1u];
      EXPECT_NEAR(distance(em[e], {-b.x, b.y, b.z}), 0, 1e-9);
    }
  }
  const Clip mm = mirror(m, map);
  for (std::size_t i = 0; i < c.rotations.size(); ++i)
    EXPECT_NEAR(geodesic_angle(mm.rotations[i], c.rotations[i]), 0, 1e-9);
}

TEST(Mirror, TwiceIsIdentity) {
  const Clip c = walking(5);
  const Clip mm = mirror(mirror(c));
  for (std::size_t i = 0; i < c.rotations.size(); ++i) {
    EXPECT_NEAR(geodesic_angle(mm.rotations[i], c.rotations[i]), 0, 1e-12);
    EXPECT_NEAR(distance(mm.translations[i], c.translations[i]), 0, 1e-12);
  }
}

TEST(Mirror, RejectsSkeletonWithoutPairs) {
  Skeleton s;
  s.add_joint({"a", -1, {}, {}});
  s.add_joint({"b", 0, {1, 0, 0}, {}});
  Clip c;
  c.skeleton = s;
  c.resize(1);
  EXPECT_THROW(mirror(c), troupe::base::Error);
}

TEST(Mirror, RejectsPairsWhoseParentsDoNotMirror) {
  Skeleton s;
  s.add_joint({"root", -1, {}, {}});
  s.add_joint({"arm_L", 0, {1, 0, 0}, {}});
  s.add_joint({"hand_L", 1, {1, 0, 0}, {}});
  s.add_joint({"hand_R", 0, {-1, 0, 0}, {}});  // hangs off the root, not an arm
  EXPECT_THROW(mirror_map(s), troupe::base::Error);
}

TEST(ClipStats, HeightExtentAndTrack) {
  const Clip c = walking(4);
  const ClipStats s = clip_stats(c);
  EXPECT_EQ(s.joints, 6);
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(s.channels, 36);
  EXPECT_NEAR(s.fps, 30, 1e-12);
  EXPECT_NEAR(s.duration_s, 0.1, 1e-12);
  // Root track: 3 steps of (1, 5) on the ground.
  EXPECT_NEAR(s.root_path_length, 3 * std::hypot(1.0, 5.0), 1e-9);
  EXPECT_GT(s.height, 0);
  EXPECT_LE(s.ground_min_z, 0);
  EXPECT_GE(s.ground_max_z, 15);
  (void)kPi;
}
