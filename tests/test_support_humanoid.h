// A hand-built humanoid for unit tests: the shared data's skeleton in shape
// (cm, facing +Z, left = +X), its rest pose a T-pose (arms out sideways).
#pragma once

#include <map>
#include <string>

#include "motion/skeleton.h"

namespace troupe::test {

// `rename` maps a joint's name to the one to give it (a Mixamo or Blender
// spelling, say).
inline motion::Skeleton body(const std::map<std::string, std::string>& rename = {}) {
  motion::Skeleton s;
  const auto add = [&](const std::string& name, const std::string& parent, motion::Vec3 offset) {
    int p = -1;
    for (int j = 0; j < s.joint_count(); ++j)
      if (s.joint(j).name == (rename.count(parent) ? rename.at(parent) : parent)) p = j;
    s.add_joint({rename.count(name) ? rename.at(name) : name, p, offset, {}});
  };
  add("joint_Root", "", {0, 0, 0});
  add("Hips", "joint_Root", {0, 95, 0});
  add("Spine", "Hips", {0, 10, 0});
  add("Chest", "Spine", {0, 20, 0});
  add("Neck", "Chest", {0, 20, 0});
  add("Head", "Neck", {0, 10, 0});
  for (const char* side : {"L", "R"}) {
    const double x = side[0] == 'L' ? 1 : -1;
    const std::string s_ = std::string("_") + side;
    add("Shoulder" + s_, "Chest", {x * 5, 15, 0});
    add("UpperArm" + s_, "Shoulder" + s_, {x * 12, 0, 0});
    add("LowerArm" + s_, "UpperArm" + s_, {x * 28, 0, 0});
    add("Hand" + s_, "LowerArm" + s_, {x * 25, 0, 0});
  }
  for (const char* side : {"L", "R"}) {
    const double x = side[0] == 'L' ? 1 : -1;
    const std::string s_ = std::string("_") + side;
    add("UpperLeg" + s_, "Hips", {x * 9, -5, 0});
    add("LowerLeg" + s_, "UpperLeg" + s_, {0, -42, 0});
    add("Foot" + s_, "LowerLeg" + s_, {0, -40, 0});
    add("Toes" + s_, "Foot" + s_, {0, -6, 12});
  }
  return s;
}

}  // namespace troupe::test
