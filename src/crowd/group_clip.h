// Group motion clips (thesis §4.1 and the Small Town scene of §4.6: crowds
// are built "by translating, rotating, deforming, stitching, cropping,
// dividing, copying and pasting" group motion clips): the characters a
// cage encloses, cut out of the scene with the interactions among them,
// and put back elsewhere in space and time.
//
// Units: metres on the ground plane, seconds, degrees counter-clockwise.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// A piece of a scene: characters (their paths, time tracks and clips as
// they were) and the interactions whose two ends both lie in it, with
// character indices into `characters` and point indices into their paths.
struct GroupClip {
  double fps = 30;
  std::vector<Character> characters;  // ids as in the source scene
  std::vector<SpatialInteraction> spatial;
  std::vector<TemporalInteraction> temporal;

  long long path_points() const;
  Vec2 centroid() const;      // mean of every path point, metres (0, 0 when empty)
  double first_time() const;  // earliest time-track value, seconds (0 when empty)
  friend bool operator==(const GroupClip&, const GroupClip&) = default;
};

// The points cage `cage` encloses (cage_binding.h's rule), as a group
// clip: every run of consecutive enclosed points of a character (≥ 2
// points) becomes one character of the clip, so a cage around whole
// paths copies whole characters and one across them copies the parts
// inside. Throws base::Error for a cage index out of range or a cage
// that encloses no run of two points.
GroupClip copy_group(const Scene& scene, int cage);

// Characters (scene indices, each once) whole, with the interactions among
// them. Throws base::Error for an index out of range or a repeat.
GroupClip copy_characters(const Scene& scene, const std::vector<int>& characters);

// A similarity in space and an affine map in time:
//   p ↦ pivot + scale·R(rotation)·(p − pivot) + offset
//   t ↦ time_pivot + time_scale·(t − time_pivot) + time_offset
// No pivot (the default) means the clip's centroid (space) or its first
// time (time). Rotation and uniform scale keep eq. 4.1's coefficients
// (they are relative to the path tangent); eq. 4.2's gap scales with
// time_scale.
struct GroupTransform {
  Vec2 offset;
  double rotation_deg = 0;
  double scale = 1;  // > 0
  std::optional<Vec2> pivot;
  double time_offset = 0;  // seconds
  double time_scale = 1;   // > 0
  std::optional<double> time_pivot;
  friend bool operator==(const GroupTransform&, const GroupTransform&) = default;

  bool is_identity_in_space() const { return offset == Vec2{} && rotation_deg == 0 && scale == 1; }
  bool is_identity_in_time() const { return time_offset == 0 && time_scale == 1; }
};

// The same transform with its missing pivots set to `centroid` and
// `first_time`. Throws base::Error for a non-finite value or a scale that
// is not positive.
GroupTransform resolve_pivots(GroupTransform t, Vec2 centroid, double first_time);
Vec2 transform_point(const GroupTransform& t, Vec2 p);  // pivots resolved
double transform_time(const GroupTransform& t, double time);

// Per-character jitter for duplicate_with_variation: each pasted character
// moves by a uniform offset in a disc of `position` metres and in time by
// a uniform shift in ±`time` seconds (characters tied by interactions,
// directly or through others, share one draw, so their eq. 4.1 and 4.2
// ties hold); with `clip` its clip is cleared so
// the locomotion library assigns one afresh (matched to its speed and
// varied among neighbours). Deterministic in `seed`.
struct GroupVariation {
  double position = 0;  // metres, ≥ 0
  double time = 0;      // seconds, ≥ 0
  bool clip = false;
  std::uint64_t seed = 1;
  friend bool operator==(const GroupVariation&, const GroupVariation&) = default;
};

// Adds the clip's characters to the scene, transformed (then jittered),
// with new ids from `first_id` on (≤ 0: one past the scene's largest id)
// and its interactions; start_frame moves with each character's first
// time. The track order, when the scene has one, lists them last. Returns
// the new characters' indices. Throws base::Error for an empty clip, a
// clip at another frame rate, a bad transform or variation; the scene is
// then unchanged. The caller validates the result.
std::vector<int> paste_group(Scene& scene, const GroupClip& clip, const GroupTransform& transform,
                             const GroupVariation& variation = {}, long first_id = 0);

}  // namespace troupe::crowd
