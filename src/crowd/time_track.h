// Where a character is at a scene time, by its time track (thesis §4.4,
// docs/crowd.md, "Time tracks"): it is at path point k at time t_k of its
// time track, and between two points it moves linearly in time,
//   p(t) = p_k + α·(p_{k+1} − p_k),  t = t_k + α·(t_{k+1} − t_k),  α ∈ [0, 1].
// Outside [t_0, t_{F−1}] it is not in the scene. Everything that shows or
// writes a character at a time samples it so (exports, render --time, the
// editor's playback, collision detection): a time edit moves where it is
// when, whatever its path points' indices.
//
// Its scene frames are those whose time f / fps lies in [t_0, t_{F−1}], to
// 1e-3 of a frame (a track of frame times keeps all its frames despite
// rounding, and the cage edits' float precision, 1e-7 of the time). An unedited track (t_k = (start_frame + k) / fps)
// has exactly the frames start_frame … start_frame + F − 1, at its path points.
#pragma once

#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// Scene frames [first, last]; empty when last < first.
struct FrameSpan {
  int first = 0, last = -1;
  int count() const { return last >= first ? last - first + 1 : 0; }
  bool contains(int f) const { return f >= first && f <= last; }
};

// The character's scene frames at `fps`. Empty for a track that falls
// between two frames, or a character without points.
FrameSpan scene_frames(const Character& character, double fps);

// The scene frames any of the scene's characters is in (the union of their
// spans; empty for a scene without any).
FrameSpan scene_frames(const Scene& scene);

// A place on the path: segment k → k + 1 (k + 1 = k at the last point),
// fraction alpha ∈ [0, 1].
struct PathPlace {
  int k = 0;
  double alpha = 0;
};

// Where the character is at scene time t (seconds): false (out untouched)
// outside its track's span, or for a path and a time track of other
// lengths. O(log F).
bool place_at_time(const Character& character, double t, PathPlace& out);

// The path position (metres) and the time-track time (seconds) at a place.
Vec2 position_at(const Character& character, const PathPlace& place);

// The position at scene time t; false outside the track's span.
bool position_at_time(const Character& character, double t, Vec2& out);

// The position at scene frame f (time f / fps); false outside the span.
bool position_at_frame(const Character& character, int f, double fps, Vec2& out);

// A character sampled at its scene frames, for loops over many of them:
// O(1) a frame for a track on its frames (t_k = (span.first + k) / fps to
// 1e-9 s, as imported or generated), else O(log F). Keeps a pointer to the
// character: it must outlive the sampler, unchanged.
class FrameSampler {
 public:
  FrameSampler(const Character& character, double fps);
  const FrameSpan& span() const { return span_; }
  bool contains(int f) const { return span_.contains(f); }
  // Its path points are its scene frames (an unedited track).
  bool on_frames() const { return on_frames_; }
  // The position at scene frame f, which must be in span().
  Vec2 at(int f) const {
    return on_frames_ ? character_->path[static_cast<std::size_t>(f - span_.first)] : between_points(f);
  }

 private:
  Vec2 between_points(int f) const;
  const Character* character_;
  double fps_;
  FrameSpan span_;
  bool on_frames_ = false;
};

// One sampler per character of the scene, in order.
std::vector<FrameSampler> frame_samplers(const Scene& scene);

}  // namespace troupe::crowd
