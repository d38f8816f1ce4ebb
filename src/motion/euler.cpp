#include "motion/euler.h"

#include <algorithm>
#include <cmath>

#include "motion/quat.h"

namespace troupe::motion {

const std::array<RotationOrder, 6>& all_rotation_orders() {
  static const std::array<RotationOrder, 6> orders = {{
      {Axis::x, Axis::y, Axis::z},
      {Axis::x, Axis::z, Axis::y},
      {Axis::y, Axis::x, Axis::z},
      {Axis::y, Axis::z, Axis::x},
      {Axis::z, Axis::x, Axis::y},
      {Axis::z, Axis::y, Axis::x},
  }};
  return orders;
}

std::string_view rotation_order_name(const RotationOrder& order) {
  static const char* const names[6] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  const auto& all = all_rotation_orders();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i] == order) return names[i];
  return "invalid";
}

std::optional<RotationOrder> parse_rotation_order(std::string_view name) {
  for (const auto& order : all_rotation_orders())
    if (rotation_order_name(order) == name) return order;
  return std::nullopt;
}

Quat euler_to_quat(const double* angles, const Axis* axes, int count) {
  Quat q;
  for (int i = 0; i < count; ++i) {
    const double h = 0.5 * angles[i];
    const double s = std::sin(h), c = std::cos(h);
    Quat r{c, 0, 0, 0};
    switch (axes[i]) {
      case Axis::x:
        r.x = s;
        break;
      case Axis::y:
        r.y = s;
        break;
      case Axis::z:
        r.z = s;
        break;
    }
    q = q * r;
  }
  return q;
}

Vec3 quat_to_euler(const Quat& q, const RotationOrder& order) {
  // R = R_i(a)·R_j(b)·R_k(c). With s = +1 for cyclic (i,j,k) and −1 otherwise:
  //   R[i][k] = s·sin b,  R[j][k] = −s·sin a·cos b,  R[k][k] = cos a·cos b,
  //   R[i][j] = −s·cos b·sin c,  R[i][i] = cos b·cos c.
  const int i = static_cast<int>(order[0]);
  const int j = static_cast<int>(order[1]);
  const int k = static_cast<int>(order[2]);
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const Mat3 r = quat_to_matrix(normalized(q));
  const auto& m = r.m;
  const double cos_b = std::hypot(m[i][i], m[i][j]);
  const double b = std::atan2(s * m[i][k], cos_b);
  double a, c;
  if (cos_b > 1e-9) {
    a = std::atan2(-s * m[j][k], m[k][k]);
    c = std::atan2(-s * m[i][j], m[i][i]);
  } else {
    // Gimbal lock: only a ± c is determined; put it all in a (c = 0).
    // With c = 0: R[k][j] = s·sin a·… and R[j][j] = cos a.
    c = 0.0;
    a = std::atan2(s * m[k][j], m[j][j]);
  }
  return {a, b, c};
}

Mat3 axis_rotation_matrix(Axis axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 r;
  switch (axis) {
    case Axis::x:
      r.m[1][1] = c;
      r.m[1][2] = -s;
      r.m[2][1] = s;
      r.m[2][2] = c;
      break;
    case Axis::y:
      r.m[0][0] = c;
      r.m[0][2] = s;
      r.m[2][0] = -s;
      r.m[2][2] = c;
      break;
    case Axis::z:
      r.m[0][0] = c;
      r.m[0][1] = -s;
      r.m[1][0] = s;
      r.m[1][1] = c;
      break;
  }
  return r;
}

}  // namespace troupe::motion
