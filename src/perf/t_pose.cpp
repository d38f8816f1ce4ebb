#include "perf/t_pose.h"

#include <cmath>
#include <string>

#include "base/error.h"
#include "base/math.h"
#include "base/text.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"
#include "perf/sensor_layout.h"

namespace troupe::perf {

using motion::LimbIkJob;

using motion::Vec3;

motion::Pose make_t_pose(const motion::Skeleton& sk, const motion::Pose& standing, const std::vector<int>& hands) {
  motion::Pose pose = standing;
  for (int end : hands) {
    if (end < 0) continue;
    const int mid = sk.joint(end).parent;
    const int upper = mid >= 0 ? sk.joint(mid).parent : -1;
    const int base = upper >= 0 ? sk.joint(upper).parent : -1;
    if (base < 0) continue;
    const auto g = motion::forward_kinematics(sk, pose.ref());
    const Vec3 p_upper = g[static_cast<std::size_t>(upper)].translation;
    const Vec3 p_base = g[static_cast<std::size_t>(base)].translation;
    // Away from the body's centre line: from the joint above the arm
    // (clavicle / chest) to the shoulder, horizontally.
    Vec3 out{p_upper.x - p_base.x, 0, p_upper.z - p_base.z};
    const int grand = sk.joint(base).parent;
    if (motion::norm(out) < 1e-6 && grand >= 0) {
      const Vec3 p = g[static_cast<std::size_t>(grand)].translation;
      out = {p_upper.x - p.x, 0, p_upper.z - p.z};
    }
    if (motion::norm(out) < 1e-6) continue;
    out = out / motion::norm(out);
    const double reach =
        motion::distance(g[static_cast<std::size_t>(mid)].translation, p_upper) +
        motion::distance(g[static_cast<std::size_t>(end)].translation, g[static_cast<std::size_t>(mid)].translation);
    LimbIkJob job;
    job.skeleton = &sk;
    job.translations = pose.translations;
    job.upper = upper;
    job.mid = mid;
    job.end = end;
    job.target_position = p_upper + out * (reach * 0.995);  // nearly straight, never locked
    job.pole = {0, -1, 0};
    job.rotations = pose.rotations;
    if (!job.Run())
      throw base::Error("T-pose: the arm ending at joint " + base::quote_token(sk.joint(end).name) +
                        " cannot be solved (a bone shorter than 1e-9 cm or a pose that is not finite)");
  }
  return pose;
}

motion::Pose make_mounting_pose(const motion::Skeleton& sk, const motion::Pose& t_pose,
                                const std::vector<int>& site_joints) {
  motion::Pose pose = t_pose;
  const int pelvis = pelvis_joint(sk);
  constexpr double kDeg = base::kPi / 180;
  const Vec3 up{0, 1, 0};
  for (const int end : site_joints) {
    if (end < 0 || end >= sk.joint_count() || end == pelvis) continue;
    const int mid = sk.joint(end).parent;
    const int upper = mid >= 0 ? sk.joint(mid).parent : -1;
    if (upper < 0 || mid == pelvis || upper == pelvis || sk.joint(upper).parent < 0) continue;
    const auto g = motion::forward_kinematics(sk, pose.ref());
    const auto at = [&](int j) { return g[static_cast<std::size_t>(j)]; };
    const Vec3 p_upper = at(upper).translation, p_end = at(end).translation;
    const Vec3 limb = p_end - p_upper;
    const double length = motion::norm(limb);
    if (length < 1e-9) continue;
    const bool above_pelvis = pelvis >= 0 && p_upper.y > at(pelvis).translation.y;
    motion::Quat turn;
    if (above_pelvis && std::fabs(limb.y) < 0.5 * length) {
      // An arm (out sideways in the T-pose): about the horizontal axis across
      // it, so that the hand goes down.
      const Vec3 arm{limb.x, 0, limb.z};
      turn = motion::quat_from_axis_angle(motion::cross(up, arm / motion::norm(arm)), kMountingArmDeg * kDeg);
    } else if (!above_pelvis && std::fabs(limb.y) > 0.7 * length) {
      // A leg (standing): about the vertical, the toes (the end joint's first child) away
      // from the body's centre line (the pelvis).
      double sign = 1;
      for (int c = 0; c < sk.joint_count(); ++c)
        if (sk.joint(c).parent == end) {
          const Vec3 toe = at(c).translation - p_end;
          const Vec3 side = pelvis >= 0 ? p_end - at(pelvis).translation : Vec3{};
          const Vec3 swing = motion::cross(up, Vec3{toe.x, 0, toe.z});
          if (swing.x * side.x + swing.z * side.z < 0) sign = -1;
          break;
        }
      turn = motion::quat_from_axis_angle(up, sign * kMountingLegDeg * kDeg);
    } else {
      continue;  // a head or neck chain, or a limb in no pose the T-pose gives
    }
    // The upper joint's new global rotation turn·G, as a local one.
    const motion::Quat parent = at(sk.joint(upper).parent).rotation;
    pose.rotations[static_cast<std::size_t>(upper)] =
        motion::normalized(motion::conjugate(parent) * turn * at(upper).rotation);
  }
  return pose;
}

std::vector<motion::Transform> hold_targets(const motion::Skeleton& sk, const motion::Pose& pose,
                                            const std::vector<int>& site_joints) {
  const auto g = motion::forward_kinematics(sk, pose.ref());
  std::vector<motion::Transform> out;
  for (const int j : site_joints) out.push_back(g[static_cast<std::size_t>(j)]);
  return out;
}

}  // namespace troupe::perf
