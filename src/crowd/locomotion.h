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
// Angles on the ground are in the scene's convention: a BVH ground
// direction (X, Z) is the scene direction (x, y) = (X, Z), at angle
// atan2(y, x) (degrees, counter-clockwise from +x toward +y).
//
// The library (load_locomotion_library) is taken from the data folder's
// mocap/*/ folders by the file names dataset-N_{content}_{style}_{id}.bvh:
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
  std::string gait;              // "slow-walk", "walk", "run", "dash" (or what the caller named it)
  std::string path;              // relative to the data folder, e.g. "mocap/bandai1/dataset-1_walk_normal_001.bvh"
  motion::Clip clip;             // as read: cm, Y up
  int pelvis = 0;                // joint carrying the travel
  int loop_first = 0;            // cyclic segment: frames [loop_first, loop_last),
  int loop_last = 0;             //   pose(loop_last) ≈ pose(loop_first)
  double loop_error_cm = 0;      // pose distance between the loop's two ends, cm
  double speed = 0;              // mean ground speed of the pelvis over the loop, m/s
  double travel_deg = 0;         // direction of travel over the loop (scene convention), degrees
  double facing_offset_deg = 0;  // mean facing minus travel, degrees in (−180, 180]

  double loop_seconds() const { return (loop_last - loop_first) * clip.frame_time; }
  // Facing of the clip on the ground (travel + offset), degrees.
  double facing_deg() const { return travel_deg + facing_offset_deg; }
};

struct LocomotionOptions {
  double min_loop_s = 0.5;  // shortest cyclic segment, seconds
};

// The pelvis of a skeleton: "Hips", "hips", "Pelvis" or "pelvis", else the
// root joint 0.
int find_pelvis(const motion::Skeleton& skeleton);

// Analyses a clip as above. Throws base::Error naming `path` when the
// clip has fewer than 3 frames, does not travel, or has no steady part long
// enough for a loop.
LocomotionClip analyze_locomotion(motion::Clip clip, std::string path, std::string gait,
                                  const LocomotionOptions& options = {});

// Reads `data_dir`/`relative_path` (BVH) and analyses it; the gait is the
// file name's content field (or "clip" when the name does not follow the
// dataset pattern). Throws base::ParseError / base::Error.
LocomotionClip load_locomotion_clip(const std::string& data_dir, const std::string& relative_path,
                                    const LocomotionOptions& options = {});

struct LocomotionLibrary {
  std::string data_dir;
  std::vector<LocomotionClip> clips;  // ordered by speed
  std::vector<std::string> skipped;   // "path: why" for candidates that could not be used

  // The clip with that data-folder-relative path, or nullptr.
  const LocomotionClip* find(std::string_view path) const;
  // The clip whose speed is nearest `speed_m_s` (the slower on a tie).
  // Throws base::Error when the library is empty.
  const LocomotionClip& closest(double speed_m_s) const;
};

// The library above from `data_dir`. Throws base::Error when
// `data_dir`/mocap holds no usable candidate, naming the folder and the
// file names it looked for.
LocomotionLibrary load_locomotion_library(const std::string& data_dir, const LocomotionOptions& options = {});

// A character's own speed: the median over its path of the speed between
// consecutive points, m/s of scene time (fps frames per second).
double character_speed(const Character& character, double fps);

// Gives every character whose clip is empty (every character, with
// `replace`) the library clip nearest its speed, and heading_offset_deg =
// that clip's facing offset. Returns the number of characters assigned.
// Throws base::Error when the library is empty and some character needs
// a clip.
int assign_clips(Scene& scene, const LocomotionLibrary& library, bool replace = false);

}  // namespace troupe::crowd
