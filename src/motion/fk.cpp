#include "motion/fk.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/error.h"

namespace troupe::motion {

bool ForwardKinematicsJob::Validate() const {
  if (skeleton == nullptr) return false;
  const auto n = static_cast<std::size_t>(skeleton->joint_count());
  if (pose.rotations.size() != n || pose.translations.size() != n || output.size() < n) return false;
  for (std::size_t j = 0; j < n; ++j)
    if (!is_finite(pose.rotations[j]) || !is_finite(pose.translations[j])) return false;
  return true;
}

bool ForwardKinematicsJob::Run() const {
  if (!Validate()) return false;
  const int n = skeleton->joint_count();
  for (int j = 0; j < n; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const Transform local{pose.rotations[u], pose.translations[u]};
    const int p = skeleton->joint(j).parent;
    output[u] = p < 0 ? local : output[static_cast<std::size_t>(p)] * local;
  }
  return true;
}

std::vector<Transform> forward_kinematics(const Skeleton& skeleton, const PoseRef& pose) {
  std::vector<Transform> out(static_cast<std::size_t>(skeleton.joint_count()));
  ForwardKinematicsJob job;
  job.skeleton = &skeleton;
  job.pose = pose;
  job.output = out;
  if (!job.Run())
    throw base::Error("forward kinematics: a pose of " + std::to_string(pose.rotations.size()) + " rotations and " +
                      std::to_string(pose.translations.size()) + " translations for a skeleton of " +
                      std::to_string(skeleton.joint_count()) + " joints, or not finite");
  return out;
}

std::vector<Vec3> joint_positions(const Clip& clip) {
  const int J = clip.joint_count();
  std::vector<Vec3> out(static_cast<std::size_t>(clip.frame_count()) * static_cast<std::size_t>(J));
  std::vector<Transform> globals(static_cast<std::size_t>(J));
  ForwardKinematicsJob job;
  job.skeleton = &clip.skeleton;
  job.output = globals;
  for (int f = 0; f < clip.frame_count(); ++f) {
    job.pose = clip.pose(f);
    if (!job.Run()) throw base::Error("joint positions: frame " + std::to_string(f) + " is not finite");
    for (int j = 0; j < J; ++j)
      out[static_cast<std::size_t>(f) * static_cast<std::size_t>(J) + static_cast<std::size_t>(j)] =
          globals[static_cast<std::size_t>(j)].translation;
  }
  return out;
}

double max_joint_distance(const Clip& a, const Clip& b) {
  if (a.joint_count() != b.joint_count() || a.frame_count() != b.frame_count()) return INFINITY;
  const auto pa = joint_positions(a), pb = joint_positions(b);
  double worst = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, distance(pa[i], pb[i]));
  return worst;
}

std::vector<Vec3> end_site_positions(const Skeleton& skeleton, const std::vector<Transform>& globals) {
  std::vector<Vec3> out;
  out.reserve(skeleton.end_sites().size());
  for (const auto& e : skeleton.end_sites()) out.push_back(globals[static_cast<std::size_t>(e.parent)].apply(e.offset));
  return out;
}

}  // namespace troupe::motion
