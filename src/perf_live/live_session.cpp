#include "perf_live/live_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "base/error.h"
#include "base/math.h"
#include "live/unity_frame.h"
#include "live/vmc_input.h"
#include "motion/fk.h"
#include "perf/body_frame.h"
#include "perf/calibration.h"
#include "perf/t_pose.h"

namespace troupe::perf_live {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Appends held frames to a stream, their times kept increasing.
void append_frames(const std::deque<LiveSession::HeldFrame>& frames, perf::SensorStream& stream) {
  for (const auto& f : frames) {
    stream.times.push_back(stream.times.empty() || f.time_s > stream.times.back() ? f.time_s
                                                                                  : stream.times.back() + 1e-6);
    stream.samples.insert(stream.samples.end(), f.samples.begin(), f.samples.end());
  }
}

// A site relative to the first site, its heading removed (perf/body_frame.h).
motion::Transform in_body_frame(const perf::BodyFrame& body, const motion::Vec3& p, const motion::Quat& q) {
  return {body.to_body(q), body.to_body(p)};
}
}  // namespace

LiveSession::LiveSession(const perf::MotionDatabase& db, const perf::PipelineOptions& pipeline,
                         const LiveOptions& options, std::optional<TrackerMap> map)
    : db_(db),
      pipeline_options_(pipeline),
      options_(options),
      names_(db.layout.names()),
      trackers_(db.layout.size(), options.tracker_timeout_s, db.units_per_metre()),
      last_sent_s_(kNaN),
      packet_sent_s_(kNaN),
      frame_(static_cast<std::size_t>(db.layout.size())) {
  if (!(options.hold_s > 0 && options.hold_s <= 10))
    throw base::Error("the calibration hold must be above 0 and at most 10 s, got " + std::to_string(options.hold_s));
  if (!(options.hold_tolerance_m > 0 && options.hold_tolerance_m <= 1))
    throw base::Error("the hold tolerance must be above 0 and at most 1 m");
  if (!(options.mounting_tolerance_m > 0 && options.mounting_tolerance_m <= 1))
    throw base::Error("the mounting pose tolerance must be above 0 and at most 1 m");
  if (!(options.mounting_tolerance_deg > 0 && options.mounting_tolerance_deg <= 90))
    throw base::Error("the mounting pose's orientation tolerance must be above 0 and at most 90°");
  hold_tolerance_ = options.hold_tolerance_m * db.units_per_metre();
  const auto globals = motion::forward_kinematics(db.skeleton, db.calibration_pose.ref());
  const int n = db.layout.size();
  // The pelvis's heading in the calibration pose, removed so that the
  // sites face +Z for the T-pose assignment.
  const int pelvis = perf::pelvis_joint(db.skeleton);
  const motion::Quat facing = motion::conjugate(perf::heading_of(globals[static_cast<std::size_t>(pelvis)].rotation));
  for (int k = 0; k < n; ++k) {
    const motion::Transform& g = globals[static_cast<std::size_t>(db.site_joints[static_cast<std::size_t>(k)])];
    targets_.push_back(g);
    t_pose_sites_.push_back(motion::rotate(facing, g.translation));
  }
  if (map) {
    for (const auto& [tracker, sensor] : map->sensor_of)
      if (sensor < 0 || sensor >= n) throw base::Error("tracker map: tracker '" + tracker + "' names no sensor");
    trackers_.set_map(std::move(*map));
  }
  rest_pose_ = db.calibration_pose;
  mounting_targets_ = perf::hold_targets(
      db.skeleton, perf::make_mounting_pose(db.skeleton, db.calibration_pose, db.site_joints), db.site_joints);
  const perf::BodyFrame body = perf::body_frame(mounting_targets_[0].translation, mounting_targets_[0].rotation);
  for (const motion::Transform& t : mounting_targets_)
    mounting_sites_.push_back(in_body_frame(body, t.translation, t.rotation));
  calibrated_.resize(static_cast<std::size_t>(n));
}

LiveSession::~LiveSession() = default;

const motion::Pose& LiveSession::pose() const { return pipeline_ && posed_ ? pipeline_->pose() : rest_pose_; }

void LiveSession::request_calibration() { calibration_requested_ = true; }

void LiveSession::discover(const live::TrackerReading& r, double arrival_s) {
  auto it = heard_.find(r.name);
  if (it == heard_.end()) {
    if (heard_.size() >= kMaxHeard) return;
    it = heard_.emplace(r.name, Heard{}).first;
    it->second.anchor = live::from_unity(r.pose, db_.units_per_metre()).translation;
    it->second.still_since_s = arrival_s;
  }
  Heard& h = it->second;
  h.arrival_s = arrival_s;
  h.reading = r;
  const motion::Transform t = live::from_unity(r.pose, db_.units_per_metre());
  h.sample = {t.translation, t.rotation, true};
  if (motion::distance(t.translation, h.anchor) > hold_tolerance_) {
    h.anchor = t.translation;
    h.still_since_s = arrival_s;
  }
}

bool LiveSession::receive(std::span<const std::byte> datagram, double arrival_s) {
  ++counts_.packets;
  messages_.clear();
  if (!live::decode_osc_packet(datagram, messages_)) {
    ++counts_.malformed_packets;
    last_problem_ = "a datagram that is not OSC (" + std::to_string(datagram.size()) + " bytes)";
  }
  // The bundle's time, when the sender gives one, orders its readings.
  packet_sent_s_ = kNaN;
  for (const auto& m : messages_)
    if (m.address == "/VMC/Ext/T" && m.arguments.size() == 1 && m.arguments[0].is_number() &&
        std::isfinite(m.arguments[0].number))
      packet_sent_s_ = m.arguments[0].number;
  bool readings = false;
  for (const auto& m : messages_) {
    const live::VmcInput in = live::read_vmc_input(m);
    switch (in.kind) {
      case live::VmcInputKind::tracker:
        if (trackers_.map().sensor_of.empty()) {
          discover(in.tracker, arrival_s);
          readings = true;
        } else if (trackers_.take(in.tracker, arrival_s, packet_sent_s_)) {
          readings = true;
          last_sent_s_ = packet_sent_s_;
        }
        break;
      case live::VmcInputKind::calibrate:
        request_calibration();
        break;
      case live::VmcInputKind::malformed:
        ++counts_.malformed_messages;
        last_problem_ = in.problem;
        break;
      case live::VmcInputKind::unknown:
        ++counts_.unknown_messages;
        break;
      case live::VmcInputKind::ignored:
        break;
    }
  }
  return readings;
}

bool LiveSession::try_assign_map(double now_s) {
  const std::size_t n = names_.size();
  std::vector<std::string> fresh;
  std::vector<motion::Vec3> positions;
  for (const auto& [name, h] : heard_) {
    if (now_s - h.arrival_s > options_.tracker_timeout_s) continue;
    if (now_s - h.still_since_s < options_.hold_s) return false;  // someone is still moving
    fresh.push_back(name);
    positions.push_back(h.sample.position);
  }
  if (fresh.size() != n) {
    if (fresh.size() > n)
      last_problem_ = std::to_string(fresh.size()) + " trackers for " + std::to_string(n) +
                      " sensors: give a map file (--map) to say which is which";
    return false;
  }
  trackers_.set_map(assign_by_t_pose(fresh, positions, t_pose_sites_));
  map_assigned_ = true;
  for (const auto& [name, h] : heard_) trackers_.take(h.reading, h.arrival_s, kNaN);
  heard_.clear();
  return true;
}

bool LiveSession::hold_complete(double now_s) const {
  if (hold_.empty() || now_s - hold_.front().time_s < options_.hold_s) return false;
  if (calibration_requested_) return true;  // asked for: the hold is whatever the performer did
  const auto& first = hold_.front().samples;
  for (const HeldFrame& f : hold_)
    for (std::size_t k = 0; k < f.samples.size(); ++k)
      if (!f.samples[k].valid || motion::distance(f.samples[k].position, first[k].position) > hold_tolerance_)
        return false;
  return true;
}

void LiveSession::start_pipeline(const perf::Calibration& calibration) {
  pipeline_ = std::make_unique<perf::PerformancePipeline>(db_, calibration, pipeline_options_);
  calibration_ = calibration;
  posed_ = false;
  ++counts_.calibrations;
}

void LiveSession::calibrate_from_hold() {
  perf::SensorStream stream;
  stream.names = names_;
  append_frames(hold_, stream);
  start_pipeline(perf::calibrate(stream, 0, stream.frame_count(), targets_, db_.units_per_metre()));
  t_pose_hold_ = hold_;
  mounting_hold_.clear();
  mounting_tried_ = false;
}

bool LiveSession::near_mounting_pose() const {
  for (const perf::SensorSample& s : calibrated_)
    if (!s.valid) return false;
  const perf::BodyFrame body = perf::body_frame(calibrated_[0].position, calibrated_[0].orientation);
  const double tolerance = options_.mounting_tolerance_m * db_.units_per_metre();
  const double tolerance_rad = options_.mounting_tolerance_deg * base::kPi / 180;
  for (std::size_t i = 0; i < calibrated_.size(); ++i) {
    const motion::Transform t = in_body_frame(body, calibrated_[i].position, calibrated_[i].orientation);
    if (motion::distance(t.translation, mounting_sites_[i].translation) > tolerance ||
        motion::geodesic_angle(t.rotation, mounting_sites_[i].rotation) > tolerance_rad)
      return false;
  }
  return true;
}

void LiveSession::watch_for_mounting(double now_s) {
  const bool near = perf::apply_calibration(calibration_, frame_, calibrated_) && near_mounting_pose();
  // Still: every reading within the hold tolerance of the hold's first.
  bool still = near && !mounting_hold_.empty();
  for (std::size_t k = 0; still && k < frame_.size(); ++k)
    still = motion::distance(frame_[k].position, mounting_hold_.front().samples[k].position) <= hold_tolerance_;
  if (!near || !still) {
    if (!near) mounting_tried_ = false;  // left the pose: a new hold may be tried
    mounting_hold_.clear();
    if (!near) return;
  }
  if (mounting_tried_) return;
  mounting_hold_.push_back({now_s, frame_});
  while (mounting_hold_.size() > kMaxHoldFrames) mounting_hold_.pop_front();
  if (now_s - mounting_hold_.front().time_s < options_.hold_s) return;
  perf::SensorStream stream;
  stream.names = names_;
  append_frames(t_pose_hold_, stream);
  append_frames(mounting_hold_, stream);
  const int t_frames = static_cast<int>(t_pose_hold_.size());
  try {
    const perf::Calibration refined = perf::calibrate_with_mounting(
        stream, {0, t_frames, targets_}, {t_frames, static_cast<int>(mounting_hold_.size()), mounting_targets_},
        db_.units_per_metre());
    start_pipeline(refined);
    ++counts_.mounting_calibrations;
    last_problem_.clear();
  } catch (const base::Error& e) {
    last_problem_ = std::string("mounting calibration failed: ") + e.what();
  }
  mounting_tried_ = true;
  mounting_hold_.clear();
}

bool LiveSession::step(double now_s) {
  if (trackers_.map().sensor_of.empty()) {
    std::vector<std::pair<std::string, perf::SensorSample>> snapshot;
    for (const auto& [name, h] : heard_)
      if (now_s - h.arrival_s <= options_.tracker_timeout_s) snapshot.emplace_back(name, h.sample);
    discovery_.emplace_back(now_s, std::move(snapshot));
    while (discovery_.size() > 1 && now_s - discovery_[1].first >= options_.hold_s) discovery_.pop_front();
    while (discovery_.size() > kMaxHoldFrames) discovery_.pop_front();
    if (!try_assign_map(now_s)) return false;
    // The still T-pose that assigned the map is the calibration hold so far.
    hold_.clear();
    for (const auto& [time_s, seen] : discovery_) {
      HeldFrame f{time_s, std::vector<perf::SensorSample>(names_.size())};
      for (auto& sample : f.samples) sample.valid = false;
      for (const auto& [name, sample] : seen)
        if (const auto it = trackers_.map().sensor_of.find(name); it != trackers_.map().sensor_of.end())
          f.samples[static_cast<std::size_t>(it->second)] = sample;
      hold_.push_back(std::move(f));
    }
    discovery_.clear();
    state_ = LiveState::holding;
  }
  trackers_.frame(now_s, frame_);
  const int fresh = trackers_.fresh(now_s);
  const int n = static_cast<int>(names_.size());
  if (fresh == n && first_fresh_s_ < 0) first_fresh_s_ = now_s;
  if (options_.calibrate_after_s >= 0 && first_fresh_s_ >= 0 && counts_.calibrations == 0 && !calibration_requested_ &&
      now_s - first_fresh_s_ >= options_.calibrate_after_s)
    calibration_requested_ = true;

  // Collect the hold until it is complete; a request restarts it.
  const bool collecting = !pipeline_ || calibration_requested_;
  if (collecting) {
    if (state_ != LiveState::holding) hold_.clear();
    state_ = pipeline_ ? state_ : LiveState::waiting;
    if (fresh == n) {
      if (!pipeline_) state_ = LiveState::holding;
      hold_.push_back({now_s, frame_});
      // A still hold: only the last hold_s of frames count.
      while (!calibration_requested_ && hold_.size() > 1 && now_s - hold_[1].time_s >= options_.hold_s)
        hold_.pop_front();
      while (hold_.size() > kMaxHoldFrames) hold_.pop_front();
      if (hold_complete(now_s)) {
        try {
          calibrate_from_hold();
          last_problem_.clear();
        } catch (const base::Error& e) {
          last_problem_ = std::string("calibration failed: ") + e.what();
        }
        hold_.clear();
        calibration_requested_ = false;
      }
    } else if (!calibration_requested_) {
      hold_.clear();  // a still hold needs every tracker
    }
  }
  if (!pipeline_) return false;
  if (options_.mounting && !calibration_requested_ && !calibration_.mounting && fresh == n) watch_for_mounting(now_s);
  state_ = calibration_requested_ ? LiveState::holding : LiveState::running;
  const double dt = last_step_s_ >= 0 ? now_s - last_step_s_ : db_.frame_time;
  last_step_s_ = now_s;
  const perf::FrameReport r = pipeline_->run(frame_, dt);
  ++counts_.frames;
  if (!r.posed) ++counts_.held_frames;
  posed_ = posed_ || r.posed;
  return r.posed;
}

std::string status_line(const LiveSession& session, double now_s, double fps, double latency_p50_ms) {
  const perf::Calibration* cal = session.calibration();
  const char* state = session.state() == LiveState::running
                          ? (cal && cal->mounting ? "live (T-pose + mounting)" : "live (T-pose)")
                      : session.state() == LiveState::holding ? "hold the T-pose"
                                                              : "waiting for trackers";
  char buf[64];
  std::string line = state;
  std::snprintf(buf, sizeof buf, " | %.0f fps | age", fps);
  line += buf;
  for (int k = 0; k < static_cast<int>(session.sensor_names().size()); ++k) {
    const double a = session.trackers().age_s(k, now_s);
    line += " " + session.sensor_names()[static_cast<std::size_t>(k)] + " ";
    if (std::isinf(a)) {
      line += "-";
    } else {
      std::snprintf(buf, sizeof buf, "%.0fms", a * 1000);
      line += buf;
    }
  }
  const LiveCounts& c = session.counts();
  std::snprintf(buf, sizeof buf, " | latency p50 %.2f ms", latency_p50_ms);
  line += buf;
  line += " | stale " + std::to_string(session.trackers().counts().stale) + " malformed " +
          std::to_string(c.malformed_packets + c.malformed_messages) + " unknown " + std::to_string(c.unknown_messages);
  if (!session.last_problem().empty()) line += " | " + session.last_problem();
  return line;
}

}  // namespace troupe::perf_live
