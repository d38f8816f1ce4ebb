// Analytic two-bone limb IK and root placement, shared by the performance
// animation pipeline (docs/perf.md; the pelvis is put where its sensor
// says, then each arm and leg is solved so the hand / ankle reaches its
// sensor's position and takes its orientation) and the crowd's foot-contact
// cleanup (§5: a planted foot is pinned and its leg re-solved).
//
// A limb is a 3-joint chain upper → mid → end (UpperArm_L → LowerArm_L →
// Hand_L, UpperLeg_L → LowerLeg_L → Foot_L, ...): mid is a child of upper, end
// a child of mid. Bone lengths are the norms of mid's and end's local
// translations, a = |t_mid| and b = |t_end| (cm); the solver only writes
// local ROTATIONS, so they never change.
//
// Solve (all in global/model space, cm):
//   1. Reach. D = |target − p_upper|. The end is put at distance
//      D' = clamp(soft(D), |a − b|, a + b) from the upper joint, on the ray
//      toward the target. soft() is the identity up to a + b − s and then
//      eases exponentially toward a + b (s = softness·(a + b)), so the mid
//      joint does not snap straight as a target sweeps through full
//      extension; targets with |a − b| ≤ D ≤ a + b − s are reached exactly,
//      inside the soft zone the end falls short by at most s/e.
//   2. Bend. The mid joint turns about the limb's bend axis (normal of the
//      plane through upper, mid and end in the input pose) until the
//      upper–end distance is D'.
//   3. Swing. The upper joint turns by the smallest rotation that points the
//      upper→end direction at the target. A target in the input plane leaves
//      the plane (and so the mid joint) in it; otherwise the plane follows
//      the limb by that smallest rotation.
//   When the input limb is straight (or folded flat) it has no plane: it is
//   first pointed at the target, then bent so the mid joint moves toward
//   `pole` (a global direction, e.g. the character's forward for knees).
//   A target at the upper joint itself keeps the current limb direction.
//   4. Orientation (optional). The end joint's local rotation is set so its
//      global rotation equals the target; without a target orientation the
//      end's local rotation is left as is.
// New local quaternions are kept in the hemisphere of the old ones. Joints
// other than upper, mid (and end, with an orientation target) are untouched.
//
// Style: ozz-animation jobs — fill in the inputs, Validate(), Run(); no
// allocation. The parent chain above `upper` is walked (local → global) on
// each Run, so solve the limbs after placing the root.
#pragma once

#include <span>

#include "motion/skeleton.h"
#include "motion/vec.h"

namespace troupe::motion {

struct LimbIkResult {
  double reach = 0;            // a + b, cm
  double target_distance = 0;  // D = |target − p_upper| before the solve, cm
  double end_error = 0;        // |p_end − target| after the solve, cm
  bool reached = false;        // target within the exactly reachable range (see step 1)
  bool used_pole = false;      // the input limb was straight or folded: `pole` chose the plane
};

struct LimbIkJob {
  // Inputs.
  const Skeleton* skeleton = nullptr;  // topologically ordered joints
  std::span<const Vec3> translations;  // #J local translations, cm
  int upper = -1, mid = -1, end = -1;  // the chain; parent(mid) = upper, parent(end) = mid
  Vec3 target_position;                // global target of the end joint, cm
  bool use_target_orientation = false;
  Quat target_orientation;  // global rotation of the end joint (unit), if used
  Vec3 pole{0, 0, 1};       // global bend direction for straight limbs (≠ 0)
  double softness = 1e-3;   // soft-zone width, fraction of a + b, [0, 0.5]

  // In/out: #J local rotations (unit); upper's, mid's (and end's) are rewritten.
  std::span<Quat> rotations;

  // Optional output.
  LimbIkResult* result = nullptr;

  // A skeleton, #J rotations and translations, the chain consistent, the
  // rotations and translations of the chain and its parents finite, both
  // bones longer than 1e-9 cm, target (and orientation, pole) finite, pole
  // and orientation non-zero, softness in [0, 0.5]. Never throws.
  bool Validate() const;
  // Returns false (and writes nothing) when Validate() fails.
  bool Run() const;
};

// Global transform of `joint` from local rotations and translations (#J
// each, cm), walking up its parents. The caller keeps the sizes and the joint
// index in range. No allocation.
Transform global_transform(const Skeleton& skeleton, std::span<const Quat> rotations,
                           std::span<const Vec3> translations, int joint);

// Sets the local rotation and translation of `joint` (e.g. Hips, under
// joint_Root) so that its GLOBAL position (cm) and rotation equal the given
// ones, whatever its parents' transforms; its descendants follow.
// `rotations` and `translations` are #J each (cm). Returns false (writing
// nothing) when the joint index or the sizes are wrong or the values are not
// finite; the rotation is normalised. No allocation.
bool place_root(const Skeleton& skeleton, std::span<Quat> rotations, std::span<Vec3> translations, int joint,
                const Vec3& global_position, const Quat& global_rotation);

}  // namespace troupe::motion
