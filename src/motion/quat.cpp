#include "motion/quat.h"

#include <algorithm>
#include <cmath>

namespace troupe::motion {

Quat quat_exp(const Vec3& v) {
  const double theta = norm(v);
  if (theta < 1e-12) return normalized(Quat{1.0, v.x, v.y, v.z});
  const double s = std::sin(theta) / theta;
  return {std::cos(theta), v.x * s, v.y * s, v.z * s};
}

Vec3 quat_log(const Quat& q_in) {
  const Quat q = q_in.w < 0 ? -q_in : q_in;
  const double vn = norm(q.vec());
  if (vn < 1e-12) return q.vec();
  const double theta = std::atan2(vn, q.w);  // in [0, π/2] since w ≥ 0
  return q.vec() * (theta / vn);
}

Quat quat_from_axis_angle(const Vec3& axis, double angle) {
  const double n = norm(axis);
  if (n == 0) return Quat::identity();
  return quat_exp(axis * (0.5 * angle / n));
}

Quat slerp(const Quat& a, const Quat& b_in, double t) {
  const Quat b = align_hemisphere(b_in, a);
  const double c = std::clamp(dot(a, b), -1.0, 1.0);
  if (c > 1.0 - 1e-10) return normalized(a * (1.0 - t) + b * t);
  const double theta = std::acos(c);
  const double s = std::sin(theta);
  return a * (std::sin((1.0 - t) * theta) / s) + b * (std::sin(t * theta) / s);
}

void align_hemisphere_sequence(Quat* quats, std::size_t count, std::size_t stride) {
  for (std::size_t i = 1; i < count; ++i)
    quats[i * stride] = align_hemisphere(quats[i * stride], quats[(i - 1) * stride]);
}

double geodesic_angle(const Quat& a, const Quat& b) {
  // 2·atan2(|vec(a⁻¹b)|, |w(a⁻¹b)|) is accurate for small and large angles.
  const Quat d = conjugate(a) * b;
  return 2.0 * std::atan2(norm(d.vec()), std::fabs(d.w));
}

Mat3 quat_to_matrix(const Quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  Mat3 r;
  r.m[0][0] = 1 - 2 * (y * y + z * z);
  r.m[0][1] = 2 * (x * y - w * z);
  r.m[0][2] = 2 * (x * z + w * y);
  r.m[1][0] = 2 * (x * y + w * z);
  r.m[1][1] = 1 - 2 * (x * x + z * z);
  r.m[1][2] = 2 * (y * z - w * x);
  r.m[2][0] = 2 * (x * z - w * y);
  r.m[2][1] = 2 * (y * z + w * x);
  r.m[2][2] = 1 - 2 * (x * x + y * y);
  return r;
}

Quat quat_from_matrix(const Mat3& r) {
  const auto& m = r.m;
  const double tr = m[0][0] + m[1][1] + m[2][2];
  Quat q;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2;
    q = {(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  } else if (m[1][1] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2;
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s};
  } else {
    const double s = std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2;
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s};
  }
  q = normalized(q);
  return q.w < 0 ? -q : q;
}

}  // namespace troupe::motion
