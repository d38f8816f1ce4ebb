// The body frame (thesis §3.4.1): origin on the ground under the anchor
// sensor's joint (the layout's first sensor: the pelvis in the default
// layout), rotated by that joint's heading (its twist about the vertical Y
// axis), so that a pose matches wherever the performer stands and whichever
// way they face. For a hand the heading is its yaw, which is less steady
// than the pelvis's: it is undefined when the joint's Y axis points straight
// down (heading_of).
#pragma once

#include "motion/vec.h"

namespace troupe::perf {

struct BodyFrame {
  motion::Vec3 origin;   // (anchor.x, 0, anchor.z), cm
  motion::Quat heading;  // rotation about +Y

  motion::Vec3 to_body(const motion::Vec3& world) const {
    return motion::rotate(motion::conjugate(heading), world - origin);
  }
  motion::Vec3 direction_to_body(const motion::Vec3& world) const {
    return motion::rotate(motion::conjugate(heading), world);
  }
  motion::Quat to_body(const motion::Quat& world) const { return motion::conjugate(heading) * world; }
  motion::Vec3 to_world(const motion::Vec3& body) const { return motion::rotate(heading, body) + origin; }
  motion::Quat to_world(const motion::Quat& body) const { return heading * body; }
};

// The twist of q about +Y (swing-twist decomposition q = twist·swing); the
// identity when q has no defined twist (a half turn about a horizontal axis).
motion::Quat heading_of(const motion::Quat& q);

// From the anchor joint's global position (cm) and rotation.
BodyFrame body_frame(const motion::Vec3& anchor_position, const motion::Quat& anchor_orientation);

}  // namespace troupe::perf
