#include "perf_live/tracker_send.h"

#include "base/error.h"
#include "live/osc_encode.h"
#include "live/unity_frame.h"
#include "live/vmc_input.h"

namespace troupe::perf_live {

std::vector<std::byte> tracker_bundle(std::span<const std::string> names, std::span<const perf::SensorSample> samples,
                                      double time_s, double units_per_metre, TrackerAddress address) {
  if (names.size() != samples.size())
    throw base::Error("tracker bundle: " + std::to_string(names.size()) + " names for " +
                      std::to_string(samples.size()) + " samples");
  std::vector<live::OscMessage> messages;
  messages.reserve(samples.size() + 1);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].valid) continue;
    live::TrackerReading r;
    r.source = address == TrackerAddress::troupe_sensor ? live::TrackerSource::sensor : live::TrackerSource::tracker;
    r.name = names[i];
    r.pose = live::to_unity({samples[i].orientation, samples[i].position}, units_per_metre);
    messages.push_back(live::tracker_message(r));
  }
  messages.push_back({"/VMC/Ext/T", {{'f', time_s, {}}}});
  return live::encode_osc_bundle(messages);
}

}  // namespace troupe::perf_live
