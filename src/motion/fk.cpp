#include "motion/fk.h"

#include <algorithm>
#include <cmath>

namespace troupe::motion {

bool ForwardKinematicsJob::Validate() const {
  return skeleton != nullptr && output != nullptr && pose.rotations != nullptr &&
         pose.translations != nullptr && pose.joint_count == skeleton->joint_count() &&
         output_size >= skeleton->joint_count();
}

bool ForwardKinematicsJob::Run() const {
  if (!Validate()) return false;
  const int n = skeleton->joint_count();
  for (int j = 0; j < n; ++j) {
    const Transform local{pose.rotations[j], pose.translations[j]};
    const int p = skeleton->joint(j).parent;
    output[j] = p < 0 ? local : output[p] * local;
  }
  return true;
}

std::vector<Transform> forward_kinematics(const Skeleton& skeleton, const PoseRef& pose) {
  std::vector<Transform> out(static_cast<std::size_t>(skeleton.joint_count()));
  ForwardKinematicsJob job;
  job.skeleton = &skeleton;
  job.pose = pose;
  job.output = out.data();
  job.output_size = static_cast<int>(out.size());
  if (!job.Run()) out.clear();
  return out;
}

std::vector<Vec3> joint_positions(const Clip& clip) {
  const int J = clip.joint_count();
  std::vector<Vec3> out(static_cast<std::size_t>(clip.frame_count()) * static_cast<std::size_t>(J));
  std::vector<Transform> globals(static_cast<std::size_t>(J));
  ForwardKinematicsJob job;
  job.skeleton = &clip.skeleton;
  job.output = globals.data();
  job.output_size = J;
  for (int f = 0; f < clip.frame_count(); ++f) {
    job.pose = clip.pose(f);
    job.Run();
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
  for (const auto& e : skeleton.end_sites())
    out.push_back(globals[static_cast<std::size_t>(e.parent)].apply(e.offset));
  return out;
}

}  // namespace troupe::motion
