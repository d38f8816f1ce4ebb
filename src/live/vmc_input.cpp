#include "live/vmc_input.h"

#include <cmath>
#include <string_view>

namespace troupe::live {

namespace {

constexpr std::size_t kMaxNameBytes = 256;

const char* address_of(TrackerSource s) {
  switch (s) {
    case TrackerSource::hmd:
      return kVmcHmdAddress;
    case TrackerSource::controller:
      return kVmcControllerAddress;
    case TrackerSource::sensor:
      return kTroupeSensorAddress;
    case TrackerSource::tracker:
      break;
  }
  return kVmcTrackerAddress;
}

VmcInput malformed(std::string problem) {
  VmcInput in;
  in.kind = VmcInputKind::malformed;
  in.problem = std::move(problem);
  return in;
}

VmcInput tracker(const OscMessage& m, TrackerSource source) {
  const std::string expected = m.address + ": expected a name and 7 numbers (px py pz qx qy qz qw)";
  if (m.arguments.size() != 8 || !m.arguments[0].is_text()) return malformed(expected);
  for (std::size_t k = 1; k < 8; ++k)
    if (!m.arguments[k].is_number() || !std::isfinite(m.arguments[k].number))
      return malformed(m.address + ": argument " + std::to_string(k + 1) + " is not a finite number");
  const std::string& name = m.arguments[0].text;
  if (name.empty() || name.size() > kMaxNameBytes)
    return malformed(m.address + ": expected a name of 1 to " + std::to_string(kMaxNameBytes) + " bytes");
  const auto n = [&](std::size_t k) { return m.arguments[k].number; };
  const motion::Vec3 p{n(1), n(2), n(3)};
  const motion::Quat q{n(7), n(4), n(5), n(6)};  // VMC order: x, y, z, w
  const double len = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(std::fabs(len - 1.0) <= 0.1))
    return malformed(m.address + ": the rotation (qx qy qz qw) is not a unit quaternion (length " +
                     std::to_string(len) + ")");
  VmcInput in;
  in.kind = VmcInputKind::tracker;
  in.tracker.source = source;
  in.tracker.name = name;
  in.tracker.pose = {p, motion::Quat{q.w / len, q.x / len, q.y / len, q.z / len}};
  return in;
}

}  // namespace

VmcInput read_vmc_input(const OscMessage& m) {
  const std::string_view a = m.address;
  if (a == kVmcTrackerAddress) return tracker(m, TrackerSource::tracker);
  if (a == kVmcHmdAddress) return tracker(m, TrackerSource::hmd);
  if (a == kVmcControllerAddress) return tracker(m, TrackerSource::controller);
  if (a == kTroupeSensorAddress) return tracker(m, TrackerSource::sensor);
  VmcInput in;
  if (a == kTroupeCalibrateAddress) {
    in.kind = VmcInputKind::calibrate;
  } else if (a.starts_with("/VMC/Ext/")) {
    in.kind = VmcInputKind::ignored;
  }
  return in;
}

OscMessage tracker_message(const TrackerReading& r) {
  OscMessage m;
  m.address = address_of(r.source);
  const auto f = [](double v) { return OscArgument{'f', v, {}}; };
  const motion::Vec3& p = r.pose.position_m;
  const motion::Quat& q = r.pose.rotation;
  m.arguments = {OscArgument{'s', 0, r.name}, f(p.x), f(p.y), f(p.z), f(q.x), f(q.y), f(q.z), f(q.w)};
  return m;
}

}  // namespace troupe::live
