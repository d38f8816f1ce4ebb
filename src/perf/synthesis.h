// Synthetic performers: sensor streams made from a clip, as a tracker would
// report them for a performer acting out that clip (docs/perf.md, evaluation
// protocol). The performer first holds the calibration pose (and, when asked
// for, the mounting pose), then performs.
#pragma once

#include <cstdint>
#include <vector>

#include "motion/clip.h"
#include "perf/sensor_layout.h"
#include "perf/sensor_stream.h"

namespace troupe::perf {

// Lengths are centimetres whatever the clip's units (synthesize_performance's
// units_per_metre says what those are).
struct PerformerOptions {
  double scale = 1.0;                // performer size ÷ character size
  double heading_deg = 0;            // yaw of the character space in the tracking room
  motion::Vec3 room_offset;          // where the character-space origin lies in the room, cm
  double mount_rotation_deg = 0;     // each sensor is mounted rotated by this angle about a random axis
  double mount_offset_cm = 0;        // ... and displaced this far from its joint in a random direction
  double position_noise_cm = 0.5;    // σ of white noise on positions
  double orientation_noise_deg = 1;  // σ of white noise on orientations, per axis
  double drift_cm_per_s = 0;         // slow drift of positions, in a random direction per sensor
  double drift_deg_per_s = 0;        // slow yaw drift of orientations (gyro drift)
  double dropouts_per_s = 0;         // expected tracking losses per second per sensor
  double dropout_mean_s = 0.2;       // mean length of a loss
  int latency_frames = 0;            // readings report the pose this many frames late
  int calibration_frames = 30;       // frames of the calibration pose before the clip
  int mounting_frames = 0;           // then frames of the mounting pose (t_pose.h), 0: none
  std::uint64_t seed = 1;
};

struct SynthesizedPerformance {
  SensorStream stream;  // room frame, what the tracker reports; #F = calibration_frames + mounting_frames + clip frames
  motion::Clip truth;   // the character's motion, the same #F frames (the holds, then the clip)
  // The true mounting of each sensor (#n), joint frame, character units.
  std::vector<motion::Vec3> mount_offset;
  std::vector<motion::Quat> mount_rotation;
};

// Throws base::Error when the layout names joints the clip's skeleton lacks
// or the calibration pose has another joint count. units_per_metre: the
// clip's units to a metre (the database's units_per_metre()).
SynthesizedPerformance synthesize_performance(const motion::Clip& clip, const SensorLayout& layout,
                                              const motion::Pose& calibration_pose, const PerformerOptions& options,
                                              double units_per_metre);

}  // namespace troupe::perf
