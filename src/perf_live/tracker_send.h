// perf's sensor readings as VMC tracker messages (perf send): one bundle
// per frame holding a tracker message per valid sensor, named by the
// sensor, in Unity's frame (live/unity_frame.h), then /VMC/Ext/T with the
// time. What a tracker driver such as SteamVR-to-VMC bridges send.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "perf/sensor_stream.h"

namespace troupe::perf_live {

enum class TrackerAddress {
  vmc_tracker,    // /VMC/Ext/Tra/Pos, serial = the sensor's name
  troupe_sensor,  // /troupe/sensor, name = the sensor's name
};

// `names` and `samples`: #n each; positions in the stream's units, which
// are `units_per_metre` to a metre (100 for centimetres). Invalid samples
// are left out (a tracker that lost tracking sends nothing).
std::vector<std::byte> tracker_bundle(std::span<const std::string> names, std::span<const perf::SensorSample> samples,
                                      double time_s, double units_per_metre, TrackerAddress address);

}  // namespace troupe::perf_live
