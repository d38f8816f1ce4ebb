// Forward kinematics: local pose → global joint transforms.
//
//   global[root] = (rotation[root], translation[root])
//   global[j]    = global[parent(j)] · (rotation[j], translation[j])
//
// The per-frame entry point is ForwardKinematicsJob (ozz style: explicit
// inputs and outputs, Validate() then Run(), no allocation). The helpers below
// allocate and are meant for offline work over whole clips.
#pragma once

#include <span>
#include <vector>

#include "motion/clip.h"
#include "motion/skeleton.h"
#include "motion/vec.h"

namespace troupe::motion {

struct ForwardKinematicsJob {
  const Skeleton* skeleton = nullptr;  // input: topologically ordered joints
  PoseRef pose;                        // input: #J local rotations (unit) and #J translations (data units)
  std::span<Transform> output;         // output: ≥ #J global transforms (rotation, data units); the first #J written

  // A skeleton, #J finite rotations and translations, at least #J outputs.
  bool Validate() const;
  // Returns false (and writes nothing) when Validate() fails.
  bool Run() const;
};

// Throws base::Error when the job would not validate.
std::vector<Transform> forward_kinematics(const Skeleton& skeleton, const PoseRef& pose);

// Global joint positions of every frame: #F·#J, frame-major, data units.
// Throws base::Error for a frame that is not finite.
std::vector<Vec3> joint_positions(const Clip& clip);

// Largest distance between corresponding joint positions of two clips over
// all frames (data units); +∞ when their joint or frame counts differ. The
// measure of every round-trip check.
double max_joint_distance(const Clip& a, const Clip& b);

// Global positions of the skeleton's end sites (#E) given its joints' global
// transforms.
std::vector<Vec3> end_site_positions(const Skeleton& skeleton, const std::vector<Transform>& globals);

}  // namespace troupe::motion
