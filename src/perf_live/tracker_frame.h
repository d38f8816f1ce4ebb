// The pipeline's frames from trackers that arrive each on its own schedule
// (30-240 Hz, lost, late, out of order): each sensor keeps its newest
// reading; a sensor whose newest reading is older than the timeout is
// missing from the frame, which the pipeline bridges for a moment and then
// holds, as for a dropout in a recorded stream. A reading that comes back
// is taken at once; the pipeline's filters bring the pose back smoothly.
// A reading sent before the one kept (a reordered packet) is dropped.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "live/vmc_input.h"
#include "perf/sensor_stream.h"
#include "perf_live/tracker_map.h"

namespace troupe::perf_live {

struct TrackerFrameCounts {
  long taken = 0;     // readings kept as their sensor's newest
  long stale = 0;     // readings sent before the one kept (reordered), dropped
  long unmapped = 0;  // readings of a tracker the map does not name
};

class TrackerFrame {
 public:
  // `sensors`: #n, the layout's count; positions are converted from Unity's
  // metres to `units_per_metre` (100: centimetres). Throws base::Error for
  // a timeout outside (0, 10] s or a scale that is not positive.
  TrackerFrame(int sensors, double timeout_s, double units_per_metre);

  void set_map(TrackerMap map) { map_ = std::move(map); }
  const TrackerMap& map() const { return map_; }

  // One reading that arrived at `arrival_s` (the caller's clock, seconds).
  // `sent_s` is the sender's time of its bundle (/VMC/Ext/T), NaN when it
  // sent none: a reading sent before the one kept came late (reordered)
  // and is dropped, unless it is more than a second older, which is a
  // sender that restarted its clock. Returns false when it was not kept.
  bool take(const live::TrackerReading& reading, double arrival_s, double sent_s);

  // The frame at now_s: #n samples in troupe's frame; a sensor never heard
  // from or older than the timeout is invalid.
  void frame(double now_s, std::span<perf::SensorSample> out) const;
  // Seconds since sensor k's newest reading arrived; infinity when never.
  double age_s(int sensor, double now_s) const;
  // How many sensors are fresh at now_s.
  int fresh(double now_s) const;

  const TrackerFrameCounts& counts() const { return counts_; }
  // The trackers heard from that the map does not name (at most 64 kept).
  const std::vector<std::string>& unmapped_names() const { return unmapped_names_; }

 private:
  struct Latest {
    bool heard = false;
    double arrival_s = 0;
    double sent_s = 0;  // NaN: the sender gives no time
    perf::SensorSample sample;
  };
  std::vector<Latest> latest_;
  double timeout_s_, units_per_metre_;
  TrackerMap map_;
  TrackerFrameCounts counts_;
  std::vector<std::string> unmapped_names_;
};

}  // namespace troupe::perf_live
