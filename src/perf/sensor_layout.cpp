#include "perf/sensor_layout.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"

namespace troupe::perf {

using base::Error;
using base::ParseError;

std::vector<int> SensorLayout::joint_indices(const motion::Skeleton& skeleton) const {
  std::vector<int> out;
  std::string missing;
  for (const auto& s : sites) {
    const int j = skeleton.find(s.joint);
    if (j < 0) missing += (missing.empty() ? "" : ", ") + s.joint + " (sensor " + s.name + ")";
    out.push_back(j);
  }
  if (!missing.empty()) throw base::Error("sensor layout: the skeleton has no joint " + missing);
  return out;
}

SensorLayout SensorLayout::subset(const std::vector<std::string>& wanted) const {
  if (wanted.empty()) throw base::Error("sensor layout: a subset needs at least one sensor name");
  for (std::size_t i = 0; i < wanted.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (wanted[i] == wanted[k])
        throw base::Error("sensor layout: sensor '" + wanted[i] + "' is named twice in the subset");
  for (const auto& w : wanted) {
    bool known = false;
    for (const auto& s : sites) known = known || s.name == w;
    if (!known) {
      std::string all;
      for (const auto& s : sites) all += (all.empty() ? "" : ", ") + s.name;
      throw base::Error("sensor layout: no sensor named '" + w + "' (the layout has " + all + ")");
    }
  }
  SensorLayout out;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    bool keep = false;
    for (const auto& w : wanted) keep = keep || sites[i].name == w;
    if (keep) out.sites.push_back(sites[i]);
  }
  return out;
}

std::vector<std::string> SensorLayout::names() const {
  std::vector<std::string> out;
  for (const auto& s : sites) out.push_back(s.name);
  return out;
}

int pelvis_joint(const motion::Skeleton& skeleton) {
  const int J = skeleton.joint_count();
  if (J == 0) return -1;
  std::vector<int> children(static_cast<std::size_t>(J), 0);
  for (int j = 1; j < J; ++j) ++children[static_cast<std::size_t>(skeleton.joint(j).parent)];
  int j = 0;
  while (children[static_cast<std::size_t>(j)] == 1) {
    int next = -1;
    for (int c = j + 1; c < J && next < 0; ++c)
      if (skeleton.joint(c).parent == j) next = c;
    j = next;
  }
  // A chain without any branch: the root.
  return children[static_cast<std::size_t>(j)] == 0 ? 0 : j;
}

int site_on_joint(const std::vector<int>& site_joints, int joint) {
  for (std::size_t i = 0; i < site_joints.size(); ++i)
    if (site_joints[i] == joint) return static_cast<int>(i);
  return -1;
}

SensorLayout default_layout() {
  SensorLayout l;
  l.sites = {{"pelvis", "Hips", {}, {}},
             {"hand_l", "Hand_L", {}, {}},
             {"hand_r", "Hand_R", {}, {}},
             {"ankle_l", "Foot_L", {}, {}},
             {"ankle_r", "Foot_R", {}, {}}};
  return l;
}

namespace {
SensorLayout parse_layout(std::string_view text, const std::string& name) {
  const nlohmann::json j = base::parse_json_strict(text, name);
  // An error at a JSON location ("sensors[2].offset") names its line.
  const auto fail = [&](const std::string& where, const std::string& what) {
    // The document as a whole: its first line.
    return base::ParseError(name, std::max(1L, base::json_line_of(text, where)), what);
  };
  if (!j.is_object() || !j.contains("sensors") || !j["sensors"].is_array())
    throw fail("", "expected an object with a \"sensors\" array");
  const auto& arr = j["sensors"];
  if (arr.empty() || arr.size() > static_cast<std::size_t>(kMaxSensors))
    throw fail("sensors",
               "expected 1 to " + std::to_string(kMaxSensors) + " sensors, got " + std::to_string(arr.size()));
  SensorLayout l;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const auto& s = arr[i];
    const std::string at = "sensors[" + std::to_string(i) + "]";
    const std::string where = "sensor " + std::to_string(i + 1);
    if (!s.is_object() || !s.contains("name") || !s["name"].is_string() || !s.contains("joint") ||
        !s["joint"].is_string())
      throw fail(at, where + ": expected an object with string \"name\" and \"joint\"");
    SensorSite site;
    site.name = s["name"].get<std::string>();
    site.joint = s["joint"].get<std::string>();
    if (!seen.insert(site.name).second)
      throw fail(at + ".name", where + ": sensor name '" + site.name + "' appears twice");
    if (s.contains("offset")) {
      const auto& o = s["offset"];
      if (!o.is_array() || o.size() != 3 || !o[0].is_number() || !o[1].is_number() || !o[2].is_number())
        throw fail(at + ".offset", where + ": expected \"offset\" as [x, y, z]");
      site.offset = {o[0].get<double>(), o[1].get<double>(), o[2].get<double>()};
      for (int k = 0; k < 3; ++k)
        if (!(std::fabs(site.offset[k]) <= 1e4))
          throw fail(at + ".offset", where + ": \"offset\" must be within ±10000 (cm) on each axis");
    }
    if (s.contains("rotation")) {
      const auto& r = s["rotation"];
      if (!r.is_array() || r.size() != 4 || !r[0].is_number() || !r[1].is_number() || !r[2].is_number() ||
          !r[3].is_number())
        throw fail(at + ".rotation", where + ": expected \"rotation\" as a quaternion [w, x, y, z]");
      const motion::Quat q{r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>()};
      if (!(std::fabs(motion::norm(q) - 1.0) < 1e-3))
        throw fail(at + ".rotation", where + ": \"rotation\" must be a unit quaternion");
      site.rotation = motion::normalized(q);
    }
    l.sites.push_back(std::move(site));
  }
  return l;
}

}  // namespace

SensorLayout parse_layout_json(std::string_view text, const std::string& name) {
  return base::read_json_checked(name, [&] { return parse_layout(text, name); });
}

SensorLayout read_layout_file(const std::string& path) { return parse_layout_json(base::read_file(path), path); }

std::string layout_to_json(const SensorLayout& layout) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& s : layout.sites)
    arr.push_back({{"name", s.name},
                   {"joint", s.joint},
                   {"offset", {s.offset.x, s.offset.y, s.offset.z}},
                   {"rotation", {s.rotation.w, s.rotation.x, s.rotation.y, s.rotation.z}}});
  return nlohmann::json{{"sensors", arr}}.dump(2);
}

}  // namespace troupe::perf
