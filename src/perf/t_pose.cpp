#include "perf/t_pose.h"

#include <cmath>
#include <string>

#include "base/error.h"
#include "base/text.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"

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

}  // namespace troupe::perf
