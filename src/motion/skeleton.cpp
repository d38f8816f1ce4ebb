#include "motion/skeleton.h"

#include <array>

#include "base/error.h"

namespace troupe::motion {

namespace {
constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};
}

std::string_view channel_name(Channel c) { return kChannelNames[static_cast<std::size_t>(c)]; }

std::optional<Channel> parse_channel(std::string_view name) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i)
    if (kChannelNames[i] == name) return static_cast<Channel>(i);
  return std::nullopt;
}

bool Joint::has_position_channels() const {
  for (Channel c : channels)
    if (is_position(c)) return true;
  return false;
}

int Joint::rotation_channel_count() const {
  int n = 0;
  for (Channel c : channels) n += is_position(c) ? 0 : 1;
  return n;
}

void Skeleton::add_joint(Joint joint) {
  const int index = joint_count();
  if (index == 0 && joint.parent != -1) throw base::Error("skeleton: the first joint must be the root");
  if (index > 0 && (joint.parent < 0 || joint.parent >= index))
    throw base::Error("skeleton: joint '" + joint.name + "' has parent " + std::to_string(joint.parent) +
                      ", expected a joint defined before it");
  joints_.push_back(std::move(joint));
}

void Skeleton::add_end_site(EndSite site) {
  if (site.parent < 0 || site.parent >= joint_count())
    throw base::Error("skeleton: end site has no valid parent joint");
  end_sites_.push_back(site);
}

int Skeleton::find(std::string_view name) const {
  for (int i = 0; i < joint_count(); ++i)
    if (joints_[static_cast<std::size_t>(i)].name == name) return i;
  return -1;
}

int Skeleton::channel_count() const {
  int n = 0;
  for (const auto& j : joints_) n += static_cast<int>(j.channels.size());
  return n;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> out;
  for (int i = joint + 1; i < joint_count(); ++i)
    if (joints_[static_cast<std::size_t>(i)].parent == joint) out.push_back(i);
  return out;
}

}  // namespace troupe::motion
