// Quaternion identities of the thesis notation (docs/architecture.md, "Conventions").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "motion/quat.h"

using namespace troupe::motion;

namespace {

constexpr double kPi = 3.14159265358979323846;

Quat random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  return normalized(Quat{n(rng), n(rng), n(rng), n(rng)});
}

Vec3 random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// Same rotation (q and −q are equal as rotations).
void expect_same_rotation(const Quat& a, const Quat& b, double tol = 1e-12) {
  EXPECT_NEAR(std::fabs(dot(a, b)), 1.0, tol) << "a=(" << a.w << "," << a.x << "," << a.y << "," << a.z << ") b=("
                                              << b.w << "," << b.x << "," << b.y << "," << b.z << ")";
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(Quat, ExpOfZeroIsIdentity) {
  const Quat q = quat_exp({0, 0, 0});
  EXPECT_DOUBLE_EQ(q.w, 1);
  EXPECT_DOUBLE_EQ(q.x, 0);
}

TEST(Quat, ExpIsHalfAngleRotation) {
  // exp(θ/2·a) rotates by θ about a: 90° about z takes x to y.
  const Quat q = quat_exp({0, 0, kPi / 4});
  expect_vec_near(rotate(q, {1, 0, 0}), {0, 1, 0}, 1e-15);
  expect_same_rotation(q, quat_from_axis_angle({0, 0, 5}, kPi / 2));
}

TEST(Quat, LogInvertsExp) {
  std::mt19937 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 v = random_vec(rng, 1.5);  // norm < π/2·… within the principal branch
    if (norm(v) >= kPi / 2) continue;
    expect_vec_near(quat_log(quat_exp(v)), v, 1e-12);
  }
  // Tiny vectors keep full precision.
  expect_vec_near(quat_log(quat_exp({1e-14, -2e-14, 3e-14})), {1e-14, -2e-14, 3e-14}, 1e-26);
}

TEST(Quat, ExpInvertsLog) {
  std::mt19937 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Quat q = random_unit(rng);
    expect_same_rotation(quat_exp(quat_log(q)), q);
    EXPECT_LE(norm(quat_log(q)), kPi / 2 + 1e-12);
  }
}

TEST(Quat, OplusOminusAreInverse) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Quat q = random_unit(rng);
    const Vec3 v = random_vec(rng, 0.9);
    // (q ⊕ v) ⊖ q = v
    expect_vec_near(ominus(oplus(q, v), q), v, 1e-12);
    // q2 ⊕ (q1 ⊖ q2) = q1
    const Quat q1 = random_unit(rng);
    expect_same_rotation(oplus(q, ominus(q1, q)), q1);
  }
}

TEST(Quat, OminusOfEqualIsZero) {
  std::mt19937 rng(4);
  const Quat q = random_unit(rng);
  expect_vec_near(ominus(q, q), {0, 0, 0}, 1e-15);
  expect_vec_near(ominus(q, -q), {0, 0, 0}, 1e-15);  // −q is the same rotation
}

TEST(Quat, SlerpEndpointsAndMidpoint) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Quat a = random_unit(rng), b = random_unit(rng);
    expect_same_rotation(slerp(a, b, 0), a);
    expect_same_rotation(slerp(a, b, 1), b);
    const Quat m = slerp(a, b, 0.5);
    EXPECT_NEAR(norm(m), 1, 1e-12);
    // The midpoint is equally far from both ends, at half the angle.
    EXPECT_NEAR(geodesic_angle(a, m), geodesic_angle(m, b), 1e-9);
    EXPECT_NEAR(geodesic_angle(a, m), 0.5 * geodesic_angle(a, b), 1e-9);
  }
}

TEST(Quat, SlerpTakesTheShorterArc) {
  const Quat a = quat_from_axis_angle({0, 0, 1}, 0.1);
  const Quat b = -quat_from_axis_angle({0, 0, 1}, 0.3);  // same rotation as +, other hemisphere
  const Quat m = slerp(a, b, 0.5);
  EXPECT_NEAR(geodesic_angle(m, quat_from_axis_angle({0, 0, 1}, 0.2)), 0, 1e-12);
}

TEST(Quat, SlerpOfNearlyEqualIsStable) {
  const Quat a = quat_from_axis_angle({1, 0, 0}, 0.3);
  const Quat b = quat_from_axis_angle({1, 0, 0}, 0.3 + 1e-12);
  const Quat m = slerp(a, b, 0.5);
  EXPECT_TRUE(is_finite(m));
  expect_same_rotation(m, a);
}

TEST(Quat, HemisphereAlignment) {
  const Quat ref = quat_from_axis_angle({0, 1, 0}, 0.2);
  const Quat q = -quat_from_axis_angle({0, 1, 0}, 0.25);
  EXPECT_LT(dot(q, ref), 0);
  const Quat a = align_hemisphere(q, ref);
  EXPECT_GT(dot(a, ref), 0);
  expect_same_rotation(a, q);

  Quat seq[4] = {ref, -ref, ref, -ref};
  align_hemisphere_sequence(seq, 4);
  for (const Quat& s : seq) EXPECT_GT(dot(s, ref), 0.999);
}

TEST(Quat, MatrixRoundTrip) {
  std::mt19937 rng(6);
  for (int i = 0; i < 500; ++i) {
    const Quat q = random_unit(rng);
    const Mat3 m = quat_to_matrix(q);
    expect_same_rotation(quat_from_matrix(m), q, 1e-12);
    const Vec3 v = random_vec(rng, 10);
    expect_vec_near(m * v, rotate(q, v), 1e-12);
  }
  // The 180° cases that stress Shepperd's branches.
  for (const Vec3 axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{1, 1, 0}}) {
    const Quat q = quat_from_axis_angle(axis, kPi);
    expect_same_rotation(quat_from_matrix(quat_to_matrix(q)), q, 1e-12);
  }
}

TEST(Quat, GeodesicAngle) {
  const Quat a = quat_from_axis_angle({0, 0, 1}, 0.4);
  const Quat b = quat_from_axis_angle({0, 0, 1}, 1.1);
  EXPECT_NEAR(geodesic_angle(a, b), 0.7, 1e-14);
  EXPECT_NEAR(geodesic_angle(a, -a), 0, 1e-14);
  EXPECT_NEAR(geodesic_angle(Quat::identity(), quat_from_axis_angle({1, 0, 0}, kPi)), kPi, 1e-12);
}

TEST(Transform, ComposeAndApply) {
  const Transform a{quat_from_axis_angle({0, 0, 1}, kPi / 2), {1, 0, 0}};
  const Transform b{Quat::identity(), {0, 2, 0}};
  // (a·b)(p) = a(b(p))
  const Vec3 p{0.5, -1, 3};
  expect_vec_near((a * b).apply(p), a.apply(b.apply(p)), 1e-14);
  expect_vec_near(a.apply({1, 0, 0}), {1, 1, 0}, 1e-15);
}
