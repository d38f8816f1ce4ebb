// Skeleton: joint names, parents in topological order, rest offsets, end
// sites and each joint's BVH channel layout (kept so a clip writes back with
// the channels it was read with).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motion/vec.h"

namespace troupe::motion {

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

std::string_view channel_name(Channel c);
std::optional<Channel> parse_channel(std::string_view name);
inline bool is_position(Channel c) { return c <= Channel::Zposition; }
// 0, 1, 2 for X, Y, Z of either kind.
inline int channel_axis(Channel c) { return static_cast<int>(c) % 3; }

struct Joint {
  std::string name;
  int parent = -1;                // index of the parent joint; −1 for the root
  Vec3 offset;                    // rest translation from the parent, data units (cm)
  std::vector<Channel> channels;  // BVH channel layout, in file order

  bool has_position_channels() const;
  int rotation_channel_count() const;
};

// An End Site: a leaf point (no channels) fixed in its parent joint's frame.
struct EndSite {
  int parent = -1;
  Vec3 offset;
};

class Skeleton {
 public:
  // Joints must be in topological order: every parent index is smaller than
  // its child's, joint 0 is the only root. Throws Error otherwise.
  void add_joint(Joint joint);
  void add_end_site(EndSite site);

  int joint_count() const { return static_cast<int>(joints_.size()); }
  const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }
  Joint& joint(int i) { return joints_[static_cast<std::size_t>(i)]; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<EndSite>& end_sites() const { return end_sites_; }

  // Index of the joint with that exact name, or −1.
  int find(std::string_view name) const;
  // Total channel count of one frame (the number of values on a BVH frame line).
  int channel_count() const;
  std::vector<int> children(int joint) const;

 private:
  std::vector<Joint> joints_;
  std::vector<EndSite> end_sites_;
};

}  // namespace troupe::motion
