// The calibration T-pose: a standing pose with the arms stretched out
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

}  // namespace troupe::perf
