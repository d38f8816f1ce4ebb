// Quaternion operations in the thesis's notation (docs/architecture.md, "Conventions"):
//   exp: R³ → S³,  exp(v) = (cos‖v‖, sin‖v‖·v/‖v‖)   (v is half the rotation vector)
//   log: S³ → R³,  the inverse of exp on the hemisphere w ≥ 0
//   q ⊕ v = q·exp(v)           (oplus)
//   q1 ⊖ q2 = log(q2⁻¹·q1)     (ominus), so (q ⊕ v) ⊖ q = v
// The factor convention follows the thesis: a rotation by angle θ about unit
// axis a is exp(θ/2·a).
#pragma once

#include <cstddef>

#include "motion/vec.h"

namespace troupe::motion {

Quat quat_exp(const Vec3& v);
// Logarithm of a unit quaternion; the result has norm ≤ π/2 (q and −q give
// the same rotation, so the shorter one is taken).
Vec3 quat_log(const Quat& q);

inline Quat oplus(const Quat& q, const Vec3& v) { return q * quat_exp(v); }
inline Vec3 ominus(const Quat& q1, const Quat& q2) { return quat_log(conjugate(q2) * q1); }

// Rotation by angle (radians) about axis (need not be unit length; a zero axis
// gives the identity).
Quat quat_from_axis_angle(const Vec3& axis, double angle);

// Spherical linear interpolation along the shorter arc; t=0 gives a, t=1
// gives b (or −b when b lies in the other hemisphere, the same rotation).
Quat slerp(const Quat& a, const Quat& b, double t);

// Returns q or −q, whichever lies in the hemisphere of `reference`
// (dot ≥ 0). Needed before averaging or regressing quaternions.
inline Quat align_hemisphere(const Quat& q, const Quat& reference) { return dot(q, reference) < 0 ? -q : q; }
// Aligns every quaternion of a sequence to its predecessor, in place.
void align_hemisphere_sequence(Quat* quats, std::size_t count, std::size_t stride = 1);

// Geodesic angle (radians, in [0, π]) between the rotations a and b.
double geodesic_angle(const Quat& a, const Quat& b);

Mat3 quat_to_matrix(const Quat& q);
// Nearest unit quaternion of a rotation matrix (Shepperd's method), w ≥ 0.
Quat quat_from_matrix(const Mat3& m);

}  // namespace troupe::motion
