// Analytic two-bone limb IK and root placement (motion/limb_ik.h) on a
// hand-built skeleton: exact reach, bone lengths, the swivel plane, the end
// orientation, unreachable and degenerate targets, untouched joints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "motion/clip.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"
#include "motion/skeleton.h"

using namespace troupe::motion;
using troupe::motion::LimbIkJob;
using troupe::motion::LimbIkResult;

namespace {

constexpr double kPi = std::numbers::pi;
enum : int { kRoot = 0, kPelvis = 1, kUpper = 2, kMid = 3, kEnd = 4, kFinger = 5, kOther = 6 };

// root → pelvis (offset 0,90,0) → upper (10,0,0) → mid (30,0,0) → end
// (25,0,0) → finger (5,0,0); pelvis → other (−10,0,0), a joint outside the
// chain. Upper arm 30 cm, forearm 25 cm: reach 55 cm, fold 5 cm.
Skeleton limb_skeleton(double upper_length = 30, double lower_length = 25) {
  Skeleton s;
  s.add_joint({"root", -1, {0, 0, 0}, {}});
  s.add_joint({"pelvis", 0, {0, 90, 0}, {}});
  s.add_joint({"upper", 1, {10, 0, 0}, {}});
  s.add_joint({"mid", 2, {upper_length, 0, 0}, {}});
  s.add_joint({"end", 3, {lower_length, 0, 0}, {}});
  s.add_joint({"finger", 4, {5, 0, 0}, {}});
  s.add_joint({"other", 1, {-10, 0, 0}, {}});
  return s;
}

Quat random_unit_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return normalized(Quat{n(rng), n(rng), n(rng), n(rng)});
}

Vec3 random_unit_vec(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 v{n(rng), n(rng), n(rng)};
  return v / norm(v);
}

// A pose with the root and pelvis moved and turned, random rotations on
// every joint and the elbow bent by `bend` radians about a random axis.
Pose random_pose(const Skeleton& s, std::mt19937_64& rng, double bend) {
  Pose p = rest_pose(s);
  for (auto& q : p.rotations) q = random_unit_quat(rng);
  p.translations[kRoot] = {12, -3, 40};
  p.rotations[kMid] = quat_from_axis_angle(random_unit_vec(rng), bend);
  return p;
}

LimbIkJob make_job(const Skeleton& s, Pose& p, const Vec3& target, LimbIkResult* result = nullptr) {
  LimbIkJob job;
  job.skeleton = &s;
  job.rotations = p.rotations;
  job.translations = p.translations;
  job.upper = kUpper;
  job.mid = kMid;
  job.end = kEnd;
  job.target_position = target;
  job.result = result;
  return job;
}

struct Chain {
  Vec3 upper, mid, end;
  Quat end_rotation;
};
Chain chain_of(const Skeleton& s, const Pose& p) {
  const auto g = forward_kinematics(s, p.ref());
  return {g[kUpper].translation, g[kMid].translation, g[kEnd].translation, g[kEnd].rotation};
}

// Distance of point x from the line through o with direction dir.
double distance_from_line(const Vec3& x, const Vec3& o, const Vec3& dir) {
  const Vec3 u = dir / norm(dir);
  const Vec3 r = x - o;
  return norm(r - u * dot(r, u));
}

void expect_untouched(const Pose& before, const Pose& after, std::initializer_list<int> joints) {
  for (int j : joints) {
    const auto jj = static_cast<std::size_t>(j);
    EXPECT_EQ(before.rotations[jj].w, after.rotations[jj].w) << "joint " << j;
    EXPECT_EQ(before.rotations[jj].x, after.rotations[jj].x) << "joint " << j;
    EXPECT_EQ(before.rotations[jj].y, after.rotations[jj].y) << "joint " << j;
    EXPECT_EQ(before.rotations[jj].z, after.rotations[jj].z) << "joint " << j;
  }
  for (std::size_t j = 0; j < before.translations.size(); ++j) {
    EXPECT_EQ(before.translations[j].x, after.translations[j].x) << "translation " << j;
    EXPECT_EQ(before.translations[j].y, after.translations[j].y) << "translation " << j;
    EXPECT_EQ(before.translations[j].z, after.translations[j].z) << "translation " << j;
  }
}

}  // namespace

TEST(LimbIk, ReachesAHandPickedTargetInThePlane) {
  // Rest pose with the elbow bent 90° about +z: upper at (10,90,0), mid at
  // (40,90,0), end at (40,115,0). Target (50,100,0): distance √1700 = 41.23 cm.
  const Skeleton s = limb_skeleton();
  Pose p = rest_pose(s);
  p.rotations[kMid] = quat_from_axis_angle({0, 0, 1}, kPi / 2);
  const Pose before = p;
  LimbIkResult r;
  LimbIkJob job = make_job(s, p, {50, 100, 0}, &r);
  ASSERT_TRUE(job.Validate());
  ASSERT_TRUE(job.Run());
  const Chain c = chain_of(s, p);
  EXPECT_LT(distance(c.end, {50, 100, 0}), 1e-12);
  EXPECT_NEAR(c.mid.z, 0.0, 1e-12);  // stays in the z = 0 plane
  EXPECT_NEAR(distance(c.upper, c.mid), 30, 1e-12);
  EXPECT_NEAR(distance(c.mid, c.end), 25, 1e-12);
  // Law of cosines: the elbow's interior angle.
  const double inner = std::acos((30.0 * 30 + 25 * 25 - 1700) / (2.0 * 30 * 25));
  const Vec3 e1 = c.upper - c.mid, e2 = c.end - c.mid;
  EXPECT_NEAR(std::acos(dot(e1, e2) / (norm(e1) * norm(e2))), inner, 1e-12);
  // The elbow bends the same way as in the input (mid below the line).
  EXPECT_GT(cross(c.mid - c.upper, c.end - c.mid).z, 0);
  EXPECT_TRUE(r.reached);
  EXPECT_FALSE(r.used_pole);
  EXPECT_NEAR(r.reach, 55, 1e-12);
  EXPECT_NEAR(r.target_distance, std::sqrt(1700.0), 1e-12);
  EXPECT_LT(r.end_error, 1e-12);
  // Without a target orientation the end keeps its local rotation.
  expect_untouched(before, p, {kRoot, kPelvis, kEnd, kFinger, kOther});
}

TEST(LimbIk, RandomReachableTargetsAreReachedExactly) {
  const Skeleton s = limb_skeleton();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst_reach = 0, worst_length = 0, worst_angle = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Pose p = random_pose(s, rng, 0.05 + 3.0 * u01(rng));
    const Pose before = p;
    const Chain in = chain_of(s, p);
    const double softness = trial % 2 == 0 ? 1e-3 : 0.0;
    // Distance uniform over the exactly reachable range [5, 55(1 − softness)].
    const double dist = 5.0 + (50.0 - 55.0 * softness) * u01(rng);
    const Vec3 target = in.upper + random_unit_vec(rng) * dist;
    const Quat orientation = random_unit_quat(rng);
    LimbIkResult r;
    LimbIkJob job = make_job(s, p, target, &r);
    job.softness = softness;
    job.use_target_orientation = true;
    job.target_orientation = orientation;
    ASSERT_TRUE(job.Run());
    const Chain c = chain_of(s, p);
    worst_reach = std::max(worst_reach, distance(c.end, target));
    worst_length = std::max({worst_length, std::fabs(distance(c.upper, c.mid) - 30),
                             std::fabs(distance(c.mid, c.end) - 25), distance(c.upper, in.upper)});
    worst_angle = std::max(worst_angle, geodesic_angle(c.end_rotation, orientation));
    ASSERT_TRUE(r.reached);
    ASSERT_NEAR(r.end_error, distance(c.end, target), 1e-9);
    expect_untouched(before, p, {kRoot, kPelvis, kFinger, kOther});
    for (const Quat& q : p.rotations) ASSERT_NEAR(norm(q), 1.0, 1e-12);
  }
  EXPECT_LE(worst_reach, 1e-6);
  EXPECT_LE(worst_length, 1e-9);
  EXPECT_LE(worst_angle, 1e-9);
  RecordProperty("worst_end_error_cm", testing::PrintToString(worst_reach));
}

// A target in the plane of upper, mid and end keeps the mid joint in that
// plane, bent to the same side.
TEST(LimbIk, SwivelPlaneIsKept) {
  const Skeleton s = limb_skeleton();
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 1000; ++trial) {
    Pose p = random_pose(s, rng, 0.1 + 2.8 * u01(rng));
    const Chain in = chain_of(s, p);
    const Vec3 n = cross(in.mid - in.upper, in.end - in.upper);
    const Vec3 normal = n / norm(n);
    // A random direction in the plane, distance in the reachable range.
    const Vec3 e1 = (in.end - in.upper) / norm(in.end - in.upper), e2 = cross(normal, e1);
    const double phi = 2 * kPi * u01(rng);
    const Vec3 target = in.upper + (e1 * std::cos(phi) + e2 * std::sin(phi)) * (6.0 + 48.0 * u01(rng));
    LimbIkJob job = make_job(s, p, target);
    ASSERT_TRUE(job.Run());
    const Chain c = chain_of(s, p);
    EXPECT_LT(distance(c.end, target), 1e-9);
    EXPECT_LT(std::fabs(dot(c.mid - in.upper, normal)), 1e-9) << "mid joint left the plane";
    EXPECT_GT(dot(cross(c.mid - c.upper, c.end - c.upper), normal), 0) << "bend side flipped";
  }
}

TEST(LimbIk, UnreachableFarTargetsStraightenOnTheRay) {
  const Skeleton s = limb_skeleton();
  std::mt19937_64 rng(13);
  for (double factor : {1.0 + 1e-9, 1.0001, 1.01, 1.5, 3.0, 1e6}) {
    for (double softness : {0.0, 1e-3, 0.05}) {
      SCOPED_TRACE(testing::Message() << "factor " << factor << " softness " << softness);
      Pose p = random_pose(s, rng, 1.0);
      const Chain in = chain_of(s, p);
      const Vec3 dir = random_unit_vec(rng);
      const Vec3 target = in.upper + dir * (55.0 * factor);
      LimbIkResult r;
      LimbIkJob job = make_job(s, p, target, &r);
      job.softness = softness;
      ASSERT_TRUE(job.Run());
      const Chain c = chain_of(s, p);
      ASSERT_TRUE(is_finite(c.mid) && is_finite(c.end));
      EXPECT_FALSE(r.reached);
      EXPECT_LT(distance_from_line(c.end, c.upper, dir), 1e-9) << "end off the ray";
      EXPECT_GT(dot(c.end - c.upper, dir), 0) << "end on the wrong side";
      const double got = distance(c.end, c.upper);
      const double soft = softness * 55.0;
      // At most a+b; short of it by the soft zone's exponential tail only.
      EXPECT_LE(got, 55.0 + 1e-9);
      EXPECT_NEAR(got, 55.0 - soft * std::exp(-(55.0 * factor - 55.0 + soft) / std::max(soft, 1e-300)), 1e-9);
      if (factor >= 1.5 && softness <= 1e-3) {
        EXPECT_NEAR(got, 55.0, 1e-9) << "far target: full reach";
      }
      EXPECT_NEAR(r.end_error, 55.0 * factor - got, 1e-6 * factor);
    }
  }
}

TEST(LimbIk, TooCloseTargetsFoldOnTheRay) {
  const Skeleton s = limb_skeleton();
  std::mt19937_64 rng(14);
  for (double dist : {4.0, 1.0, 1e-6}) {
    Pose p = random_pose(s, rng, 1.2);
    const Chain in = chain_of(s, p);
    const Vec3 target = in.upper + random_unit_vec(rng) * dist;
    // The ray as stored: at 1e-6 cm, in.upper + dir·dist rounds the direction.
    const Vec3 dir = (target - in.upper) / norm(target - in.upper);
    LimbIkResult r;
    LimbIkJob job = make_job(s, p, target, &r);
    ASSERT_TRUE(job.Run());
    const Chain c = chain_of(s, p);
    EXPECT_FALSE(r.reached);
    EXPECT_NEAR(distance(c.end, c.upper), 5.0, 1e-9);  // |a − b|: fully folded
    EXPECT_LT(distance_from_line(c.end, c.upper, dir), 1e-9);
    EXPECT_GT(dot(c.end - c.upper, dir), 0);
    EXPECT_NEAR(distance(c.mid, c.upper), 30.0, 1e-9);
  }
}

TEST(LimbIk, TargetExactlyAtTheUpperJoint) {
  for (double lower : {25.0, 30.0}) {  // unequal and equal bones (fold 5 and 0)
    SCOPED_TRACE(testing::Message() << "lower " << lower);
    const Skeleton s = limb_skeleton(30, lower);
    std::mt19937_64 rng(15);
    for (double bend : {1.0, 0.0, kPi}) {
      Pose p = random_pose(s, rng, bend);
      const Chain in = chain_of(s, p);
      LimbIkJob job = make_job(s, p, in.upper);
      job.use_target_orientation = true;
      job.target_orientation = Quat{0, 0, 1, 0};
      ASSERT_TRUE(job.Run());
      for (const Quat& q : p.rotations) ASSERT_TRUE(is_finite(q));
      const Chain c = chain_of(s, p);
      ASSERT_TRUE(is_finite(c.mid) && is_finite(c.end));
      EXPECT_NEAR(distance(c.end, c.upper), 30.0 - lower, 1e-9);
      EXPECT_NEAR(distance(c.mid, c.upper), 30.0, 1e-9);
      EXPECT_NEAR(distance(c.mid, c.end), lower, 1e-9);
      EXPECT_LT(geodesic_angle(c.end_rotation, Quat{0, 0, 1, 0}), 1e-9);
    }
  }
}

// A straight input limb has no plane: it bends toward the pole.
TEST(LimbIk, StraightInputLimbBendsTowardThePole) {
  const Skeleton s = limb_skeleton();
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    Pose p = random_pose(s, rng, 0.0);  // mid rotation identity: straight
    if (trial % 3 == 1) p.rotations[kMid] = quat_from_axis_angle(random_unit_vec(rng), 1e-9);
    if (trial % 3 == 2) p.rotations[kMid] = quat_from_axis_angle({0, 0, 1}, kPi);  // folded flat
    const Chain in = chain_of(s, p);
    const Vec3 dir = random_unit_vec(rng);
    const Vec3 target = in.upper + dir * (6.0 + 48.0 * u01(rng));
    const Vec3 pole = random_unit_vec(rng);
    LimbIkResult r;
    LimbIkJob job = make_job(s, p, target, &r);
    job.pole = pole * 3.0;  // need not be unit
    ASSERT_TRUE(job.Run());
    const Chain c = chain_of(s, p);
    EXPECT_TRUE(r.used_pole);
    EXPECT_LT(distance(c.end, target), 1e-6);
    EXPECT_NEAR(distance(c.upper, c.mid), 30, 1e-9);
    EXPECT_NEAR(distance(c.mid, c.end), 25, 1e-9);
    // The mid joint lies in the plane of the target ray and the pole, on the pole's side.
    const Vec3 pole_perp = pole - dir * dot(pole, dir);
    const Vec3 n = cross(dir, pole_perp) / norm(cross(dir, pole_perp));
    // (1e-6: an input bent by 1e-9 rad counts as straight but is not exactly.)
    EXPECT_LT(std::fabs(dot(c.mid - c.upper, n)), 1e-6);
    EXPECT_GT(dot(c.mid - c.upper, pole_perp), 0);
  }
  // Straight and unreachable: stays straight, on the ray.
  Pose p = random_pose(s, rng, 0.0);
  const Chain in = chain_of(s, p);
  const Vec3 dir = random_unit_vec(rng);
  LimbIkJob job = make_job(s, p, in.upper + dir * 80.0);
  ASSERT_TRUE(job.Run());
  const Chain c = chain_of(s, p);
  EXPECT_LT(distance(c.end, in.upper + dir * 55.0), 1e-9);
  EXPECT_LT(distance(c.mid, in.upper + dir * 30.0), 1e-9);
  // The pole along the target ray: any bend plane, still exact.
  Pose q = random_pose(s, rng, 0.0);
  const Chain qin = chain_of(s, q);
  LimbIkJob along = make_job(s, q, qin.upper + Vec3{0, 1, 0} * 40.0);
  along.pole = {0, -2, 0};
  ASSERT_TRUE(along.Run());
  EXPECT_LT(distance(chain_of(s, q).end, qin.upper + Vec3{0, 1, 0} * 40.0), 1e-9);
}

// Near full extension the soft zone keeps the elbow from snapping: sweeping
// the target outward in small steps, the elbow angle changes by much less per
// step than with the hard clamp.
TEST(LimbIk, SofteningSmoothsFullExtension) {
  const Skeleton s = limb_skeleton();
  auto largest_step = [&](double softness) {
    Pose p = rest_pose(s);
    p.rotations[kMid] = quat_from_axis_angle({0, 0, 1}, 0.5);
    const Vec3 upper = chain_of(s, p).upper;
    double previous = -1, largest = 0;
    for (double dist = 50.0; dist <= 60.0; dist += 0.005) {
      Pose q = p;
      LimbIkJob job = make_job(s, q, upper + Vec3{1, 0, 0} * dist);
      job.softness = softness;
      EXPECT_TRUE(job.Run());
      const double elbow = geodesic_angle(q.rotations[kMid], Quat::identity());
      if (previous >= 0) largest = std::max(largest, std::fabs(elbow - previous));
      previous = elbow;
    }
    return largest;
  };
  const double hard = largest_step(0.0), soft = largest_step(1e-3);
  EXPECT_GT(hard, 0.015);  // the last step before full reach: √ singularity
  EXPECT_LT(soft, 0.5 * hard);
  RecordProperty("elbow_step_hard_rad", testing::PrintToString(hard));
  RecordProperty("elbow_step_soft_rad", testing::PrintToString(soft));
}

TEST(LimbIk, ValidateRejectsBadInput) {
  const Skeleton s = limb_skeleton();
  Pose p = rest_pose(s);
  p.rotations[kMid] = quat_from_axis_angle({0, 0, 1}, 1.0);
  const Pose before = p;
  auto expect_rejected = [&](LimbIkJob job) {
    EXPECT_FALSE(job.Validate());
    EXPECT_FALSE(job.Run());
    expect_untouched(before, p, {kRoot, kPelvis, kUpper, kMid, kEnd, kFinger, kOther});
  };
  const LimbIkJob good = make_job(s, p, {30, 100, 10});
  EXPECT_TRUE(good.Validate());
  LimbIkJob j = good;
  j.skeleton = nullptr;
  expect_rejected(j);
  j = good;
  j.rotations = {};
  expect_rejected(j);
  j = good;
  j.rotations = std::span<Quat>(p.rotations).first(5);  // the pose of another skeleton
  expect_rejected(j);
  j = good;
  j.translations = std::span<const Vec3>(p.translations).first(6);
  expect_rejected(j);
  j = good;
  j.mid = kOther;  // not a child of upper
  expect_rejected(j);
  j = good;
  j.end = kFinger;  // not a child of mid
  expect_rejected(j);
  j = good;
  j.upper = 99;
  expect_rejected(j);
  j = good;
  j.target_position = {NAN, 0, 0};
  expect_rejected(j);
  j = good;
  j.use_target_orientation = true;
  j.target_orientation = Quat{0, 0, 0, 0};
  expect_rejected(j);
  j = good;
  j.pole = {0, 0, 0};
  expect_rejected(j);
  j = good;
  j.softness = 0.6;
  expect_rejected(j);
  // A zero-length bone.
  Pose z = p;
  z.translations[kEnd] = {0, 0, 0};
  j = good;
  j.translations = z.translations;
  expect_rejected(j);
}

TEST(LimbIk, NonFiniteChainIsRejectedAndNothingWritten) {
  const Skeleton s = limb_skeleton();
  Pose p = rest_pose(s);
  p.rotations[kMid] = quat_from_axis_angle({0, 0, 1}, 1.0);
  const std::initializer_list<int> all = {kRoot, kPelvis, kUpper, kMid, kEnd, kFinger, kOther};
  // An infinite rotation or translation on the chain or above it (Run would
  // read it); infinities compare equal, so "untouched" can be checked.
  for (int joint : {kRoot, kPelvis, kUpper, kMid, kEnd}) {
    for (int which = 0; which < 2; ++which) {
      Pose bad = p;
      if (which == 0)
        bad.rotations[static_cast<std::size_t>(joint)] = Quat{INFINITY, 0, 0, 0};
      else
        bad.translations[static_cast<std::size_t>(joint)] = {0, INFINITY, 0};
      const Pose before = bad;
      LimbIkResult r;
      r.reach = -1;
      const LimbIkJob job = make_job(s, bad, {30, 100, 10}, &r);
      EXPECT_FALSE(job.Validate()) << "joint " << joint << (which == 0 ? " rotation" : " translation");
      EXPECT_FALSE(job.Run());
      expect_untouched(before, bad, all);
      EXPECT_EQ(r.reach, -1);  // the result is not written either
    }
  }
  // Joints the solve does not read may hold anything.
  Pose other = p;
  other.rotations[kOther] = Quat{NAN, 0, 0, 0};
  other.translations[kFinger] = {NAN, 0, 0};
  EXPECT_TRUE(make_job(s, other, {30, 100, 10}).Run());
}

TEST(PlaceRoot, SetsTheGlobalTransformThroughTheParents) {
  const Skeleton s = limb_skeleton();
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    Pose p = random_pose(s, rng, 1.0);
    p.translations[kRoot] = {30.0 * trial, -7, 4};
    const auto before = forward_kinematics(s, p.ref());
    const Vec3 position{-20, 95, 130};
    const Quat rotation = random_unit_quat(rng);
    ASSERT_TRUE(troupe::motion::place_root(s, p.rotations, p.translations, kPelvis, position, rotation));
    const auto g = forward_kinematics(s, p.ref());
    EXPECT_LT(distance(g[kPelvis].translation, position), 1e-9);
    EXPECT_LT(geodesic_angle(g[kPelvis].rotation, rotation), 1e-9);
    EXPECT_LT(distance(g[kRoot].translation, before[kRoot].translation), 1e-12);
    // Descendants keep their pose relative to the pelvis.
    const Vec3 rel = rotate(conjugate(g[kPelvis].rotation), g[kEnd].translation - g[kPelvis].translation);
    const Vec3 rel0 =
        rotate(conjugate(before[kPelvis].rotation), before[kEnd].translation - before[kPelvis].translation);
    EXPECT_LT(distance(rel, rel0), 1e-9);
  }
  // The root joint itself (no parent), and rejected input.
  Pose p = rest_pose(s);
  ASSERT_TRUE(troupe::motion::place_root(s, p.rotations, p.translations, kRoot, {1, 2, 3},
                                         quat_from_axis_angle({0, 1, 0}, 0.3)));
  EXPECT_LT(distance(p.translations[kRoot], {1, 2, 3}), 1e-15);
  const Pose kept = p;
  EXPECT_FALSE(troupe::motion::place_root(s, p.rotations, p.translations, 7, {0, 0, 0}, {}));
  EXPECT_FALSE(
      troupe::motion::place_root(s, std::span<Quat>(p.rotations).first(6), p.translations, kPelvis, {0, 0, 0}, {}));
  EXPECT_FALSE(
      troupe::motion::place_root(s, p.rotations, std::span<Vec3>(p.translations).first(6), kPelvis, {0, 0, 0}, {}));
  EXPECT_FALSE(troupe::motion::place_root(s, p.rotations, p.translations, kPelvis, {NAN, 0, 0}, {}));
  expect_untouched(kept, p, {kRoot, kPelvis});
}
