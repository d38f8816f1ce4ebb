// Pose and clip.
//
// A pose is, per joint, a local rotation and a local translation (in the
// parent's frame, data units). A joint's translation is its rest offset
// unless the file animates it (position channels); the root's translation is
// the root position. A clip is a skeleton, a frame time and F poses stored
// flat: joint j of frame f is at index f·J + j.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "motion/skeleton.h"
#include "motion/vec.h"

namespace troupe::motion {

// Read-only view of one pose: J rotations and J translations.
struct PoseRef {
  std::span<const Quat> rotations;     // #J local rotations (unit)
  std::span<const Vec3> translations;  // #J local translations, data units

  int joint_count() const { return static_cast<int>(rotations.size()); }
};

// An owning pose.
struct Pose {
  std::vector<Quat> rotations;     // #J local rotations
  std::vector<Vec3> translations;  // #J local translations, data units

  PoseRef ref() const { return {rotations, translations}; }
};

// The rest pose of a skeleton: identity rotations, translations = offsets.
Pose rest_pose(const Skeleton& skeleton);

struct Clip {
  Skeleton skeleton;
  double frame_time = 1.0 / 30.0;  // seconds per frame
  std::vector<Quat> rotations;     // #F·#J local rotations, frame-major
  std::vector<Vec3> translations;  // #F·#J local translations, data units

  int joint_count() const { return skeleton.joint_count(); }
  int frame_count() const {
    return joint_count() == 0 ? 0 : static_cast<int>(rotations.size() / static_cast<std::size_t>(joint_count()));
  }
  double fps() const { return 1.0 / frame_time; }
  // Seconds from the first to the last frame.
  double duration() const { return frame_count() > 1 ? (frame_count() - 1) * frame_time : 0.0; }

  PoseRef pose(int frame) const {
    const std::size_t o = static_cast<std::size_t>(frame) * static_cast<std::size_t>(joint_count());
    const auto n = static_cast<std::size_t>(joint_count());
    return {std::span<const Quat>(rotations).subspan(o, n), std::span<const Vec3>(translations).subspan(o, n)};
  }
  Quat& rotation(int frame, int joint) { return rotations[index(frame, joint)]; }
  Vec3& translation(int frame, int joint) { return translations[index(frame, joint)]; }
  const Quat& rotation(int frame, int joint) const { return rotations[index(frame, joint)]; }
  const Vec3& translation(int frame, int joint) const { return translations[index(frame, joint)]; }

  // Sets the number of frames, new frames hold the rest pose.
  void resize(int frames);
  void append(const PoseRef& pose);

 private:
  std::size_t index(int frame, int joint) const {
    return static_cast<std::size_t>(frame) * static_cast<std::size_t>(joint_count()) + static_cast<std::size_t>(joint);
  }
};

// Frames [first, last) of a clip. Throws Error when the range is empty or
// outside the clip.
Clip slice(const Clip& clip, int first, int last);

}  // namespace troupe::motion
