// Scenes from real pedestrian trajectories (docs/crowd.md, "troupe crowd import").
//
// Two formats, told apart by the content (never by the file name):
//   - ETH/UCY obsmat.txt: "frame id x z y vx vz vy" per line (obsmat.h);
//     frame numbers are video frames. The annotation interval of both
//     datasets is 0.4 s: unless `source_fps` is given, the most common
//     frame step between a pedestrian's consecutive observations is taken
//     to be 0.4 s.
//   - plain CSV "id,frame,x,y" (a header line is allowed), metres; frame
//     numbers at `source_fps` (default: the scene's fps).
//
// Each pedestrian becomes a character: its observations, ordered by time,
// resampled at the scene's frame rate by a Catmull-Rom spline through them
// (positions at the observation times are kept, velocities continuous);
// the time track is its own time (t_i = frame / fps). Pedestrians with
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

namespace troupe::crowd {

struct ImportOptions {
  double fps = 30;                      // scene frame rate
  double source_fps = 0;                // frames per second of the file's frame numbers (0: automatic, above)
  std::string groups_path;              // groups.txt to read ("" : none)
  double interaction_interval_s = 1.0;  // spacing of the walking-together interactions, seconds
  double together_within_m = 3.0;       // partners further apart than this are not walking together (metres, > 0)
  double min_walking_speed = 0.2;       // nor when either walks slower than this (m/s, ≥ 0)
  std::string clip;                     // clip every character plays (relative to the data folder; may be empty)
};

struct ImportReport {
  std::string format;  // "obsmat" or "csv"
  long observations = 0;
  long pedestrians = 0;
  long dropped = 0;                // pedestrians with fewer than two scene frames
  double source_fps = 0;           // as used
  long groups = 0;                 // groups read
  long group_members_missing = 0;  // group ids without a character
  long apart = 0;                  // pair-instants of a group skipped: further apart than together_within_m
  long standing = 0;               // and those skipped with a partner slower than min_walking_speed
};

// One observation of a trajectory: pedestrian id, frame number, position (m).
struct TrackPoint {
  long id = 0;
  long frame = 0;
  double x = 0, y = 0;
};

// "obsmat" or "csv" from the first non-empty, non-comment line; throws
// base::ParseError naming the line when it is neither.
std::string detect_trajectory_format(std::string_view text, const std::string& source_name);

// Plain CSV "id,frame,x,y"; throws base::ParseError naming the line and
// what was expected.
std::vector<TrackPoint> parse_trajectory_csv(std::string_view text, const std::string& source_name);

// The scene of a trajectory file. Throws base::ParseError for malformed
// files and base::Error for unusable options (fps ≤ 0, an interval ≤ 0)
// or a file without any usable pedestrian.
Scene import_trajectories(const std::string& path, const ImportOptions& options, ImportReport* report = nullptr);

// The same from already parsed points (`source_fps` > 0 required).
Scene scene_from_tracks(std::vector<TrackPoint> points, double source_fps, const std::vector<Group>& groups,
                        const ImportOptions& options, ImportReport* report = nullptr);

}  // namespace troupe::crowd
