// Forward kinematics on a hand-built arm with answers worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <span>

#include "base/error.h"
#include "motion/clip.h"
#include "motion/euler.h"
#include "motion/fk.h"
#include "motion/quat.h"

using namespace troupe::motion;

namespace {

constexpr double kPi = 3.14159265358979323846;

// root (at origin) → shoulder (offset 0,10,0) → elbow (offset 5,0,0) → hand
// (offset 4,0,0), end site 1 unit past the hand.
Skeleton arm() {
  Skeleton s;
  s.add_joint({"root", -1, {0, 0, 0}, {}});
  s.add_joint({"shoulder", 0, {0, 10, 0}, {}});
  s.add_joint({"elbow", 1, {5, 0, 0}, {}});
  s.add_joint({"hand", 2, {4, 0, 0}, {}});
  s.add_end_site({3, {1, 0, 0}});
  return s;
}

// The arm with a fourth joint under the hand.
Skeleton arm_with_extra_joint() {
  Skeleton s = arm();
  s.add_joint({"finger", 3, {1, 0, 0}, {}});
  return s;
}

void expect_near(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(ForwardKinematics, RestPoseAddsOffsets) {
  const Skeleton s = arm();
  const Pose p = rest_pose(s);
  const auto g = forward_kinematics(s, p.ref());
  ASSERT_EQ(g.size(), 4u);
  expect_near(g[1].translation, {0, 10, 0});
  expect_near(g[2].translation, {5, 10, 0});
  expect_near(g[3].translation, {9, 10, 0});
  expect_near(end_site_positions(s, g)[0], {10, 10, 0});
}

TEST(ForwardKinematics, RotationsPropagateDownTheChain) {
  const Skeleton s = arm();
  Pose p = rest_pose(s);
  // Shoulder +90° about Z: the arm points up (+y). Elbow +90° about Z: the
  // forearm then points to −x.
  p.rotations[1] = quat_from_axis_angle({0, 0, 1}, kPi / 2);
  p.rotations[2] = quat_from_axis_angle({0, 0, 1}, kPi / 2);
  const auto g = forward_kinematics(s, p.ref());
  expect_near(g[2].translation, {0, 15, 0});
  expect_near(g[3].translation, {-4, 15, 0});
  expect_near(end_site_positions(s, g)[0], {-5, 15, 0});
  // The hand's global rotation is the product: 180° about Z.
  EXPECT_NEAR(geodesic_angle(g[3].rotation, quat_from_axis_angle({0, 0, 1}, kPi)), 0, 1e-12);
}

TEST(ForwardKinematics, RootTranslationAndRotationMoveEverything) {
  const Skeleton s = arm();
  Pose p = rest_pose(s);
  p.translations[0] = {100, 0, -50};
  p.rotations[0] = quat_from_axis_angle({0, 1, 0}, kPi / 2);  // x → −z
  const auto g = forward_kinematics(s, p.ref());
  expect_near(g[1].translation, {100, 10, -50});
  expect_near(g[3].translation, {100, 10, -59});
}

TEST(ForwardKinematics, AnimatedLocalTranslationReplacesOffset) {
  const Skeleton s = arm();
  Pose p = rest_pose(s);
  p.translations[2] = {7, 0, 0};  // a stretched upper arm
  const auto g = forward_kinematics(s, p.ref());
  expect_near(g[3].translation, {11, 10, 0});
}

TEST(ForwardKinematics, JobValidatesItsInputs) {
  const Skeleton s = arm();
  const Pose p = rest_pose(s);
  Transform out[4];
  ForwardKinematicsJob job;
  EXPECT_FALSE(job.Validate());
  job.skeleton = &s;
  job.pose = p.ref();
  job.output = std::span<Transform>(out).first(3);  // too small
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
  job.output = out;
  EXPECT_TRUE(job.Run());
  expect_near(out[3].translation, {9, 10, 0});
  job.pose.rotations = p.ref().rotations.first(3);  // rotations of another skeleton
  EXPECT_FALSE(job.Validate());
  job.pose = p.ref();
  job.pose.translations = p.ref().translations.first(3);
  EXPECT_FALSE(job.Validate());
}

// Fills the outputs with a marker, so "nothing written" can be checked.
void fill_marker(std::span<Transform> out) {
  for (auto& t : out) t = Transform{Quat{2, 0, 0, 0}, Vec3{-7, -7, -7}};
}

void expect_marker(std::span<const Transform> out) {
  for (const auto& t : out) {
    EXPECT_EQ(t.rotation.w, 2);
    EXPECT_EQ(t.translation.x, -7);
  }
}

TEST(ForwardKinematics, SizeMismatchRunsNothing) {
  const Skeleton s = arm();
  const Pose p = rest_pose(s);
  const Pose longer = rest_pose(arm_with_extra_joint());
  Transform out[5];
  for (int c = 0; c < 3; ++c) {
    fill_marker(out);
    ForwardKinematicsJob job{.skeleton = &s, .pose = p.ref(), .output = out};
    if (c == 0) job.output = std::span<Transform>(out).first(3);
    if (c == 1) job.pose = longer.ref();
    if (c == 2) job.pose.translations = longer.ref().translations;
    EXPECT_FALSE(job.Validate()) << "case " << c;
    EXPECT_FALSE(job.Run()) << "case " << c;
    expect_marker(out);
  }
  // More room than #J is fine; only the first #J are written.
  fill_marker(out);
  const ForwardKinematicsJob job{.skeleton = &s, .pose = p.ref(), .output = out};
  EXPECT_TRUE(job.Run());
  expect_near(out[3].translation, {9, 10, 0});
  expect_marker(std::span<const Transform>(out).subspan(4));
}

TEST(ForwardKinematics, NonFiniteInputRunsNothing) {
  const Skeleton s = arm();
  for (int joint = 0; joint < 4; ++joint) {
    for (int which = 0; which < 2; ++which) {
      Pose p = rest_pose(s);
      if (which == 0)
        p.rotations[static_cast<std::size_t>(joint)] = Quat{NAN, 0, 0, 0};
      else
        p.translations[static_cast<std::size_t>(joint)] = {0, 0, INFINITY};
      Transform out[4];
      fill_marker(out);
      const ForwardKinematicsJob job{.skeleton = &s, .pose = p.ref(), .output = out};
      EXPECT_FALSE(job.Validate()) << "joint " << joint;
      EXPECT_FALSE(job.Run()) << "joint " << joint;
      expect_marker(out);
      EXPECT_THROW(forward_kinematics(s, p.ref()), troupe::base::Error);
    }
  }
}

TEST(ForwardKinematics, ClipPositionsAreFrameMajor) {
  Clip c;
  c.skeleton = arm();
  c.resize(2);
  c.translation(1, 0) = {0, 0, 3};
  const auto pos = joint_positions(c);
  ASSERT_EQ(pos.size(), 8u);
  expect_near(pos[3], {9, 10, 0});
  expect_near(pos[4 + 3], {9, 10, 3});
}

TEST(Skeleton, RejectsParentsOutOfOrder) {
  Skeleton s;
  EXPECT_THROW(s.add_joint({"child", 0, {}, {}}), troupe::base::Error);
  s.add_joint({"root", -1, {}, {}});
  EXPECT_THROW(s.add_joint({"bad", 1, {}, {}}), troupe::base::Error);  // parent not defined yet
  EXPECT_THROW(s.add_joint({"second_root", -1, {}, {}}), troupe::base::Error);
  EXPECT_THROW(s.add_end_site({3, {}}), troupe::base::Error);
  s.add_joint({"ok", 0, {}, {Channel::Zrotation}});
  EXPECT_EQ(s.find("ok"), 1);
  EXPECT_EQ(s.find("missing"), -1);
  EXPECT_EQ(s.channel_count(), 1);
  EXPECT_EQ(s.children(0), std::vector<int>{1});
}
