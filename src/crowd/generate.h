// Generated scenes for benchmarks and tests (docs/crowd.md, "troupe crowd generate";
// thesis table 4.2 and fig. 4.8).
//
// Every kind is deterministic: the same kind, seed and fps give the same
// scene bit for bit on every platform (std::mt19937_64 mapped to uniform and
// normal numbers by our own code, not by the standard library's
// distributions). Every scene passes validate(); every character walks
// along a smooth path (at 1.0–1.6 m/s but in the slower group clips below); its time track is its own time
// (t_i = (start_frame + i) / fps); its clip is left empty (a later step
// assigns a locomotion clip) and its heading offset is 0.
//
// Characters walk in groups: a formation of rows and columns (1 m apart,
// 0.9 m in the dense group) moving together along a gently curving spine,
// each member wandering a few centimetres about its place. Members of one
// group never come closer than 0.5 m to each other.
//
// The kinds:
//   table-4.2a … table-4.2d  the four scene sizes of thesis table 4.2:
//       78 / 118 / 398 / 600 characters with exactly 14,040 / 21,240 /
//       71,640 / 230,600 path points: 180 points (6 s at 30 fps) each in
//       a–c; in d, 400 characters of 384 points and 200 of 385 (the
//       characters of one group have one length). Groups of about 10 in 2
//       or 3 columns, one group per cell of a jittered grid, headed every
//       way. A spatial interaction (eq. 4.1, c and d solved from the
//       generated positions, so it holds exactly) every second between
//       neighbours in a formation (side by side and one behind the other),
//       and a temporal one (eq. 4.2, g = 0) at the middle of the path
//       between consecutive members of a group. The point counts do not
//       depend on fps (the scene lasts points / fps seconds).
//   crossing  fig. 4.8: 100 characters in four groups of 25 (5 × 5, 1 m
//       apart) entering a 10 m square from the west, east, south and north,
//       heading across, 12 s; the groups meet in the middle, so many pairs
//       come closer than 0.5 m (the collision-avoidance benchmark resolves
//       them). Four obstacles, the blocks at the corners of the crossing,
//       make it a crossroads of two 10 m streets. No interactions.
//   dense-group  one dense group: 40 characters in 5 columns × 8 rows,
//       0.9 m apart, 20 s, turning left by about 60°; a spatial and a
//       temporal interaction every 0.5 s between every pair of neighbours.
//   The group motion clips (thesis §4.6's Small Town is built from them by
//   copying, pasting and stitching; the edit op "generate" adds one): one
//   group centred near the origin heading +x from t = 0, 20 s, a spatial and
//   a temporal interaction every 0.5 s between neighbours.
//     walk-straight  12 in 4 rows of 3, 1 m apart, 1.2–1.4 m/s
//     walk-turn      the same, turning left by 90° over the 20 s (starts at the origin)
//     chatting       3 side by side, 0.8 m apart, strolling at 0.7–0.9 m/s
//     loiterers      2 side by side at 0.4–0.5 m/s, weaving back and forth (starts at the origin)
//     straight-run   60 runners in 12 rows of 5, 1.2 m apart, 3.2–3.4 m/s, dead straight (Racing Track);
//                    tied to the runners beside them only, so the rows may fall apart
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "crowd/scene.h"

namespace troupe::crowd {

enum class GeneratedKind {
  table_4_2_a,
  table_4_2_b,
  table_4_2_c,
  table_4_2_d,
  crossing,
  dense_group,
  walk_straight,
  walk_turn,
  chatting,
  loiterers,
  straight_run
};

struct GeneratedKindInfo {
  GeneratedKind kind;
  std::string_view name;         // as on the command line, e.g. "table-4.2a"
  std::string_view description;  // one line for --help
};

// Every kind, in the order above.
std::span<const GeneratedKindInfo> generated_kinds();

// The kind of a name ("table-4.2a", …, "crossing", "dense-group", "walk-straight", …); nullopt
// for any other name.
std::optional<GeneratedKind> parse_generated_kind(std::string_view name);

std::string_view generated_kind_name(GeneratedKind kind);

// The names of every kind, comma separated (for error messages).
std::string generated_kind_names();

struct GenerateOptions {
  double fps = 30;         // scene frames per second (1 ≤ fps ≤ 1000)
  std::uint64_t seed = 1;  // the random layout, speeds and wander
};

// The scene of `kind`. Throws base::Error for an fps outside [1, 1000]
// (or not a number).
Scene generate_scene(GeneratedKind kind, const GenerateOptions& options = {});

}  // namespace troupe::crowd
