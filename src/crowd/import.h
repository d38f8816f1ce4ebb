// Scenes from real pedestrian trajectories (docs/crowd.md, "troupe crowd import").
//
// The format is told from the content, never from the file name
// (crowd/trajectory_format.h):
//   - ETH/UCY obsmat.txt: "frame id x z y vx vz vy" per line (obsmat.h);
//   - "frame id x y" text of TrajNet, Social-GAN and OpenTraj, spaces or
//     tabs (trajectory_text.h);
//   - CSV: "id,frame,x,y" without a header, or a header naming its columns
//     in any order, with frame numbers or times in seconds (trajectory_csv.h).
// Positions are metres, or image pixels mapped to metres by a homography
// (`homography_path`, homography.h), whatever the format.
//
// Times. A time column in seconds is used as it is. Frame numbers are at
// `source_fps` when it is given; otherwise, for obsmat and frame id x y
// text, the most common frame step between a pedestrian's consecutive
// observations is taken to be 0.4 s (ETH and UCY, and the TrajNet and
// Social-GAN sets derived from them, annotate every 0.4 s: 10 frames of
// 25 fps video, 6 of 15 fps), and for CSV frame numbers are at the scene's
// fps. `source_fps` with a time column in seconds is an error.
//
// Each pedestrian becomes a character: its observations, ordered by time,
// resampled at the scene's frame rate by a Catmull-Rom spline through them
// (positions at the observation times are kept, velocities continuous);
// the time track is its own time in seconds (t_i). Pedestrians with
// fewer than two scene frames are dropped (counted in the report).
//
// Groups (groups.txt: ids walking together) become walking-together
// interactions: for every pair of a group and every `interaction_interval_s`
// of the time both are in the scene, a spatial interaction (eq. 4.1) with
// c and d solved so it holds exactly in the imported scene, and a temporal
// one (eq. 4.2) with g = 0. Only where the pair is actually walking
// together: within `together_within_m` of each other (group members also
// walk apart, join late or leave early) and both walking at least
// `min_walking_speed`. Eq. 4.1 expresses the offset in multiples of the
// partner's tangent: for a partner standing still that tangent is
// millimetres of tracking noise, the offset runs to thousands of tangents
// and the constraint turns a micrometre of deformation into metres.
#pragma once

#include <string>
#include <vector>

#include "crowd/obsmat.h"
#include "crowd/scene.h"
#include "crowd/track_table.h"
#include "crowd/trajectory_csv.h"
#include "crowd/trajectory_format.h"

namespace troupe::crowd {

struct ImportOptions {
  double fps = 30;                      // scene frame rate
  double source_fps = 0;                // frames per second of the file's frame numbers (0: automatic, above)
  std::string homography_path;          // H.txt mapping the file's positions from pixels to metres ("" : metres)
  std::string groups_path;              // groups.txt to read ("" : none)
  double interaction_interval_s = 1.0;  // spacing of the walking-together interactions, seconds
  double together_within_m = 3.0;       // partners further apart than this are not walking together (metres, > 0)
  double min_walking_speed = 0.2;       // nor when either walks slower than this (m/s, ≥ 0)
  std::string clip;                     // clip every character plays (relative to the data folder; may be empty)
};

struct ImportReport {
  std::string format;             // "obsmat", "frame-id-x-y" or "csv" (trajectory_format.h)
  std::string columns;            // a CSV header's columns used, "id,time,x,y" in that role order ("" : no header)
  bool times_in_seconds = false;  // a CSV time column in seconds (source_fps is then 0)
  std::string source_rate;        // how source_fps was found: "--source-fps", "frame step N = 0.4 s" or "--fps"
  std::string homography;         // the homography file the positions went through ("" : none)
  long observations = 0;
  long pedestrians = 0;
  long dropped = 0;                // pedestrians with fewer than two scene frames
  double source_fps = 0;           // as used
  long groups = 0;                 // groups read
  long group_members_missing = 0;  // group ids without a character
  long apart = 0;                  // pair-instants of a group skipped: further apart than together_within_m
  long standing = 0;               // and those skipped with a partner slower than min_walking_speed
};

// The scene of a trajectory file. Throws base::ParseError for malformed
// files and base::Error for unusable options (fps ≤ 0, an interval ≤ 0)
// or a file without any usable pedestrian.
Scene import_trajectories(const std::string& path, const ImportOptions& options, ImportReport* report = nullptr);

// The same from already parsed points (`source_fps` > 0 required;
// `options.source_fps` and `homography_path` are not looked at).
Scene scene_from_tracks(std::vector<TrackPoint> points, double source_fps, const std::vector<Group>& groups,
                        const ImportOptions& options, ImportReport* report = nullptr);
// And from points stamped with seconds.
Scene scene_from_timed(std::vector<TimedPoint> points, const std::vector<Group>& groups, const ImportOptions& options,
                       ImportReport* report = nullptr);

}  // namespace troupe::crowd
