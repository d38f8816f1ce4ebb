// Stitching two group motion clips (thesis §4.6, the Small Town scene):
// the characters whose paths end in one cage walk on as the characters
// whose paths start in another.
//
//   1. The second group moves rigidly (rotation about its start centroid and
//      a translation) so it starts where the first group would be `gap`
//      seconds after it ends, heading the way it ends, and shifts in time so
//      the earliest pairing starts `gap` after its partner ends (all by one
//      shift, so the group's eq. 4.2 synchronisation holds).
//   2. Ends and starts pair up greedily by distance (nearest first).
//   3. The second group's cage is dragged, with each paired start point as a
//      handle to where its partner would be at that time (its end plus its
//      end velocity × the time gap), by the spatial editor (eq. 4.5,
//      snapback on release): the group keeps its shape as rigidly as the
//      cage allows while every pair meets.
//   4. Each pair becomes one character: the first's points, a cubic Hermite
//      transition at the scene's frame rate matching position and velocity
//      at both ends, then the second's points; it keeps the first's id and
//      clip. Interactions of the second follow it.
//
// Units: metres, seconds.
#pragma once

#include "crowd/cage_binding.h"
#include "crowd/scene.h"
#include "crowd/snapback.h"

namespace troupe::crowd {

struct StitchOptions {
  double gap = 1.0;                                      // seconds between an end and the start it joins (> 0)
  BindOptions bind;                                      // for the drag of step 3
  SnapbackAlgorithm snapback = SnapbackAlgorithm::admm;  // its release
};

struct StitchReport {
  int pairs = 0;                 // characters joined
  int unpaired_ends = 0;         // ends left as they were (more ends than starts)
  int unpaired_starts = 0;       // starts moved with their group but not joined
  double handle_residual_m = 0;  // max distance of a joined start from its target after the drag
  double max_jump_m = 0;         // max step between consecutive points of a joined path …
  double max_speed_m_s = 0;      // … and the fastest it walks across a transition
  long long transition_points = 0;
};

// Joins the ends in cage `from` to the starts in cage `to` (two different
// space cages). A character whose path ends in `from` is an end; one whose
// path starts in `to` (and is not an end) is a start. Afterwards the cages
// are as the second group's drag left them. Throws base::Error for a cage
// index out of range or not a space cage, from == to, no end or no start,
// or a bad gap; the scene is then unchanged. The caller validates.
StitchReport stitch_groups(Scene& scene, int from, int to, const StitchOptions& options = {});

}  // namespace troupe::crowd
