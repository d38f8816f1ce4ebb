// Left/right mirroring by joint name.
//
// Pairs are found by name (Hand_L/Hand_R, LeftHand/RightHand, l_hand/r_hand,
// Hand.L/Hand.R, …). The world is reflected by M (x → −x by default: the
// YZ plane, so a character walking along z keeps walking along z with left
// and right swapped). Every joint's global transform becomes the reflection
// of its partner's, G'_j = M·G_{m(j)}·S_j, where S_j is a reflection of the
// joint's own frame (one of the four diagonal sign matrices with det −1)
// chosen once per joint pair so that
//   1. the partner's bone offsets map onto this joint's (S_j·o_{m(c)} = o_c
//      for each child c) — rigs whose left and right frames differ (Maya-
//      style mirrored joint orients, as in the Bandai data) need a different
//      S_j per joint;
//   2. among choices that fit the offsets equally (single-child and leaf
//      joints, where the roll about the bone is free), the mirrored local
//      rotations stay closest to the clip's own rotations of that joint.
// Then local rotations are R'_j = S_{p(j)}·R_{m(j)}·S_j and translations
// t'_j = S_{p(j)}·t_{m(j)} (root: M in place of S_{p}), and every mirrored
// joint position is M times the partner's.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "motion/clip.h"
#include "motion/euler.h"

namespace troupe::motion {

// The partner name of a left or right joint name, or "" for a central one.
std::string mirror_name(const std::string& name);

// Diagonal of a reflection matrix: each entry +1 or −1, product −1.
using Reflection = std::array<int, 3>;

struct MirrorMap {
  std::vector<int> partner;            // #J: the mirrored joint of each joint (itself if central)
  std::vector<Reflection> reflection;  // #J: S_j, the same for a joint and its partner
  Reflection world{-1, 1, 1};          // M
  int pair_count = 0;
  // Largest ‖S_j·o_{m(c)} − o_c‖ over the bones whose translation is their
  // offset (data units): how far such a joint's mirrored rest offset is from
  // where the mirrored motion puts it; 0 for a symmetric skeleton or one
  // whose translations are all animated.
  double offset_error = 0;
};

// `motion` (optional, same skeleton) breaks ties between reflections that
// fit the offsets equally. Throws Error when the skeleton has no left/right
// pairs or a partner's parent is not the mirror of the joint's parent.
MirrorMap mirror_map(const Skeleton& skeleton, const Clip* motion = nullptr);

Clip mirror(const Clip& clip);
Clip mirror(const Clip& clip, const MirrorMap& map);

}  // namespace troupe::motion
