#include "perf/body_frame.h"

#include <cmath>

namespace troupe::perf {

motion::Quat heading_of(const motion::Quat& q) {
  const double n = std::hypot(q.w, q.y);
  if (n < 1e-9) return motion::Quat::identity();
  return {q.w / n, 0, q.y / n, 0};
}

BodyFrame body_frame(const motion::Vec3& anchor_position, const motion::Quat& anchor_orientation) {
  return {{anchor_position.x, 0, anchor_position.z}, heading_of(anchor_orientation)};
}

}  // namespace troupe::perf
