// Locomotion clips for the crowd's characters (docs/crowd.md, "Locomotion clips": "Each
// character carries a mocap clip (e.g. a walk cycle matched to its speed)
// so full-body output exists").
//
// A locomotion clip is a mocap clip (cm, Y up, ground plane XZ) analysed
// once:
//   - the pelvis: the joint that carries the travel ("Hips"; in the shared
//     mocap the BVH root joint_Root stands still in the walks and travels
//     in the runs, Hips is under it either way);
//   - its steady part: the longest run of frames whose pelvis ground speed
//     (over ±0.5 s) is within ±20 % of the clip's 80th-percentile speed,
//     which leaves out starting and stopping;
//   - the cyclic segment [loop_first, loop_last] inside it, at least
//     `min_loop_s` long: the pair of frames whose poses are nearest, pose
//     distance = RMS over the pelvis and the joints below it of the
//     difference of joint positions
//     relative to the pelvis's ground point plus 3 × the difference of their
//     per-frame displacements (cm), so the two ends agree in pose and in
//     motion. Playing frames loop_first … loop_last − 1 over and over is
//     a seamless loop of whole gait cycles;
//   - speed: the pelvis's ground displacement over the loop ÷ its
//     duration (m/s), and the direction of travel;
//   - facing: the mean over the loop of the horizontal direction the hips
//     face (perpendicular to right hip → left hip, crowd/foot_contacts.h
//     finds the legs); facing_offset_deg = facing − travel, so a forward
//     walk has an offset near 0 and a walk backwards one near 180.
//
//   - a turning clip (options.turning; the loaders set it for a file
//     name whose content names a turn, e.g. walk-turn-left): the loop
//     ends are matched in each frame's own heading (the features turned
//     by minus the frame's facing), so a loop can turn, and the loop must
//     hold the frame where the facing turns fastest (over ±0.5 s);
//     turn_deg = the facing's change from loop_first to loop_last
//     (unwrapped); the speed is the chord's over the loop × (φ/2)/sin(φ/2)
//     (φ = turn_deg, the arc of a circle) and the travel the chord's
//     direction. A clip that is not turning has turn_deg = 0.
//
// Angles on the ground are in the scene's convention: a BVH ground
// direction (X, Z) is the scene direction (x, y) = (X, Z), at angle
// atan2(y, x) (degrees, counter-clockwise from +x toward +y). A clip's
// turn is in that convention too: it plays without turning its feet
// against the ground on a path whose direction turns the same way
// (full_body.h, Placement).
//
// The library (load_locomotion_library) is taken from the data folder's
// mocap/*/ folders by the file names dataset-N_{content}_{style}_{id}.bvh.
// LocomotionLibraryKind::all (the default): every file whose content is a
// walk, run or dash (walk, walk-*, run, run-*, dash, dash-*), in every
// style, whose loop is found, whose loop ends are at most
// max_loop_error_cm apart and whose facing is within
// max_facing_offset_deg of its travel (a walk sideways or backwards is
// not a pedestrian's); the files are analysed in parallel. The others are
// listed in `skipped` with the reason. LocomotionLibraryKind::classic
// (the four-gait library of before):
//   slow-walk  walk, style "old"      walk  walk, style "normal"
//   run        run,  style "normal"   dash  dash, style "normal"
// for each gait and folder the lowest id whose loop is found, so with the
// shared data it holds six clips from 0.7 to 4.3 m/s.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "crowd/scene.h"
#include "motion/clip.h"

namespace troupe::crowd {

struct LocomotionClip {
  std::string gait;     // "walk", "run", "dash" (the classic library: also "slow-walk"; or what the caller named it)
  std::string content;  // the file name's content field, e.g. "walk", "walk-turn-left" ("" outside the pattern)
  std::string style;    // the file name's style field, e.g. "normal", "tired" ("" outside the pattern)
  std::string path;     // relative to the data folder, e.g. "mocap/bandai1/dataset-1_walk_normal_001.bvh"
  motion::Clip clip;    // as read: cm, Y up
  int pelvis = 0;       // joint carrying the travel
  int loop_first = 0;   // cyclic segment: frames [loop_first, loop_last),
  int loop_last = 0;    //   pose(loop_last) ≈ pose(loop_first)
  double loop_error_cm = 0;      // pose distance between the loop's two ends, cm
  double speed = 0;              // mean ground speed of the pelvis over the loop, m/s
  double travel_deg = 0;         // direction of travel over the loop (scene convention), degrees
  double facing_offset_deg = 0;  // mean facing minus travel, degrees in (−180, 180]
  double turn_deg = 0;           // change of the facing over the loop, degrees (0: not a turning clip)

  double loop_seconds() const { return (loop_last - loop_first) * clip.frame_time; }
  // Facing of the clip on the ground (travel + offset) at the middle of the loop, degrees.
  double facing_deg() const { return travel_deg + facing_offset_deg; }
  // How fast it turns, degrees per second of the clip (scene convention: + counter-clockwise).
  double turn_rate_deg_s() const { return loop_seconds() > 0 ? turn_deg / loop_seconds() : 0.0; }
  // The clip's own turn at clip time t (seconds, looped as sample_loop
  // does) relative to the middle of the loop, degrees: turn_rate × (t in
  // the loop − half the loop). 0 for a clip that does not turn.
  double turn_at(double t) const;
};

enum class LocomotionLibraryKind { all, classic };

struct LocomotionOptions {
  double min_loop_s = 0.5;  // shortest cyclic segment, seconds
  bool turning = false;     // analyze_locomotion: a turning clip (the loaders set it from the file name)
  // load_locomotion_library:
  LocomotionLibraryKind library = LocomotionLibraryKind::all;
  double max_loop_error_cm = 20;      // a clip whose loop ends are further apart is skipped
  double max_facing_offset_deg = 15;  // all: a clip facing further from its travel is skipped
};

// The file name's fields: dataset-N_{content}_{style}_{id}.bvh → {content,
// style, id}; all empty when the name does not follow the pattern.
struct DatasetName {
  std::string content, style, id;
};
DatasetName parse_dataset_name(const std::string& file_name);

// Whether a content field names locomotion (walk, walk-*, run, run-*,
// dash, dash-*), its gait ("walk", "run", "dash"; "" when not), and
// whether it names a turn (contains "turn").
std::string locomotion_gait(const std::string& content);
bool content_turns(const std::string& content);

// The pelvis of a skeleton: "Hips", "hips", "Pelvis" or "pelvis", else the
// root joint 0.
int find_pelvis(const motion::Skeleton& skeleton);

// Analyses a clip as above. Throws base::Error naming `path` when the
// clip has fewer than 3 frames, does not travel, or has no steady part long
// enough for a loop.
LocomotionClip analyze_locomotion(motion::Clip clip, std::string path, std::string gait,
                                  const LocomotionOptions& options = {});

// Reads `data_dir`/`relative_path` (BVH) and analyses it (as turning when
// its content names a turn); the gait is locomotion_gait of the file
// name's content field, else the content, else "clip" when the name does
// not follow the dataset pattern; content and style from the name.
// Throws base::ParseError / base::Error.
LocomotionClip load_locomotion_clip(const std::string& data_dir, const std::string& relative_path,
                                    const LocomotionOptions& options = {});

struct LocomotionLibrary {
  std::string data_dir;
  std::vector<LocomotionClip> clips;  // ordered by speed (then path)
  std::vector<std::string> skipped;   // "path: why" for candidates that could not be used, by path
  double load_seconds = 0;            // wall time load_locomotion_library took

  // The clip with that data-folder-relative path, or nullptr.
  const LocomotionClip* find(std::string_view path) const;
  // The clip whose speed is nearest `speed_m_s` (the slower on a tie).
  // Throws base::Error when the library is empty.
  const LocomotionClip& closest(double speed_m_s) const;
  // The styles of its clips, sorted, each once ("" left out).
  std::vector<std::string> styles() const;
};

// The library above from `data_dir`. Throws base::Error when
// `data_dir`/mocap holds no usable candidate, naming the folder and the
// file names it looked for.
LocomotionLibrary load_locomotion_library(const std::string& data_dir, const LocomotionOptions& options = {});

// A character's own speed: the median over its path of the speed between
// consecutive points, m/s of scene time (fps frames per second).
double character_speed(const Character& character, double fps);

// A character's own turn rate: the median over its path points where it
// walks (at least 0.2 m/s) of the change of its direction of travel over
// ±0.5 s per second, degrees per second of scene time (scene convention:
// + counter-clockwise); 0 when it never walks.
double character_turn_rate(const Character& character, double fps);

// The nearest-speed assignment (no variety; crowd/clip_variety.h has the
// varied one): gives every character whose clip is empty (every
// character, with `replace`) the library clip nearest its speed, and
// heading_offset_deg = that clip's facing offset; clip_phase_s is left
// as it is. Returns the number of characters assigned.
// Throws base::Error when the library is empty and some character needs
// a clip.
int assign_clips(Scene& scene, const LocomotionLibrary& library, bool replace = false);

}  // namespace troupe::crowd
