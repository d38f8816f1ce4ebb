// The calibration poses.
//
// The T-pose: a standing pose with the arms stretched out
// sideways, horizontal. A wide pose makes the calibration's heading estimate
// far less sensitive to sensors strapped a little off their joints (the
// hands are ~80 cm from the body's centre instead of ~20 cm).
#pragma once

#include <vector>

#include "motion/clip.h"
#include "motion/skeleton.h"

namespace troupe::perf {

// `standing`: a standing pose of the skeleton; `hands`: the joints at the end
// of each arm chain (hand → forearm → upper arm). Each arm is aimed straight
// out, horizontally, away from the body's centre line, palms as they were
// relative to the forearm. The rest of the pose is kept.
motion::Pose make_t_pose(const motion::Skeleton& skeleton, const motion::Pose& standing, const std::vector<int>& hands);

// The mounting pose, held after the T-pose to tell each sensor's offset on
// its joint from the error of the body's fit (calibration.h,
// calibrate_with_mounting): the T-pose with every limb that carries a sensor
// at its end turned at its upper joint. An arm (its upper joint above the
// pelvis, the limb out sideways) is lowered by kMountingArmDeg, to hang a
// little away from the hips; a leg (below the pelvis, upright) is turned
// about the vertical by kMountingLegDeg, toes out: a relaxed stand. Each of
// those sensors then turns relative to the others, about two different
// axes, which one still pose cannot show. Other sites (pelvis, head) keep
// the T-pose. The larger the turns, the less the sensors' noise moves the
// fit: with 0.5 cm noise and sensors 3 cm off (tests/test_it_calibration.cpp,
// the mean of eight performers over a walk) the joints were 2.6 cm off with
// the arms lowered 45°, 1.4 cm with 80° (the T-pose alone: 5.1 cm).
inline constexpr double kMountingArmDeg = 80;
inline constexpr double kMountingLegDeg = 30;
motion::Pose make_mounting_pose(const motion::Skeleton& skeleton, const motion::Pose& t_pose,
                                const std::vector<int>& site_joints);

// The global transforms of the sensor joints (#n) in a pose: the targets of
// a calibration hold in it (calibration.h).
std::vector<motion::Transform> hold_targets(const motion::Skeleton& skeleton, const motion::Pose& pose,
                                            const std::vector<int>& site_joints);

}  // namespace troupe::perf
