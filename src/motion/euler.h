// Euler angles ↔ quaternions for every BVH rotation order.
//
// A BVH joint lists its rotation channels in order, e.g. "Zrotation
// Xrotation Yrotation"; the joint's rotation is the product of the axis
// rotations in that order, R = R_Z(a0)·R_X(a1)·R_Y(a2) (column vectors), so
// the last-listed axis acts first on a vector. This header uses exactly that
// convention for all six Tait–Bryan orders.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "motion/vec.h"

namespace troupe::motion {

enum class Axis : unsigned char { x = 0, y = 1, z = 2 };

// Three distinct axes in the order they are multiplied.
using RotationOrder = std::array<Axis, 3>;

// All six Tait–Bryan orders, XYZ … ZYX.
const std::array<RotationOrder, 6>& all_rotation_orders();
// "XYZ", "ZXY", …
std::string_view rotation_order_name(const RotationOrder& order);
std::optional<RotationOrder> parse_rotation_order(std::string_view name);

// R = R_axes[0](angles[0]) · … · R_axes[n-1](angles[n-1]), angles in radians.
// Any count (0 to 3) and any axes, which covers BVH channel subsets.
Quat euler_to_quat(const double* angles, const Axis* axes, int count);
inline Quat euler_to_quat(const Vec3& angles, const RotationOrder& order) {
  const double a[3] = {angles.x, angles.y, angles.z};
  return euler_to_quat(a, order.data(), 3);
}

// Angles (radians) with euler_to_quat(angles, order) == ±q. The middle angle
// lies in [-π/2, π/2]; at gimbal lock (middle angle ±π/2) the last angle is 0.
Vec3 quat_to_euler(const Quat& q, const RotationOrder& order);

// Rotation matrix of angle (radians) about a coordinate axis.
Mat3 axis_rotation_matrix(Axis axis, double angle);

}  // namespace troupe::motion
