#include "motion/clip.h"

#include <string>

#include "base/error.h"

namespace troupe::motion {

Pose rest_pose(const Skeleton& skeleton) {
  Pose p;
  p.rotations.assign(static_cast<std::size_t>(skeleton.joint_count()), Quat::identity());
  p.translations.reserve(static_cast<std::size_t>(skeleton.joint_count()));
  for (const auto& j : skeleton.joints()) p.translations.push_back(j.offset);
  return p;
}

void Clip::resize(int frames) {
  const int old = frame_count();
  const std::size_t n = static_cast<std::size_t>(frames) * static_cast<std::size_t>(joint_count());
  rotations.resize(n, Quat::identity());
  translations.resize(n);
  for (int f = old; f < frames; ++f)
    for (int j = 0; j < joint_count(); ++j) translation(f, j) = skeleton.joint(j).offset;
}

void Clip::append(const PoseRef& pose) {
  if (pose.translations.size() != pose.rotations.size())
    throw base::Error("clip: appended pose has " + std::to_string(pose.rotations.size()) + " rotations and " +
                      std::to_string(pose.translations.size()) + " translations");
  if (pose.joint_count() != joint_count())
    throw base::Error("clip: appended pose has " + std::to_string(pose.joint_count()) + " joints, expected " +
                      std::to_string(joint_count()));
  rotations.insert(rotations.end(), pose.rotations.begin(), pose.rotations.end());
  translations.insert(translations.end(), pose.translations.begin(), pose.translations.end());
}

Clip slice(const Clip& clip, int first, int last) {
  if (first < 0 || last > clip.frame_count() || first >= last)
    throw base::Error("slice: frames [" + std::to_string(first) + ", " + std::to_string(last) +
                      ") are not a non-empty range inside the clip's " + std::to_string(clip.frame_count()) +
                      " frames");
  Clip out;
  out.skeleton = clip.skeleton;
  out.frame_time = clip.frame_time;
  const std::size_t J = static_cast<std::size_t>(clip.joint_count());
  out.rotations.assign(clip.rotations.begin() + static_cast<long>(first * J),
                       clip.rotations.begin() + static_cast<long>(last * J));
  out.translations.assign(clip.translations.begin() + static_cast<long>(first * J),
                          clip.translations.begin() + static_cast<long>(last * J));
  return out;
}

}  // namespace troupe::motion
