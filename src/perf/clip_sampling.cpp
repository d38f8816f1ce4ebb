#include "perf/clip_sampling.h"

#include "perf/database_build.h"

#include <algorithm>

#include "base/math.h"
#include "motion/fk.h"
#include "perf/motion_database.h"

namespace troupe::perf {

motion::Clip subsample_clip(const motion::Clip& c, int count, int& stride) {
  const int F = c.frame_count();
  stride = std::max(1, F / count);
  const int used = std::min(count, (F + stride - 1) / stride);
  const int first = (F - ((used - 1) * stride + 1)) / 2;  // centred in the clip
  motion::Clip out;
  out.skeleton = c.skeleton;
  out.frame_time = c.frame_time * stride;
  for (int i = 0; i < used; ++i) out.append(c.pose(first + i * stride));
  return out;
}

std::vector<SiteKinematics> clip_kinematics(const std::vector<motion::Clip>& clips,
                                            const std::vector<int>& site_joints) {
  const auto n = site_joints.size();
  std::vector<SiteKinematics> out, k(n);
  std::vector<motion::Transform> sites(n);
  KinematicsTracker tracker;
  for (const auto& c : clips) {
    tracker.reset(static_cast<int>(n));
    for (int f = 0; f < c.frame_count(); ++f) {
      const auto g = motion::forward_kinematics(c.skeleton, c.pose(f));
      site_transforms(site_joints, g, sites.data());
      if (tracker.update(sites.data(), c.frame_time, k.data()) >= 3) out.insert(out.end(), k.begin(), k.end());
    }
  }
  return out;
}

std::vector<int> joints_below(const motion::Skeleton& sk, int pelvis) {
  std::vector<int> out;
  for (int j = 0; j < sk.joint_count(); ++j) {
    if (j == pelvis) continue;
    for (int p = sk.joint(j).parent; p >= 0; p = sk.joint(p).parent)
      if (p == pelvis) {
        out.push_back(j);
        break;
      }
  }
  return out;
}

double mean_angle_deg(const motion::Quat* a, const motion::Quat* b, const std::vector<int>& joints) {
  double s = 0;
  for (int j : joints) s += motion::geodesic_angle(a[j], b[j]);
  return joints.empty() ? 0 : s / static_cast<double>(joints.size()) * 180.0 / base::kPi;
}

}  // namespace troupe::perf
