// Cage-based collision avoidance (thesis §4.5, fig. 4.7; docs/crowd.md).
//
// Iterative local cage translation. Each iteration detects the collisions
// on the paths subsampled every `sample_interval_s` (collision.h) and, for
// each contact (a run of colliding segment pairs of one pair of characters,
// taken at its closest time t_min), builds two local cages: each encloses one
// collider and its coherent neighbours — characters whose 1-s curves are
// semi-parallel to the collider's (angle below `parallel_angle_deg`) and
// whose paths, over the cage's time window, are crossed by the line through
// the two colliding positions extended beyond the collider by
// `neighbour_extent_m`. A local cage is a rectangle (4 vertices) around
// those characters' path parts over [t_min − window, t_min + window],
// oriented along the collider's walking direction, bound (bind_cage) to
// those path parts only. The two cages are translated rigidly in opposite
// directions along the line between the colliders by r/3 each (less when
// half the separation still missing, plus 1 % of r, is less); the enclosed path points
// follow through their mean value coordinates (CageDeformJob) times a
// padding blend that eases in over `window` frames from where each path
// enters the cage, so the paths bend in and out smoothly (the blend is
// counted in frames rather than metres along the path: repeated pushes
// would otherwise steepen each other). Contacts are taken one after the
// other, each re-measured first. The window and the extent shrink by
// `shrink` every iteration down to their minimum, so the cages localise
// and the relaxation converges. Character–obstacle contacts are pushed out
// every iteration (obstacle_push.h). Once the subsampled curves are free,
// the per-frame contacts (frame_contacts) are resolved the same way until
// none is left.
//
// The result is checked at every frame: collisions_after counts the
// per-frame contacts left (count_collisions(scene, r, true)).
#pragma once

#include "crowd/scene.h"

namespace troupe::crowd {

struct CollisionOptions {
  double radius = 0.5;                  // r, metres (> 0)
  double sample_interval_s = 1.0;       // detection subsampling, seconds (> 0)
  double detection_margin = 0.05;       // the resolver parts characters to r·(1 + margin) (≥ 0, < 1)
  double push_fraction = 1.0 / 3.0;     // each cage moves at most push_fraction·r per contact per iteration (> 0)
  double window_s = 3.0;                // initial half time window of a local cage, seconds (> 0)
  double min_window_s = 1.0;            // its minimum (> 0, ≤ window_s)
  double neighbour_extent_m = 3.0;      // initial reach of the line beyond each collider, metres (≥ 0)
  double min_neighbour_extent_m = 0.5;  // its minimum (≥ 0, ≤ neighbour_extent_m)
  double shrink = 0.9;                  // per-iteration factor on window and extent (0 < shrink ≤ 1)
  double parallel_angle_deg = 15;       // semi-parallel threshold, degrees (0 … 90)
  bool obstacles = true;                // also push paths out of obstacles (clearance r/2)
  // Characters tied by a spatial interaction (eq. 4.1: walking together)
  // are close on purpose: their proximity is not a collision, and a
  // collider's whole group goes into its local cage and is translated as
  // one (every member's point at frame g by the same blend of g), so the
  // push keeps each pair's simultaneous offset exactly. The headings still
  // turn where the push eases in and out, which eq. 4.1 (offsets in
  // multiples of the tangent) reads as a residual.
  bool exempt_interacting = true;
  int max_iterations = 500;  // iteration cap (≥ 1)
};

struct CollisionStats {
  int iterations = 0;      // iterations run
  bool converged = false;  // no per-frame collision and no obstacle contact left
  long long collisions_before =
      0;  // per-frame contacts between characters before (count_collisions; exempt pairs left out)
  long long collisions_after = 0;          // and after
  long long obstacle_contacts_before = 0;  // path points in contact with an obstacle (clearance r/2)
  long long obstacle_contacts_after = 0;
  long long cages = 0;          // local cages translated, over all iterations
  double mean_deviation_m = 0;  // mean over all path points of ‖p̂ − p‖
  double max_deviation_m = 0;   // and the largest
  double seconds = 0;           // wall-clock time of the resolution
  double cpu_seconds = 0;       // processor time of this process over it (all threads)
};

// Resolves the collisions of the scene's paths in place (time tracks,
// interactions and everything else are left as they are). Deterministic:
// the same scene and options give the same result bit for bit. Throws
// base::Error (SceneError for an invalid scene) naming the bad option;
// the scene is then unchanged. When the cap is reached first, the scene
// holds the last iterate and the stats say converged = false.
CollisionStats resolve_collisions(Scene& scene, const CollisionOptions& options = {});

}  // namespace troupe::crowd
