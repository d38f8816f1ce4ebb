// Summary figures of a clip, as printed by `troupe info`. Y is up (the BVH
// convention); the ground plane is XZ.
#pragma once

#include "motion/clip.h"

namespace troupe::motion {

struct ClipStats {
  int joints = 0;
  int end_sites = 0;
  int channels = 0;  // values per frame line
  int frames = 0;
  double fps = 0;
  double duration_s = 0;
  // Vertical extent (highest minus lowest point, end sites included) of the
  // first frame's pose, data units: the standing height for a clip that
  // starts upright.
  double height = 0;
  // Bounding rectangle on the ground (x, z) of every joint over all frames.
  double ground_min_x = 0, ground_max_x = 0, ground_min_z = 0, ground_max_z = 0;
  // Length of the root's ground track (the root, or its child that travels
  // furthest when the root itself is static), data units.
  double root_path_length = 0;
};

ClipStats clip_stats(const Clip& clip);

}  // namespace troupe::motion
