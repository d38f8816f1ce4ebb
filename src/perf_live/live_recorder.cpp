#include "perf_live/live_recorder.h"

#include "motion/bvh.h"

namespace troupe::perf_live {

LiveRecorder::LiveRecorder(const perf::MotionDatabase& db, std::string take_bvh, std::string arrivals_csv)
    : take_path_(std::move(take_bvh)), arrivals_path_(std::move(arrivals_csv)) {
  take_.skeleton = db.skeleton;
  take_.frame_time = db.frame_time;
  arrived_.names = db.layout.names();
}

void LiveRecorder::add_frame(std::span<const perf::SensorSample> frame, double now_s) {
  if (arrivals_path_.empty() || frame.size() != arrived_.names.size()) return;
  // Times must increase: two frames at one clock reading are a microsecond apart.
  arrived_.times.push_back(arrived_.times.empty() || now_s > arrived_.times.back() ? now_s
                                                                                   : arrived_.times.back() + 1e-6);
  arrived_.samples.insert(arrived_.samples.end(), frame.begin(), frame.end());
}

void LiveRecorder::add_pose(const motion::Pose& pose, double now_s) {
  if (take_path_.empty()) return;
  if (next_tick_s_ < 0) next_tick_s_ = now_s;
  while (now_s >= next_tick_s_) {
    take_.append(pose.ref());
    next_tick_s_ += take_.frame_time;
  }
}

void LiveRecorder::save() const {
  if (!take_path_.empty() && take_.frame_count() > 0) motion::write_bvh_file(take_, take_path_);
  if (!arrivals_path_.empty() && arrived_.frame_count() > 0) perf::write_sensor_csv(arrived_, arrivals_path_);
}

}  // namespace troupe::perf_live
