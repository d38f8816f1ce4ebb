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
//
// Any non-empty set of sensors works. The FIRST sensor anchors the body frame
// (its horizontal position and its yaw, body_frame.h): put the pelvis first
// when the layout has one. Without a sensor on the skeleton's pelvis joint
// (pelvis_joint()) the model also predicts where the pelvis is relative to
// that first sensor (motion_database.h), and IK pins only the limbs that
// carry a sensor.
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
  std::vector<SensorSite> sites;  // 1 to kMaxSensors; sites[0] anchors the body frame

  int size() const { return static_cast<int>(sites.size()); }
  // The joint index of every site. Throws base::Error naming the missing joints.
  std::vector<int> joint_indices(const motion::Skeleton& skeleton) const;
  // Exactly the sites with these names, in layout order (so the pelvis, when
  // kept, stays first). Throws base::Error for an unknown or repeated name
  // or an empty list.
  SensorLayout subset(const std::vector<std::string>& names) const;
  std::vector<std::string> names() const;
};

// The skeleton's pelvis: the first joint, walking down from the root, with
// more than one child (Hips under joint_Root in the Bandai rig; the root
// itself when it branches or when nothing does). The joint evaluation aligns
// roots on and the one the model places when no sensor rides on it.
int pelvis_joint(const motion::Skeleton& skeleton);

// The index of the site riding on `joint` (#n site_joints), or −1.
int site_on_joint(const std::vector<int>& site_joints, int joint);

// pelvis → Hips, hand_l → Hand_L, hand_r → Hand_R, ankle_l → Foot_L, ankle_r → Foot_R.
SensorLayout default_layout();

// Throws base::ParseError naming the file and what was expected.
SensorLayout parse_layout_json(std::string_view text, const std::string& source_name);
SensorLayout read_layout_file(const std::string& path);
std::string layout_to_json(const SensorLayout& layout);

}  // namespace troupe::perf
