// Sensor layout: which joint each 6-DOF sensor rides on and how it is
// mounted there. The default is the thesis's five: pelvis, both hands, both
// ankles. Layouts are JSON files:
//
//   {"sensors": [
//     {"name": "pelvis", "joint": "Hips"},
//     {"name": "hand_l", "joint": "Hand_L", "offset": [0, 0, 0], "rotation": [1, 0, 0, 0]},
//     ...]}
//
// offset: the sensor's position in the joint's frame (data units, cm);
// rotation: the sensor frame relative to the joint frame, quaternion (w, x, y, z).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motion/skeleton.h"
#include "motion/vec.h"

namespace troupe::perf {

inline constexpr int kMaxSensors = 8;

struct SensorSite {
  std::string name;   // e.g. "hand_l"
  std::string joint;  // skeleton joint name, e.g. "Hand_L"
  motion::Vec3 offset;
  motion::Quat rotation;
};

struct SensorLayout {
  std::vector<SensorSite> sites;  // 1 to kMaxSensors; sites[0] is the pelvis (body frame origin)

  int size() const { return static_cast<int>(sites.size()); }
  // The joint index of every site. Throws motion::Error naming the missing joints.
  std::vector<int> joint_indices(const motion::Skeleton& skeleton) const;
  // The sites with these names, in layout order (the pelvis is always kept
  // first). Throws motion::Error for an unknown name.
  SensorLayout subset(const std::vector<std::string>& names) const;
  std::vector<std::string> names() const;
};

// pelvis → Hips, hand_l → Hand_L, hand_r → Hand_R, ankle_l → Foot_L, ankle_r → Foot_R.
SensorLayout default_layout();

// Throws motion::ParseError naming the file and what was expected.
SensorLayout parse_layout_json(std::string_view text, const std::string& source_name);
SensorLayout read_layout_file(const std::string& path);
std::string layout_to_json(const SensorLayout& layout);

}  // namespace troupe::perf
