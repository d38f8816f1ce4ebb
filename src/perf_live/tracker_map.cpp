#include "perf_live/tracker_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"

namespace troupe::perf_live {

namespace {

constexpr std::size_t kMaxTrackerName = 256;

TrackerMap parse(std::string_view text, const std::string& name, const perf::SensorLayout& layout) {
  const nlohmann::json j = base::parse_json_strict(text, name);
  const auto fail = [&](const std::string& where, const std::string& what) {
    // The document as a whole: its first line.
    return base::ParseError(name, std::max(1L, base::json_line_of(text, where)), what);
  };
  if (!j.is_object() || !j.contains("trackers") || !j["trackers"].is_object() || j.size() != 1)
    throw fail("", "expected {\"trackers\": {\"TRACKER\": \"SENSOR\", ...}}");
  TrackerMap map;
  std::vector<std::string> taken(static_cast<std::size_t>(layout.size()));
  for (const auto& [tracker, sensor] : j["trackers"].items()) {
    const std::string where = "trackers." + tracker;
    if (tracker.empty() || tracker.size() > kMaxTrackerName)
      throw fail(where, "a tracker name must have 1 to " + std::to_string(kMaxTrackerName) + " bytes");
    if (!sensor.is_string()) throw fail(where, "tracker '" + tracker + "': expected the name of a sensor");
    const std::string s = sensor.get<std::string>();
    const auto names = layout.names();
    const auto it = std::find(names.begin(), names.end(), s);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw fail(where, "tracker '" + tracker + "': the layout has no sensor '" + s + "' (it has " + known + ")");
    }
    const auto k = static_cast<std::size_t>(it - names.begin());
    if (!taken[k].empty())
      throw fail(where, "sensor '" + s + "' is given to both '" + taken[k] + "' and '" + tracker + "'");
    taken[k] = tracker;
    map.sensor_of[tracker] = static_cast<int>(k);
  }
  return map;
}

// Centred on the mean, scaled by the RMS distance from it, (x, y) only.
std::vector<motion::Vec3> normalised(std::span<const motion::Vec3> p) {
  motion::Vec3 mean;
  for (const auto& q : p) mean += q;
  mean = mean / static_cast<double>(p.size());
  double rms = 0;
  for (const auto& q : p) rms += (q.x - mean.x) * (q.x - mean.x) + (q.y - mean.y) * (q.y - mean.y);
  rms = std::sqrt(rms / static_cast<double>(p.size()));
  if (!(rms > 1e-12)) rms = 1;
  std::vector<motion::Vec3> out;
  for (const auto& q : p) out.push_back({(q.x - mean.x) / rms, (q.y - mean.y) / rms, 0});
  return out;
}

}  // namespace

std::string TrackerMap::to_json(const perf::SensorLayout& layout) const {
  nlohmann::ordered_json t = nlohmann::ordered_json::object();
  // In layout order, so the printed map reads like the layout.
  for (int k = 0; k < layout.size(); ++k)
    for (const auto& [tracker, sensor] : sensor_of)
      if (sensor == k) t[tracker] = layout.sites[static_cast<std::size_t>(k)].name;
  return nlohmann::ordered_json{{"trackers", t}}.dump(2) + "\n";
}

TrackerMap parse_tracker_map(std::string_view text, const std::string& name, const perf::SensorLayout& layout) {
  return base::read_json_checked(name, [&] { return parse(text, name, layout); });
}

TrackerMap read_tracker_map(const std::string& path, const perf::SensorLayout& layout) {
  return parse_tracker_map(base::read_file(path), path, layout);
}

TrackerMap assign_by_t_pose(std::span<const std::string> trackers, std::span<const motion::Vec3> tracker_positions,
                            std::span<const motion::Vec3> sites) {
  const std::size_t n = sites.size();
  if (trackers.size() != n || tracker_positions.size() != n || n == 0 ||
      n > static_cast<std::size_t>(perf::kMaxSensors))
    throw base::Error("tracker assignment: " + std::to_string(trackers.size()) + " trackers for " + std::to_string(n) +
                      " sensors; hold the calibration pose with every tracker on");
  for (const auto& p : tracker_positions)
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      throw base::Error("tracker assignment: a tracker's position is not finite");
  const auto a = normalised(tracker_positions), b = normalised(sites);
  std::vector<std::size_t> perm(n), best;
  std::iota(perm.begin(), perm.end(), 0);
  double best_cost = std::numeric_limits<double>::infinity();
  do {  // perm[t] = the site tracker t sits on
    double cost = 0;
    for (std::size_t t = 0; t < n; ++t) {
      const double dx = a[t].x - b[perm[t]].x, dy = a[t].y - b[perm[t]].y;
      cost += dx * dx + dy * dy;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  TrackerMap map;
  for (std::size_t t = 0; t < n; ++t) map.sensor_of[trackers[t]] = static_cast<int>(best[t]);
  return map;
}

}  // namespace troupe::perf_live
