// A live performance session: OSC datagrams in, poses out, never stopped
// by its input. It is three states:
//
//   waiting   until every sensor of the layout has a tracker (from the map
//             file, or assigned from the first still T-pose: tracker_map.h)
//             and every tracker is fresh;
//   holding   collecting the calibration hold: hold_s of frames in which no
//             tracker moves more than hold_tolerance_m (or, when calibration
//             was asked for — a key, /troupe/calibrate, calibrate_after_s —
//             the next hold_s of frames, still or not); then calibrates;
//   running   every datagram that brings tracker readings is a frame: the
//             newest reading of each tracker, a tracker older than the
//             timeout missing (bridged, then held, by the pipeline).
//
// Calibrating again (request_calibration) collects a new hold while the
// running pipeline goes on, and swaps in the new calibration when it is
// done.
//
// The mounting calibration (perf/calibration.h, calibrate_with_mounting):
// while running, a still hold_s in the mounting pose (perf/t_pose.h: arms
// down, toes out), which the performer takes after the T-pose, refines the
// calibration from both holds. The pose is told by the sensors: every
// sensor joint, calibrated, within mounting_tolerance_m and
// mounting_tolerance_deg of where the mounting pose puts it relative to the
// first sensor (heading removed).
// Until then, and whenever the refinement fails (its message is the last
// problem), the T-pose's calibration stands. A new T-pose calibration
// starts over. Times are the caller's clock in seconds.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "live/osc_packet.h"
#include "perf/motion_database.h"
#include "perf/pipeline.h"
#include "perf_live/tracker_frame.h"
#include "perf_live/tracker_map.h"

namespace troupe::perf_live {

struct LiveOptions {
  double tracker_timeout_s = 0.25;     // a tracker silent this long is missing from the frame
  double hold_s = 0.75;                // length of the calibration hold
  double hold_tolerance_m = 0.03;      // how far a tracker may move during a still hold, metres
  double calibrate_after_s = -1;       // ≥ 0: calibrate this long after every tracker is first fresh, still or not
  bool mounting = true;                // a still mounting pose after the T-pose refines the calibration
  double mounting_tolerance_m = 0.15;  // how near the mounting pose the sensor joints must be, metres
  double mounting_tolerance_deg = 20;  // ... and how near in orientation, degrees
};

enum class LiveState { waiting, holding, running };

struct LiveCounts {
  long packets = 0;             // datagrams received
  long malformed_packets = 0;   // datagrams that are not OSC (or cut short)
  long malformed_messages = 0;  // tracker messages with the wrong arguments
  long unknown_messages = 0;    // addresses troupe does not know
  long frames = 0;              // pipeline frames run
  long held_frames = 0;         // frames the pipeline held (a tracker missing too long)
  long calibrations = 0;
  long mounting_calibrations = 0;  // of them, refined by a mounting hold
};

class LiveSession {
 public:
  // Throws base::Error for options out of range (live/tracker_frame.h) or a
  // map naming sensors the database's layout lacks.
  LiveSession(const perf::MotionDatabase& db, const perf::PipelineOptions& pipeline, const LiveOptions& options,
              std::optional<TrackerMap> map);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  // One datagram that arrived at arrival_s. Returns true when it brought
  // tracker readings (a frame is due: call step). Never throws for its bytes.
  bool receive(std::span<const std::byte> datagram, double arrival_s);
  // One frame at now_s. Returns true when the pipeline produced a pose.
  bool step(double now_s);
  // Calibrate from the next hold_s of frames (the performer in the T-pose).
  void request_calibration();

  LiveState state() const { return state_; }
  bool posed() const { return posed_; }  // a pose has been produced since calibrating
  // The calibration in use (the T-pose's, or refined by the mounting pose:
  // calibration().mounting); nullptr before the first.
  const perf::Calibration* calibration() const { return pipeline_ ? &calibration_ : nullptr; }
  const motion::Pose& pose() const;  // the latest pose (#J); the calibration pose before the first
  std::span<const perf::SensorSample> frame() const { return frame_; }  // the last step's readings, room frame
  const TrackerFrame& trackers() const { return trackers_; }
  const LiveCounts& counts() const { return counts_; }
  const TrackerMap& map() const { return trackers_.map(); }
  bool map_assigned() const { return map_assigned_; }  // the map came from the T-pose
  // When the last frame's newest reading was sent (/VMC/Ext/T), NaN if unknown.
  double last_sent_s() const { return last_sent_s_; }
  const std::vector<std::string>& sensor_names() const { return names_; }
  // The last problem with the input, for the status line ("" when none).
  const std::string& last_problem() const { return last_problem_; }

  struct HeldFrame {  // one frame of a calibration hold
    double time_s;
    std::vector<perf::SensorSample> samples;
  };

 private:
  void discover(const live::TrackerReading& r, double arrival_s);
  bool try_assign_map(double now_s);
  bool hold_complete(double now_s) const;
  static constexpr std::size_t kMaxHeard = 64;         // trackers remembered before a map exists
  static constexpr std::size_t kMaxHoldFrames = 4096;  // frames kept for the hold (> 10 s at 240 Hz)
  void calibrate_from_hold();
  // Collects a still mounting hold from frame_; refines when it is complete.
  void watch_for_mounting(double now_s);
  bool near_mounting_pose() const;
  void start_pipeline(const perf::Calibration& calibration);

  const perf::MotionDatabase& db_;
  perf::PipelineOptions pipeline_options_;
  LiveOptions options_;
  double hold_tolerance_;  // database units
  std::vector<std::string> names_;
  std::vector<motion::Transform> targets_;           // #n sensor joints in the calibration pose
  std::vector<motion::Transform> mounting_targets_;  // #n sensor joints in the mounting pose
  std::vector<motion::Transform> mounting_sites_;    // #n the same relative to the first sensor's, heading removed
  std::vector<motion::Vec3> t_pose_sites_;           // #n their positions facing +Z (for assignment)
  TrackerFrame trackers_;
  bool map_assigned_ = false;
  struct Heard {  // a tracker heard before there is a map
    double arrival_s = 0, still_since_s = 0;
    live::TrackerReading reading;  // the newest, as it came
    perf::SensorSample sample;     // the same in troupe's frame, database units
    motion::Vec3 anchor;           // where it has been still since still_since_s
  };
  std::map<std::string, Heard> heard_;
  // Before there is a map, the fresh trackers at each step (the last
  // hold_s): once the T-pose assigns the map, they are the calibration hold.
  std::deque<std::pair<double, std::vector<std::pair<std::string, perf::SensorSample>>>> discovery_;
  LiveState state_ = LiveState::waiting;
  bool calibration_requested_ = false;
  double first_fresh_s_ = -1;
  double hold_start_s_ = -1;
  std::deque<HeldFrame> hold_;
  std::unique_ptr<perf::PerformancePipeline> pipeline_;
  perf::Calibration calibration_;               // the pipeline's
  std::deque<HeldFrame> t_pose_hold_;           // the hold calibration_ came from
  std::deque<HeldFrame> mounting_hold_;         // a still mounting pose so far
  bool mounting_tried_ = false;                 // this stillness was tried already (failed): wait for a new one
  std::vector<perf::SensorSample> calibrated_;  // #n frame_ through calibration_
  motion::Pose rest_pose_;
  bool posed_ = false;
  double last_step_s_ = -1;
  double last_sent_s_;
  double packet_sent_s_;
  std::vector<perf::SensorSample> frame_;
  std::vector<live::OscMessage> messages_;
  LiveCounts counts_;
  std::string last_problem_;
};

// The status line of a session at now_s: its state, the frame rate, each
// tracker's age, the latency, the stale, malformed and unknown counts and
// the last problem, e.g. "live (T-pose + mounting) | 111 fps | age pelvis
// 12ms … | latency p50 0.09 ms | stale 60 malformed 0 unknown 0".
std::string status_line(const LiveSession& session, double now_s, double fps, double latency_p50_ms);

}  // namespace troupe::perf_live
