#include "motion/limb_ik.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/quat.h"

namespace troupe::motion {

namespace {

// Below this sine of the angle between the two bones the input limb counts
// as straight (or folded flat) and `pole` chooses the bend plane.
constexpr double kStraightSine = 1e-7;

bool valid_index(int i, int n) { return i >= 0 && i < n; }

Vec3 unit(const Vec3& v) { return v * (1.0 / norm(v)); }

// A unit vector perpendicular to the unit vector v.
Vec3 any_perpendicular(const Vec3& v) {
  const double ax = std::fabs(v.x), ay = std::fabs(v.y), az = std::fabs(v.z);
  const Vec3 e = ax <= ay && ax <= az ? Vec3{1, 0, 0} : (ay <= az ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  return unit(cross(v, e));
}

// The smallest rotation taking the direction of `from` to the direction of
// `to` (neither need be unit; a zero vector gives the identity). Accurate for
// nearly opposite directions too: there it is composed of a small rotation
// onto −to and a half turn about an axis exactly perpendicular to `to`, so
// the image of `from` is `to`'s direction to rounding whatever the axis.
Quat rotation_between(const Vec3& from, const Vec3& to) {
  const double nf = norm(from), nt = norm(to);
  if (!(nf > 0) || !(nt > 0)) return Quat::identity();
  const Vec3 f = from * (1.0 / nf), t = to * (1.0 / nt);
  const double c = dot(f, t);
  if (c >= 0) {
    const Vec3 a = cross(f, t);
    return normalized(Quat{1.0 + c, a.x, a.y, a.z});
  }
  const Vec3 a = cross(f, -t);
  const Quat onto_minus_t = normalized(Quat{1.0 - c, a.x, a.y, a.z});
  Vec3 n = cross(f, t);
  if (norm(n) < 1e-12) n = any_perpendicular(t);
  n = n - t * dot(n, t);
  n = unit(n);
  return Quat{0.0, n.x, n.y, n.z} * onto_minus_t;
}

}  // namespace

Transform global_transform(const Skeleton& skeleton, std::span<const Quat> rotations,
                           std::span<const Vec3> translations, int joint) {
  Transform g{rotations[joint], translations[joint]};
  for (int p = skeleton.joint(joint).parent; p >= 0; p = skeleton.joint(p).parent)
    g = Transform{rotations[p], translations[p]} * g;
  return g;
}

bool LimbIkJob::Validate() const {
  if (skeleton == nullptr) return false;
  const int n = skeleton->joint_count();
  if (rotations.size() != static_cast<std::size_t>(n) || translations.size() != static_cast<std::size_t>(n) ||
      !valid_index(upper, n) || !valid_index(mid, n) || !valid_index(end, n))
    return false;
  if (skeleton->joint(mid).parent != upper || skeleton->joint(end).parent != mid) return false;
  // Run reads the chain and the joints above it.
  for (int j = end; j >= 0; j = skeleton->joint(j).parent) {
    const auto u = static_cast<std::size_t>(j);
    if (!is_finite(rotations[u]) || !is_finite(translations[u])) return false;
  }
  const Vec3 tm = translations[mid], te = translations[end];
  if (!(norm(tm) > 1e-9) || !(norm(te) > 1e-9)) return false;
  if (!is_finite(target_position) || !is_finite(pole) || !(norm(pole) > 0)) return false;
  if (use_target_orientation && (!is_finite(target_orientation) || !(norm(target_orientation) > 1e-12))) return false;
  return std::isfinite(softness) && softness >= 0 && softness <= 0.5;
}

bool LimbIkJob::Run() const {
  if (!Validate()) return false;
  const int parent_index = skeleton->joint(upper).parent;
  const Transform parent =
      parent_index >= 0 ? global_transform(*skeleton, rotations, translations, parent_index) : Transform{};
  const Vec3 tm = translations[mid], te = translations[end];

  // Global rotations and positions of the chain in the input pose.
  const Vec3 pu = parent.apply(translations[upper]);
  Quat ru = parent.rotation * rotations[upper];
  Quat rm = ru * rotations[mid];
  Quat re = rm * rotations[end];
  Vec3 pm = pu + rotate(ru, tm);
  Vec3 pe = pm + rotate(rm, te);

  // 1. Reach.
  const double a = norm(tm), b = norm(te);
  const double reach = a + b, fold = std::fabs(a - b);
  const Vec3 d = target_position - pu;
  const double distance = norm(d);
  const double soft = softness * reach;
  double solved = distance;
  if (soft > 0 && distance > reach - soft) solved = reach - soft * std::exp(-(distance - (reach - soft)) / soft);
  solved = std::clamp(solved, fold, reach);

  Vec3 dir;  // unit direction from the upper joint toward the target
  if (distance > 1e-12 * reach) {
    dir = d * (1.0 / distance);
  } else {
    const Vec3 current = pe - pu;
    dir = norm(current) > 1e-9 * reach ? unit(current) : unit(pm - pu);
  }

  // 2. Bend axis k; the mid joint turns about it.
  Vec3 u = pm - pu, v = pe - pm;
  const Vec3 normal = cross(u, v);
  const bool straight = !(norm(normal) > kStraightSine * a * b);
  Vec3 k;
  if (!straight) {
    k = unit(normal);
  } else {
    // No plane: point the limb at the target first, then bend toward the pole.
    const Vec3 current = pe - pu;
    const Quat s0 = rotation_between(norm(current) > 1e-9 * reach ? current : u, dir);
    ru = s0 * ru;
    rm = s0 * rm;
    re = s0 * re;
    u = rotate(s0, u);
    v = rotate(s0, v);
    pm = pu + u;
    pe = pm + v;
    Vec3 p = pole - dir * dot(pole, dir);
    if (!(norm(p) > 1e-9 * norm(pole))) p = any_perpendicular(dir);
    k = unit(cross(p, dir));  // bending v about +k moves the mid joint toward p
  }
  // Signed angle between the bones about k, and the one giving distance `solved`.
  const double bend_old = std::atan2(dot(cross(u, v), k), dot(u, v));
  const double cos_inner = std::clamp((a * a + b * b - solved * solved) / (2 * a * b), -1.0, 1.0);
  const double bend_new = std::numbers::pi - std::acos(cos_inner);
  const Quat bend = quat_from_axis_angle(k, bend_new - bend_old);
  rm = bend * rm;
  re = bend * re;
  pe = pm + rotate(bend, v);

  // 3. Swing the whole limb about the upper joint onto the target ray.
  const Vec3 reach_vector = pe - pu;
  if (norm(reach_vector) > 1e-12 * reach) {
    const Quat swing = rotation_between(reach_vector, dir);
    ru = swing * ru;
    rm = swing * rm;
    re = swing * re;
  }

  // 4. End orientation.
  if (use_target_orientation) re = normalized(target_orientation);

  // Back to local rotations, in the hemispheres of the old ones.
  const Quat lu = align_hemisphere(conjugate(parent.rotation) * ru, rotations[upper]);
  const Quat lm = align_hemisphere(conjugate(ru) * rm, rotations[mid]);
  const Quat le = align_hemisphere(conjugate(rm) * re, rotations[end]);
  rotations[upper] = lu;
  rotations[mid] = lm;
  if (use_target_orientation) rotations[end] = le;

  if (result != nullptr) {
    const Quat gu = parent.rotation * lu;
    const Vec3 end_position = pu + rotate(gu, tm) + rotate(gu * lm, te);
    result->reach = reach;
    result->target_distance = distance;
    result->end_error = motion::distance(end_position, target_position);
    result->reached = distance >= fold * (1 - 1e-12) && distance <= reach - soft + 1e-12 * reach;
    result->used_pole = straight;
  }
  return true;
}

bool place_root(const Skeleton& skeleton, std::span<Quat> rotations, std::span<Vec3> translations, int joint,
                const Vec3& global_position, const Quat& global_rotation) {
  const int joint_count = skeleton.joint_count();
  if (rotations.size() != static_cast<std::size_t>(joint_count) ||
      translations.size() != static_cast<std::size_t>(joint_count) || !valid_index(joint, joint_count) ||
      !is_finite(global_position) || !is_finite(global_rotation) || !(norm(global_rotation) > 1e-12))
    return false;
  const int p = skeleton.joint(joint).parent;
  const Transform parent = p >= 0 ? global_transform(skeleton, rotations, translations, p) : Transform{};
  const Quat inverse = conjugate(parent.rotation);
  rotations[joint] = align_hemisphere(inverse * normalized(global_rotation), rotations[joint]);
  translations[joint] = rotate(inverse, global_position - parent.translation);
  return true;
}

}  // namespace troupe::motion
