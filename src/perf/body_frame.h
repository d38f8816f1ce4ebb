// The body frame (DESIGN §4 step 2): origin on the ground under the pelvis,
// rotated by the pelvis's heading (its twist about the vertical Y axis), so
// that a pose matches wherever the performer stands and whichever way they
// face.
#pragma once

#include "motion/vec.h"

namespace troupe::perf {

struct BodyFrame {
  motion::Vec3 origin;   // (pelvis.x, 0, pelvis.z), cm
  motion::Quat heading;  // rotation about +Y

  motion::Vec3 to_body(const motion::Vec3& world) const { return motion::rotate(motion::conjugate(heading), world - origin); }
  motion::Vec3 direction_to_body(const motion::Vec3& world) const { return motion::rotate(motion::conjugate(heading), world); }
  motion::Quat to_body(const motion::Quat& world) const { return motion::conjugate(heading) * world; }
  motion::Vec3 to_world(const motion::Vec3& body) const { return motion::rotate(heading, body) + origin; }
  motion::Quat to_world(const motion::Quat& body) const { return heading * body; }
};

// The twist of q about +Y (swing-twist decomposition q = twist·swing); the
// identity when q has no defined twist (a half turn about a horizontal axis).
motion::Quat heading_of(const motion::Quat& q);

BodyFrame body_frame(const motion::Vec3& pelvis_position, const motion::Quat& pelvis_orientation);

}  // namespace troupe::perf
