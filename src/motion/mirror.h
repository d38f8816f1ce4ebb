// Left/right mirroring by joint name.
//
// Pairs are found by name (Hand_L/Hand_R, LeftHand/RightHand, l_hand/r_hand,
// Hand.L/Hand.R, …). The mirror plane is the skeleton's rest-pose symmetry
// plane: the coordinate plane S (x, y or z flipped) that best maps each left
// joint's offset onto its right partner's. With S as a reflection matrix,
// every joint's local rotation becomes S·R_{m(j)}·S and its translation
// S·t_{m(j)}, where m(j) is the partner of j (or j itself); the global
// position of every joint is then S times its partner's.
#pragma once

#include <string>
#include <vector>

#include "motion/clip.h"
#include "motion/euler.h"

namespace troupe::motion {

// The partner name of a left or right joint name, or "" for a central one.
std::string mirror_name(const std::string& name);

struct MirrorMap {
  std::vector<int> partner;  // #J: the mirrored joint of each joint (itself if central)
  Axis flipped_axis = Axis::X;
  double symmetry_error = 0;  // RMS distance (data units) between mirrored left and right offsets
  int pair_count = 0;
};

// Throws Error when the skeleton has no left/right pairs or a partner's
// parent is not the mirror of the joint's parent.
MirrorMap mirror_map(const Skeleton& skeleton);

Clip mirror(const Clip& clip);

}  // namespace troupe::motion
