// Full-body re-synthesis of a crowd character (docs/crowd.md, "Full body and export"):
// its locomotion clip re-placed along its motion path and re-timed by its
// time track, then cleaned of foot sliding.
//
// Per path point k (k = 0 … #F − 1):
//   1. Timing. The clip is sampled at clip time τ_k, looped over its cyclic
//      segment (frame loop_first + (τ_k / frame_time mod the loop's
//      length); rotations by slerp, translations linearly between the two
//      frames around it). τ advances with the time track:
//        τ_0 = ρ_0 · start_frame / fps + clip_phase_s,   τ_{k+1} = τ_k + ρ_k · (t_{k+1} − t_k)
//      (τ_0: the phase it starts in, from its start frame, which time edits
//      leave alone; for an unedited track start_frame / fps = t_0; plus the
//      character's own phase offset, clip_phase_s, 0 unless set),
//      with the play rate ρ_k
//        PlayRate::speed (default): the path's own speed over the step k →
//          k+1, ‖p_{k+1} − p_k‖ ÷ (t_{k+1} − t_k) (m per second of the time
//          track), ÷ the clip's speed, at most max_play_rate. The clip then
//          covers exactly the distance the path does, step by step, however
//          the time track is warped, so the feet do not slide: a track
//          slowed to half speed plays the clip at half speed;
//        PlayRate::time_track: ρ = 1, τ_k = t_k: the clip plays at its own
//          speed whatever the path does (the feet slide when they differ).
//   2. Placement. The pelvis keeps the clip's height and its rotation, but
//      its ground position is path[k] exactly (scene x, y → BVH X, Z; m →
//      cm): the clip's own forward progress (and sway) is removed. The
//      whole body is turned about the vertical so that the clip's facing
//      (facing_deg, plus for a turning clip the turn it has made since the
//      middle of its loop, LocomotionClip::turn_at, so that its own turn is
//      taken out) points along the path tangent (scene.h path_tangent) turned by
//      heading_offset_deg; with heading_offset_deg = the clip's facing
//      offset (what assign_clips sets) the clip's direction of travel
//      follows the tangent. Where the tangent is zero (a character standing
//      still) the last defined heading is kept (the first one before it).
//      The BVH root (joint 0) is put on the ground under the pelvis with
//      that heading when the pelvis is below it.
// The output has one frame per scene frame of the character (time_track.h:
// the frames f whose time f / fps its time track spans), each sampled at
// its place on the path: clip time, facing (the shorter way round) and
// ground position interpolated between the two path points around it. An
// unedited track gives one frame per path point, at the points.
//   3. Feet (clean_feet): crowd/foot_contacts.h, on those frames.
//
// The output clip has the locomotion clip's skeleton (cm, Y up), frame time
// 1 / fps, and its frame 0 is scene frame scene_frames(character, fps).first.
#pragma once

#include <vector>

#include "crowd/foot_contacts.h"
#include "crowd/locomotion.h"
#include "crowd/scene.h"
#include "motion/clip.h"

namespace troupe::crowd {

enum class PlayRate { speed, time_track };

struct FullBodyOptions {
  PlayRate play_rate = PlayRate::speed;
  double max_play_rate = 3.0;  // PlayRate::speed: fastest playback, × the clip's speed
  bool clean_feet = true;
  FootContactOptions feet;
};

struct FullBodyReport {
  int frames = 0;             // output frames (scene frames of the character)
  int first_frame = 0;        // the scene frame of output frame 0
  double mean_play_rate = 0;  // mean ρ over the steps
  FootCleanupReport feet;     // contacts and sliding (before = after when clean_feet is off)
};

// Clip time τ_k of every path point (seconds, not wrapped into the loop),
// step 1 above. Throws base::Error when fps is not positive or the time
// track is shorter than the path.
std::vector<double> clip_times(const Character& character, double fps, const LocomotionClip& clip,
                               const FullBodyOptions& options = {});

// The clip's pose at clip time `t` (seconds) played in a loop over its
// cyclic segment, into `pose` (#J rotations and translations, cm; resized).
void sample_loop(const LocomotionClip& clip, double t, motion::Pose& pose);

// Facing of the character at each path point (scene angle, degrees): the
// tangent's direction plus heading_offset_deg, step 2 above; NaN-free.
std::vector<double> facing_track(const Character& character, const LocomotionClip& clip);

// A second clip a character changes to where a region asks for another
// gait (Scene::regions; the Racing Track's runners walking under a low
// ceiling): a weight in [0, 1] per path point. Where it is above 0 both
// clips are placed as in step 2, each timed by its own play rate (step 1)
// and facing along the path by its own facing offset, and the two poses
// blended (rotations by slerp, translations linearly). The clips must have
// the same joints (same_joints).
struct GaitBlend {
  const LocomotionClip* clip = nullptr;
  std::vector<double> weight;  // #F path points
};

// Whether two clips' skeletons have the same joints, by name and parent.
bool same_joints(const motion::Skeleton& a, const motion::Skeleton& b);

// A region's weight at each path point of the character: 1 inside its
// polygon, easing (smoothstep) to 0 over its ramp outside.
std::vector<double> region_weights(const Character& character, const Region& region);

// The blend for the scene's regions with a gait (Scene::regions): the
// weights are the largest over those regions; the clip is the library's
// clip of the first region's gait (LocomotionClip::gait) with the main
// clip's joints nearest the character's speed and turn where it is inside
// (the median step speed and the mean turn rate over the points of weight
// ≥ 1/2; cost |ln(s/v)|/ln 1.25 + |turn rate at v − ω| / (10°/s), + 0.5
// for another style than the main clip's). clip == nullptr when the character passes no such
// region or the library has no such clip.
GaitBlend region_gait_blend(const Character& character, double fps, const std::vector<Region>& regions,
                            const LocomotionLibrary& library, const LocomotionClip& main);
// Whether some region asks for a gait (so the library is needed at all).
bool any_gait(const std::vector<Region>& regions);

// The character's full-body motion, steps 1–3 (no frames when its time
// track spans no scene frame), blended to `blend`'s clip where it asks.
// Throws base::Error (naming the character) for a path and time track of
// different lengths, fps not positive, or a blend of another size or
// skeleton.
motion::Clip synthesize_full_body(const Character& character, double fps, const LocomotionClip& clip,
                                  const FullBodyOptions& options = {}, FullBodyReport* report = nullptr,
                                  const GaitBlend* blend = nullptr);

}  // namespace troupe::crowd
