// Collision detection between characters (thesis §4.5, docs/crowd.md,
// "Collision avoidance").
//
// Two characters collide when their simultaneous positions come closer than
// r (metres). Detection subsamples every path at a fixed step (1 s by
// default): the samples are the scene frames that are multiples of the
// step plus each character's first and last frame, so simultaneous samples
// of all characters share frames. Over each step window both characters are
// alive in, their relative motion is taken as linear between the samples
//   w(t) = (p^α_i + t d^α_i) − (p^β_j + t d^β_j),  t ∈ [0, 1],
// and its minimum distance ‖w(t_min)‖ is compared with r (t_min clamped to
// [0, 1] is the per-vertex distance of the thesis). A uniform grid per
// window is the broad phase, so hundreds of characters over minutes take
// milliseconds.
//
// The full-resolution check (every frame, the positions themselves) is
// what "no collision left" is measured with.
#pragma once

#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// One colliding segment pair: characters a < b (indices into
// Scene::characters) over the step window [frame0, frame1] (scene frames),
// closest at the scene frame `frame` (fractional: frame0 + t_min·(frame1 −
// frame0)) where they are `distance` metres apart, at positions pa and pb
// (interpolated on the subsampled curves).
struct Collision {
  int a = 0, b = 0;
  int frame0 = 0, frame1 = 0;
  double frame = 0;
  double distance = 0;
  Vec2 pa, pb;
};

struct DetectOptions {
  double radius = 0.5;  // r, metres (> 0, finite)
  int step_frames = 0;  // subsampling step in scene frames (≥ 1); 0 = 1 s (round(fps), at least 1)
};

// Every colliding segment pair, sorted by (a, b, frame0). Throws
// base::Error for a radius that is not positive and finite or a negative
// step. Deterministic; a scene of fewer than two characters has none.
std::vector<Collision> detect_collisions(const Scene& scene, const DetectOptions& options = {});

// Every per-frame contact: a pair a < b closer than r (distance < r) at
// every frame of frame0..frame1 (a maximal run of frames; a pair that parts
// and meets again has one per meeting), closest at the whole frame `frame`
// (the first such), `distance` apart at pa and pb, their path positions
// there. Ordered by frame0, then a, then b. Throws base::Error for a
// radius that is not positive and finite.
std::vector<Collision> frame_contacts(const Scene& scene, double radius);

// The closest approach of characters a and b over the frames of [frame0,
// frame1] both are alive in, their relative motion taken as linear between
// the positions at the ends of that span (the narrow phase of
// detect_collisions). distance is +infinity when they share no frame there.
Collision closest_approach(const Scene& scene, int a, int b, int frame0, int frame1);

// Number of contacts: maximal runs of consecutive samples at which one pair
// is closer than r. per_frame = true samples every frame and compares the
// path positions themselves (distance < r; frame_contacts(...).size());
// per_frame = false counts runs of consecutive colliding 1-s segment pairs
// of detect_collisions. Throws
// base::Error for a radius that is not positive and finite.
long long count_collisions(const Scene& scene, double radius, bool per_frame = true);

// The smallest distance between two characters at the same frame over the
// whole scene (metres; +infinity when no two characters share a frame).
double min_separation(const Scene& scene);

}  // namespace troupe::crowd
