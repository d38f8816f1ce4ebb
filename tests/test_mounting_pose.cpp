// The mounting pose (perf/t_pose.h): from a T-pose, the arms with a sensor
// at the hand are lowered by 80°, the legs with a sensor at the ankle turned
// 30° about the vertical, toes out; everything else keeps the T-pose.
#include <gtest/gtest.h>

#include <cmath>

#include "base/math.h"
#include "motion/clip.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "perf/t_pose.h"
#include "test_support_humanoid.h"

using namespace troupe;
using motion::Vec3;

namespace {

int joint(const motion::Skeleton& s, const char* name) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.joint(j).name == name) return j;
  return -1;
}

double degrees_below_horizontal(const Vec3& d) { return std::atan2(-d.y, std::hypot(d.x, d.z)) * base::kDegPerRad; }

}  // namespace

TEST(MountingPose, LowersTheArmsAndTurnsTheToesOut) {
  const motion::Skeleton s = test::body();
  const motion::Pose t_pose = motion::rest_pose(s);
  const std::vector<int> sites = {joint(s, "Hips"), joint(s, "Hand_L"), joint(s, "Hand_R"), joint(s, "Foot_L"),
                                  joint(s, "Foot_R")};
  const motion::Pose pose = perf::make_mounting_pose(s, t_pose, sites);
  const auto g = motion::forward_kinematics(s, pose.ref());
  const auto at = [&](const char* name) { return g[static_cast<std::size_t>(joint(s, name))]; };
  for (const char* side : {"_L", "_R"}) {
    const std::string u = std::string("UpperArm") + side, h = std::string("Hand") + side;
    const Vec3 arm = at(h.c_str()).translation - at(u.c_str()).translation;
    EXPECT_NEAR(degrees_below_horizontal(arm), perf::kMountingArmDeg, 1e-9) << side;
    // Still out sideways, in the plane of the T-pose's arms.
    EXPECT_NEAR(arm.z, 0, 1e-9) << side;
    EXPECT_GT(arm.x * (side[1] == 'L' ? 1 : -1), 0) << side;
    // The toes point away from the centre line, 30° off forward.
    const std::string f = std::string("Foot") + side, t = std::string("Toes") + side;
    const Vec3 toe = at(t.c_str()).translation - at(f.c_str()).translation;
    const double out_deg = std::atan2(toe.x * (side[1] == 'L' ? 1 : -1), toe.z) * base::kDegPerRad;
    EXPECT_NEAR(out_deg, perf::kMountingLegDeg, 1e-9) << side;
    // The leg is vertical: turning it leaves the ankle where it was.
    const auto rest = motion::forward_kinematics(s, t_pose.ref());
    EXPECT_NEAR(
        motion::distance(at(f.c_str()).translation, rest[static_cast<std::size_t>(joint(s, f.c_str()))].translation), 0,
        1e-9);
  }
  // The pelvis, spine and head keep the T-pose.
  for (const char* name : {"Hips", "Spine", "Chest", "Head"})
    EXPECT_LT(motion::geodesic_angle(pose.rotations[static_cast<std::size_t>(joint(s, name))],
                                     t_pose.rotations[static_cast<std::size_t>(joint(s, name))]),
              1e-12)
        << name;
}

TEST(MountingPose, LeavesLimbsWithoutASensorAsTheyAre) {
  const motion::Skeleton s = test::body();
  const motion::Pose t_pose = motion::rest_pose(s);
  // Only the left hand carries a sensor (with the head).
  const motion::Pose pose = perf::make_mounting_pose(s, t_pose, {joint(s, "Head"), joint(s, "Hand_L")});
  for (const char* name : {"UpperArm_R", "UpperLeg_L", "UpperLeg_R", "Neck", "Chest"})
    EXPECT_LT(motion::geodesic_angle(pose.rotations[static_cast<std::size_t>(joint(s, name))],
                                     t_pose.rotations[static_cast<std::size_t>(joint(s, name))]),
              1e-12)
        << name;
  EXPECT_GT(motion::geodesic_angle(pose.rotations[static_cast<std::size_t>(joint(s, "UpperArm_L"))],
                                   t_pose.rotations[static_cast<std::size_t>(joint(s, "UpperArm_L"))]),
            0.5);
}
