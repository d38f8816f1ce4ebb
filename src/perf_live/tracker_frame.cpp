#include "perf_live/tracker_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/error.h"
#include "live/unity_frame.h"

namespace troupe::perf_live {

namespace {
constexpr std::size_t kMaxUnmappedNames = 64;
constexpr double kSenderRestartS = 1.0;  // a sender's clock going back this far started again
}  // namespace

TrackerFrame::TrackerFrame(int sensors, double timeout_s, double units_per_metre)
    : latest_(static_cast<std::size_t>(sensors > 0 ? sensors : 0)),
      timeout_s_(timeout_s),
      units_per_metre_(units_per_metre) {
  if (sensors <= 0 || sensors > perf::kMaxSensors)
    throw base::Error("tracker frame: expected 1 to " + std::to_string(perf::kMaxSensors) + " sensors");
  if (!(timeout_s > 0 && timeout_s <= 10))
    throw base::Error("tracker timeout must be above 0 and at most 10 s, got " + std::to_string(timeout_s));
  if (!(units_per_metre > 0 && std::isfinite(units_per_metre)))
    throw base::Error("units per metre must be positive, got " + std::to_string(units_per_metre));
}

bool TrackerFrame::take(const live::TrackerReading& r, double arrival_s, double sent_s) {
  const auto it = map_.sensor_of.find(r.name);
  if (it == map_.sensor_of.end() || it->second < 0 || it->second >= static_cast<int>(latest_.size())) {
    ++counts_.unmapped;
    if (unmapped_names_.size() < kMaxUnmappedNames &&
        std::find(unmapped_names_.begin(), unmapped_names_.end(), r.name) == unmapped_names_.end())
      unmapped_names_.push_back(r.name);
    return false;
  }
  Latest& l = latest_[static_cast<std::size_t>(it->second)];
  if (l.heard && std::isfinite(sent_s) && std::isfinite(l.sent_s) && sent_s < l.sent_s &&
      sent_s > l.sent_s - kSenderRestartS) {
    ++counts_.stale;
    return false;
  }
  const motion::Transform t = live::from_unity(r.pose, units_per_metre_);
  l = {true, arrival_s, sent_s, {t.translation, t.rotation, true}};
  ++counts_.taken;
  return true;
}

void TrackerFrame::frame(double now_s, std::span<perf::SensorSample> out) const {
  for (std::size_t k = 0; k < latest_.size() && k < out.size(); ++k) {
    out[k] = latest_[k].sample;
    out[k].valid = latest_[k].heard && now_s - latest_[k].arrival_s <= timeout_s_;
  }
}

double TrackerFrame::age_s(int sensor, double now_s) const {
  if (sensor < 0 || sensor >= static_cast<int>(latest_.size())) return std::numeric_limits<double>::infinity();
  const Latest& l = latest_[static_cast<std::size_t>(sensor)];
  return l.heard ? now_s - l.arrival_s : std::numeric_limits<double>::infinity();
}

int TrackerFrame::fresh(double now_s) const {
  int n = 0;
  for (int k = 0; k < static_cast<int>(latest_.size()); ++k) n += age_s(k, now_s) <= timeout_s_;
  return n;
}

}  // namespace troupe::perf_live
