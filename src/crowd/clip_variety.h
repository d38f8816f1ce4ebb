// Varied locomotion clips for a crowd (docs/crowd.md, "Locomotion clips"):
// every character gets a clip of the library matched to its speed and turn
// rate, chosen among the acceptable ones so that neighbours and group
// members play different clips (or the same clip at another phase),
// optionally restricted to some styles for the whole scene, a list of
// characters or a region.
//
// Acceptable clips. For a character of speed v (character_speed, at least
// 0.1 m/s) and turn rate ω (character_turn_rate), a clip of speed s and turn
// rate r has the costs
//   speed: |ln(s / v)| / ln(1 + speed_tolerance),  turn: |r·v/s − ω| / turn_tolerance_deg_s
// (r·v/s: its turn per second played at the character's speed, as the
// play rate does, full_body.h). The acceptable clips are those of its
// styles whose speed cost is at most 1 and, of them, those whose turn cost
// is at most 1. When no clip's cost is at most 1, those within 1 of the
// least cost are taken instead (the character is counted in
// ClipChoiceReport::outside_tolerance): a character standing still gets
// the slowest clips, one whose path turns faster than any clip the
// fastest-turning ones.
//
// Neighbours. Two characters are neighbours when they come closer than
// neighbour_distance_m in the same scene frame (proximity.h) or are tied by
// a spatial or temporal interaction (a group walking together). A pair
// weighs the frames they are that close, plus, when tied, the frames they
// are both in the scene: what it costs them to play the same clip.
//
// Choice. Characters are taken in order of start frame (then index); each
// gets, among its acceptable clips, the one of least weight of the
// neighbours that already have it, then the one least used in the scene so
// far, then the one a hash of (seed, its id, the clip's path) ranks first:
// deterministic for a seed, and every acceptable clip gets used. A character whose clip
// neighbours chosen before it also have gets the phase (clip_phase_s) in
// the middle of the widest gap between their phases on the loop (so k of
// them leave it at least loop / 2k from each); the others get phase 0.
// heading_offset_deg is the clip's facing offset, as assign_clips sets.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "crowd/locomotion.h"
#include "crowd/scene.h"

namespace troupe::crowd {

// Styles for some characters: those whose id is in `ids`, or (with `region`
// of at least 3 vertices) those with more than half of their path points
// inside the polygon.
struct StyleRule {
  std::vector<std::string> styles;  // the styles they may play (at least one)
  std::vector<long> ids;
  std::vector<Vec2> region;
};

struct ClipChoiceOptions {
  bool replace = false;  // choose for characters that have a clip too (else only for those without)
  bool vary = true;      // false: the clip of nearest speed (assign_clips), no phases, no styles
  std::uint64_t seed = 1;
  double speed_tolerance = 0.25;      // acceptable: the clip's speed within a factor 1.25 of the character's
  double turn_tolerance_deg_s = 10;   // and its turn rate within 10 deg/s of the character's
  double neighbour_distance_m = 2.0;  // neighbours: closer than this in the same scene frame
  std::vector<std::string> styles;    // every character's styles (empty: every style)
  std::vector<StyleRule> rules;       // a character a rule names takes its styles (the last such rule's)
};

struct ClipChoiceReport {
  int assigned = 0;               // characters given a clip
  int outside_tolerance = 0;      // of them, with no acceptable clip of their styles: the nearest
  int neighbour_pairs = 0;        // pairs of neighbours of which at least one was assigned
  int same_clip_pairs = 0;        // of them, playing the same clip
  int same_phase_pairs = 0;       // of those, with phases less than a tenth of the loop apart
  int tied_pairs = 0;             // neighbour pairs tied by an interaction (group members)
  int tied_same_clip_pairs = 0;   // of them, playing the same clip
  double max_speed_off = 0;       // the largest |clip speed ÷ character speed − 1| of the assigned (walking) ones
  double mean_speed_off = 0;      // its mean
  double max_turn_off_deg_s = 0;  // the largest |r·v/s − ω| of the assigned ones
};

// Chooses clips as above. Throws base::Error for an empty library when a
// character needs a clip, for a style (of `styles` or a rule) that no clip
// of the library has (the message lists the library's styles), and for a
// rule without styles or naming an id the scene does not have.
ClipChoiceReport choose_clips(Scene& scene, const LocomotionLibrary& library, const ClipChoiceOptions& options = {});

// A pair of neighbours: characters a < b (indices), the scene frames they
// are closer than the distance, whether an interaction ties them, and the
// weight above.
struct NeighbourPair {
  int a = 0, b = 0;
  int frames_close = 0;
  bool tied = false;
  long weight = 0;
  friend bool operator==(const NeighbourPair&, const NeighbourPair&) = default;
};

// The neighbour pairs, sorted by (a, b): closer than `distance_m` in some
// scene frame, or tied by an interaction. Validates the scene (throws
// SceneError).
std::vector<NeighbourPair> neighbour_pairs(const Scene& scene, double distance_m);

// How the scene's clips are spread (of `selected` character indices, all
// when empty): distinct clips and the characters per clip, per gait and
// per style. Gait and style are the library's when it has the clip, else
// from the file name (locomotion_gait, else its content; "" outside the
// pattern).
struct ClipSummary {
  int characters = 0;  // counted
  int with_clip = 0;   // of them, with a clip
  std::map<std::string, int> per_clip, per_gait, per_style;
  int distinct() const { return static_cast<int>(per_clip.size()); }
};
ClipSummary summarize_clips(const Scene& scene, const LocomotionLibrary* library = nullptr,
                            const std::vector<int>& selected = {});

}  // namespace troupe::crowd
