// What perf live records: the take at the database's frame rate (the
// newest pose at every tick of it) and the frames as they arrived, which
// perf run replays. save() writes both atomically; perf live calls it
// every few seconds and at the end, so a crash loses only the last seconds.
#pragma once

#include <span>
#include <string>

#include "motion/clip.h"
#include "perf/motion_database.h"
#include "perf/sensor_stream.h"

namespace troupe::perf_live {

class LiveRecorder {
 public:
  // An empty path: that recording is not kept.
  LiveRecorder(const perf::MotionDatabase& db, std::string take_bvh, std::string arrivals_csv);

  void add_frame(std::span<const perf::SensorSample> frame, double now_s);  // #n, as the session formed it
  void add_pose(const motion::Pose& pose, double now_s);                    // each pose the pipeline produced
  void save() const;                                                        // the recordings that have frames

  int take_frames() const { return take_.frame_count(); }
  int arrived_frames() const { return arrived_.frame_count(); }
  double take_fps() const { return take_.fps(); }

 private:
  std::string take_path_, arrivals_path_;
  motion::Clip take_;
  double next_tick_s_ = -1;
  perf::SensorStream arrived_;
};

}  // namespace troupe::perf_live
