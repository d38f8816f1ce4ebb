// Euler ↔ quaternion for all six orders, against rotation matrices built
// independently from the axis matrices.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "motion/euler.h"
#include "motion/quat.h"

using namespace troupe::motion;

namespace {

constexpr double kPi = 3.14159265358979323846;

Mat3 matrix_of(const Vec3& angles, const RotationOrder& o) {
  return axis_rotation_matrix(o[0], angles.x) * axis_rotation_matrix(o[1], angles.y) *
         axis_rotation_matrix(o[2], angles.z);
}

double max_abs_diff(const Mat3& a, const Mat3& b) {
  double d = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d = std::max(d, std::fabs(a.m[i][j] - b.m[i][j]));
  return d;
}

}  // namespace

TEST(Euler, SixOrdersNamedAndParsed) {
  ASSERT_EQ(all_rotation_orders().size(), 6u);
  for (const auto& o : all_rotation_orders()) {
    const auto parsed = parse_rotation_order(rotation_order_name(o));
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(*parsed, o);
  }
  EXPECT_FALSE(parse_rotation_order("XXY").has_value());
  EXPECT_EQ(rotation_order_name({Axis::z, Axis::x, Axis::y}), "ZXY");
}

TEST(Euler, AxisMatricesRotateTheRightWay) {
  // Right-handed: +90° about Z takes x to y, about X takes y to z, about Y takes z to x.
  const Vec3 a = axis_rotation_matrix(Axis::z, kPi / 2) * Vec3{1, 0, 0};
  EXPECT_NEAR(a.y, 1, 1e-15);
  const Vec3 b = axis_rotation_matrix(Axis::x, kPi / 2) * Vec3{0, 1, 0};
  EXPECT_NEAR(b.z, 1, 1e-15);
  const Vec3 c = axis_rotation_matrix(Axis::y, kPi / 2) * Vec3{0, 0, 1};
  EXPECT_NEAR(c.x, 1, 1e-15);
}

TEST(Euler, ToQuatMatchesMatrixProductForAllOrders) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (const auto& o : all_rotation_orders()) {
    for (int i = 0; i < 300; ++i) {
      const Vec3 e{u(rng), u(rng), u(rng)};
      const Mat3 expected = matrix_of(e, o);
      EXPECT_LT(max_abs_diff(quat_to_matrix(euler_to_quat(e, o)), expected), 1e-12) << rotation_order_name(o);
    }
  }
}

TEST(Euler, FromQuatReproducesTheRotationForAllOrders) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  std::uniform_real_distribution<double> mid(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (const auto& o : all_rotation_orders()) {
    for (int i = 0; i < 300; ++i) {
      const Vec3 e{u(rng), mid(rng), u(rng)};
      const Vec3 back = quat_to_euler(euler_to_quat(e, o), o);
      // Inside the principal range the angles themselves come back.
      EXPECT_NEAR(back.x, e.x, 1e-9) << rotation_order_name(o);
      EXPECT_NEAR(back.y, e.y, 1e-9) << rotation_order_name(o);
      EXPECT_NEAR(back.z, e.z, 1e-9) << rotation_order_name(o);
      EXPECT_LT(max_abs_diff(matrix_of(back, o), matrix_of(e, o)), 1e-12);
    }
  }
}

TEST(Euler, GimbalLockStillReproducesTheRotation) {
  for (const auto& o : all_rotation_orders()) {
    for (double b : {kPi / 2, -kPi / 2}) {
      const Vec3 e{0.7, b, -0.4};
      const Vec3 back = quat_to_euler(euler_to_quat(e, o), o);
      EXPECT_TRUE(std::isfinite(back.x) && std::isfinite(back.y) && std::isfinite(back.z));
      EXPECT_NEAR(back.z, 0, 1e-12) << "last angle is zero at gimbal lock";
      EXPECT_LT(max_abs_diff(matrix_of(back, o), matrix_of(e, o)), 1e-7) << rotation_order_name(o);
    }
  }
}

TEST(Euler, ChannelSubsetsCompose) {
  // One or two axes: the product of just those rotations.
  const double a[2] = {0.3, -1.2};
  const Axis axes[2] = {Axis::y, Axis::x};
  const Mat3 expected = axis_rotation_matrix(Axis::y, 0.3) * axis_rotation_matrix(Axis::x, -1.2);
  EXPECT_LT(max_abs_diff(quat_to_matrix(euler_to_quat(a, axes, 2)), expected), 1e-12);
  const Quat none = euler_to_quat(a, axes, 0);
  EXPECT_DOUBLE_EQ(none.w, 1);
}
