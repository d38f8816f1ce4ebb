// Character–obstacle collisions (thesis §4.5): a path point inside an
// obstacle polygon, or closer than the clearance (r/2, the character's
// radius) to its boundary, is in contact. Each run of consecutive contact
// points of a path is pushed out along the outward normal of the nearest
// obstacle edge (away from the nearest boundary point when outside), by
// the deepest penetration of the run, and the push eases in and out over
// `blend_s` seconds of the path on either side, so the path stays smooth.
// Pushes are repeated until no contact is left (or the iteration cap).
#pragma once

#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

struct ObstaclePushOptions {
  double clearance = 0.25;  // metres between a path point and an obstacle (≥ 0, finite); r/2
  double blend_s = 1.0;     // seconds over which a push eases in and out along the path (> 0)
  int max_iterations = 50;  // rounds of pushes (≥ 1)
};

struct ObstaclePushStats {
  int iterations = 0;             // rounds run
  long long contacts_before = 0;  // path points in contact before
  long long contacts_after = 0;   // and after
  long long pushes = 0;           // contact runs pushed, over all rounds
};

// Path points in contact with an obstacle (inside, or closer than
// `clearance`). Throws base::Error for a negative or non-finite clearance.
long long count_obstacle_contacts(const Scene& scene, double clearance);

// One round: one push per contact run of every path. Returns the runs
// pushed (0 when no point is in contact). `check` (#characters, optional)
// limits the round to the characters c with check[c] ≠ 0 and is set, on
// return, to 1 for exactly the characters pushed (0 for the others).
// Throws base::Error for bad options or a `check` of another size; the
// scene is then unchanged.
long long push_out_of_obstacles_once(Scene& scene, const ObstaclePushOptions& options,
                                     std::vector<char>* check = nullptr);

// Rounds of push_out_of_obstacles_once until no contact is left or
// max_iterations rounds ran.
ObstaclePushStats push_out_of_obstacles(Scene& scene, const ObstaclePushOptions& options = {});

}  // namespace troupe::crowd
