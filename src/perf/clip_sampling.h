// Samples of motion clips for experiments and benchmarks: sparse frames of a
// clip, the body-frame kinematics a database would hold for clips, the joints
// below the pelvis and their mean angle between two poses.
#pragma once

#include <vector>

#include "motion/clip.h"
#include "motion/quat.h"
#include "perf/features.h"

namespace troupe::perf {

// `count` frames of a clip, evenly spaced by a whole stride (returned in
// `stride`, at least 1) and centred in the clip, as a clip of frame time
// stride × the original (so velocities keep their units, cm/s).
motion::Clip subsample_clip(const motion::Clip& c, int count, int& stride);

// The body-frame kinematics (#n per frame, n = site_joints.size()) of every
// frame of the clips from the third on (complete backward differences), like
// the database's.
std::vector<SiteKinematics> clip_kinematics(const std::vector<motion::Clip>& clips,
                                            const std::vector<int>& site_joints);

// Joints strictly below the pelvis joint (their local rotations do not hold
// the heading, so they compare across clips).
std::vector<int> joints_below(const motion::Skeleton& sk, int pelvis);

// Mean geodesic angle (degrees) of the `joints` between the local rotations
// a and b (one per joint of a skeleton); 0 when joints is empty.
double mean_angle_deg(const motion::Quat* a, const motion::Quat* b, const std::vector<int>& joints);

}  // namespace troupe::perf
