// Which live tracker is which sensor of the database's layout. A map file
// (perf live --map trackers.json) names them:
//
//   {"trackers": {"LHR-1A2B3C4D": "pelvis", "LHR-5E6F7A8B": "hand_l", ...}}
//
// Without one, the first T-pose assigns them (assign_by_t_pose): the
// trackers' heights and sides are matched to those of the layout's sensors
// in the database's calibration pose, with the performer facing +Z of the
// tracking space (Unity's forward, the way VR play spaces are set up).
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motion/vec.h"
#include "perf/sensor_layout.h"

namespace troupe::perf_live {

struct TrackerMap {
  std::map<std::string, int> sensor_of;  // tracker name → layout index
  // The map as a map file says it, for printing and saving.
  std::string to_json(const perf::SensorLayout& layout) const;
};

// Throws base::ParseError (file, line, what was expected) for malformed
// JSON, a sensor the layout does not have, or one named twice.
TrackerMap parse_tracker_map(std::string_view text, const std::string& name, const perf::SensorLayout& layout);
TrackerMap read_tracker_map(const std::string& path, const perf::SensorLayout& layout);

// `trackers`: names and room positions (troupe's frame, Y up) of as many
// trackers as the layout has sensors, held in the calibration pose;
// `sites`: the layout's sensors' positions in the database's calibration
// pose (character space, facing +Z). Both sets are centred and scaled to
// their spread, then the assignment with the least squared distance in
// height and side (x) wins (every permutation: #n ≤ 8). Throws base::Error
// when the counts differ or a position is not finite.
TrackerMap assign_by_t_pose(std::span<const std::string> trackers, std::span<const motion::Vec3> tracker_positions,
                            std::span<const motion::Vec3> sites);

}  // namespace troupe::perf_live
