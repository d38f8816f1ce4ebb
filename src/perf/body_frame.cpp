#include "perf/body_frame.h"

#include <cmath>

namespace troupe::perf {

motion::Quat heading_of(const motion::Quat& q) {
  const double n = std::hypot(q.w, q.y);
  if (n < 1e-9) return motion::Quat::identity();
  return {q.w / n, 0, q.y / n, 0};
}

BodyFrame body_frame(const motion::Vec3& pelvis_position, const motion::Quat& pelvis_orientation) {
  return {{pelvis_position.x, 0, pelvis_position.z}, heading_of(pelvis_orientation)};
}

}  // namespace troupe::perf
