// troupe perf live: a live performance from trackers over the network (VMC
// over OSC/UDP): calibrates from the performer's T-pose, runs the pipeline
// at the trackers' arrival rate, records the take, and shows a status line.
// Ctrl+C or SIGTERM ends it and finishes the recordings.
#include <fmt/core.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <poll.h>
#include <unistd.h>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/perf_cli.h"
#include "base/clock.h"
#include "base/error.h"
#include "base/stats.h"
#include "live/osc_packet.h"
#include "live/udp_socket.h"
#include "perf/motion_database.h"
#include "perf_live/avatar_output.h"
#include "perf_live/live_recorder.h"
#include "perf_live/live_session.h"

namespace troupe::app {

namespace {

struct LiveCliOptions {
  std::string db, listen = "127.0.0.1:39540", map, record, record_sensors;
  double duration_s = 0;  // 0: until Ctrl+C
  double timeout_ms = 250;
  bool json = false;
  perf_live::LiveOptions live;
  perf::PipelineOptions pipeline;
  AvatarSendOptions avatar;
};

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

// A line typed on stdin (Enter) asks for a calibration: reads what is
// there without waiting; false once stdin is closed. A session started in
// the background of a terminal (`perf live … &`) leaves the terminal alone:
// reading it would stop the process (SIGTTIN).
class EnterKey {
 public:
  bool pressed() {
    if (closed_) return false;
    if (::isatty(STDIN_FILENO) != 0 && ::tcgetpgrp(STDIN_FILENO) != ::getpgrp()) return false;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0 || (p.revents & (POLLIN | POLLHUP)) == 0) return false;
    char buffer[256];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n <= 0) {
      closed_ = true;
      return false;
    }
    bool line = false;
    for (ssize_t i = 0; i < n; ++i) line = line || buffer[i] == '\n';
    return line;
  }

 private:
  bool closed_ = false;
};

live::VmcCalibration vmc_calibration(perf_live::LiveState s) {
  switch (s) {
    case perf_live::LiveState::waiting:
      return live::VmcCalibration::waiting;
    case perf_live::LiveState::holding:
      return live::VmcCalibration::calibrating;
    case perf_live::LiveState::running:
      break;
  }
  return live::VmcCalibration::calibrated;
}

constexpr double kSaveEveryS = 10;  // recordings are rewritten this often: a crash loses at most this much

void run_perf_live(const LiveCliOptions& o) {
  const perf::MotionDatabase db = perf::load_database(o.db);
  std::optional<perf_live::TrackerMap> map;
  if (!o.map.empty()) map = perf_live::read_tracker_map(o.map, db.layout);
  perf_live::LiveOptions lo = o.live;
  lo.tracker_timeout_s = o.timeout_ms / 1000;
  perf_live::LiveSession session(db, o.pipeline, lo, map);
  const live::UdpEndpoint at = live::parse_endpoint(o.listen, "--listen");
  live::UdpSocket socket = live::UdpSocket::bind(at);

  g_stop = false;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);

  perf_live::LiveRecorder recorder(db, o.record, o.record_sensors);
  std::optional<perf_live::AvatarOutput> avatar;
  if (!o.avatar.send.empty())
    avatar.emplace(db, live::parse_endpoint(o.avatar.send, "--send"), o.avatar.retarget, db.units_per_metre());
  EnterKey enter;

  if (!o.json)
    fmt::print(stderr, "perf live: listening on {} for {} sensors ({}){}\n", live::to_string(at), db.layout.size(),
               fmt::join(session.sensor_names(), ", "), map ? "" : "; the first still T-pose assigns the trackers");
  if (!o.json && avatar)
    fmt::print(stderr, "perf live: sending {} humanoid bones to {} (VMC); press Enter to calibrate again\n",
               avatar->bones(), live::to_string(avatar->to()));
  else if (!o.json)
    fmt::print(stderr, "perf live: press Enter to calibrate again\n");
  std::vector<std::byte> buffer(live::kMaxOscPacketBytes + 1);
  std::vector<double> latency_ms, window_latency_ms;
  long window_frames = 0, oversized = 0;
  bool announced_map = false;
  long announced_calibrations = 0;
  const auto t0 = base::Clock::now();
  double last_status = 0, last_save = 0, last_log = -5, last_avatar_status = -1;
  auto avatar_state = perf_live::LiveState::running;  // none sent yet
  while (!g_stop) {
    const double now0 = base::seconds_since(t0);
    if (o.duration_s > 0 && now0 >= o.duration_s) break;
    const auto wait_ms = static_cast<int>(
        std::clamp((std::min(last_status + 1.0, o.duration_s > 0 ? o.duration_s : 1e9) - now0) * 1000, 0.0, 100.0));
    const std::size_t n = socket.receive(buffer, wait_ms);
    const auto arrival = base::Clock::now();
    const double now = base::seconds_since(t0);
    if (n > live::kMaxOscPacketBytes) {
      ++oversized;
    } else if (n > 0 && session.receive(std::span(buffer).first(n), now)) {
      const bool posed = session.step(now);
      if (session.state() != perf_live::LiveState::waiting) recorder.add_frame(session.frame(), now);
      if (posed) {
        recorder.add_pose(session.pose(), now);
        if (avatar) avatar->send_pose(session.pose(), now, false);
        const double ms = base::ms_since(arrival);
        latency_ms.push_back(ms);
        window_latency_ms.push_back(ms);
        ++window_frames;
      }
    }
    if (enter.pressed()) {
      session.request_calibration();
      if (!o.json) fmt::print(stderr, "\nperf live: calibrating: hold the T-pose\n");
    }
    if (session.counts().calibrations != announced_calibrations) {
      announced_calibrations = session.counts().calibrations;
      const bool refined = session.calibration() && session.calibration()->mounting;
      if (!o.json && refined)
        fmt::print(stderr,
                   "\nperf live: mounting calibration: the sensors' offsets from the T-pose and the "
                   "mounting pose\n");
      else if (!o.json && o.live.mounting)
        fmt::print(stderr,
                   "\nperf live: calibrated from the T-pose; to refine the sensors' offsets, stand "
                   "relaxed for {:g} s: arms down a little away from the hips, toes out\n",
                   o.live.hold_s);
    }
    if (session.map_assigned() && !announced_map) {
      announced_map = true;
      if (!o.json)
        fmt::print(stderr, "\nperf live: trackers assigned from the T-pose:\n{}", session.map().to_json(db.layout));
    }
    if (now - last_save >= kSaveEveryS) {
      last_save = now;
      try {
        recorder.save();
      } catch (const base::Error& e) {  // a full disk does not end the performance; the final save says so
        fmt::print(stderr, "\nperf live: could not save the recordings: {}\n", e.what());
      }
    }
    // Before the first pose, the receiver hears the state: when it changes, and every second.
    if (avatar && !session.posed() && (session.state() != avatar_state || now - last_avatar_status >= 1.0)) {
      avatar_state = session.state();
      last_avatar_status = now;
      avatar->send_status(now, vmc_calibration(avatar_state));
    }
    if (now - last_status >= 1.0) {
      const double span = now - last_status;
      last_status = now;
      if (!o.json && (is_terminal_stderr() || now - last_log >= 5.0)) {
        last_log = now;
        const std::string status =
            "perf live: " +
            perf_live::status_line(session, now, static_cast<double>(window_frames) / span,
                                   window_latency_ms.empty() ? 0.0 : base::percentile(window_latency_ms, 0.5));
        if (is_terminal_stderr())
          progress_line(status);
        else
          fmt::print(stderr, "{}\n", status);  // a log line every 5 s
      }
      window_frames = 0;
      window_latency_ms.clear();
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  recorder.save();
  const auto& c = session.counts();
  const double wall = base::seconds_since(t0);
  if (o.json) {
    nlohmann::json j = {{"listen", live::to_string(at)},
                        {"seconds", wall},
                        {"packets", c.packets},
                        {"malformed_packets", c.malformed_packets + oversized},
                        {"malformed_messages", c.malformed_messages},
                        {"unknown_messages", c.unknown_messages},
                        {"stale_readings", session.trackers().counts().stale},
                        {"unmapped_readings", session.trackers().counts().unmapped},
                        {"frames", c.frames},
                        {"held_frames", c.held_frames},
                        {"calibrations", c.calibrations},
                        {"mounting_calibrations", c.mounting_calibrations},
                        {"map_assigned", session.map_assigned()},
                        {"map", nlohmann::json::parse(session.map().to_json(db.layout))["trackers"]},
                        {"recorded_frames", recorder.take_frames()},
                        {"sent_poses", avatar ? avatar->counts().poses : 0},
                        {"latency_ms_median", latency_ms.empty() ? 0.0 : base::percentile(latency_ms, 0.5)},
                        {"latency_ms_p99", latency_ms.empty() ? 0.0 : base::percentile(latency_ms, 0.99)}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  progress_line("", true);
  fmt::print(
      "{} packets in {:.1f} s: {} frames ({} held), {} calibrations ({} with the mounting pose); malformed {}, "
      "unknown {}, stale {}\n",
      c.packets, wall, c.frames, c.held_frames, c.calibrations, c.mounting_calibrations,
      c.malformed_packets + c.malformed_messages + oversized, c.unknown_messages, session.trackers().counts().stale);
  if (!o.record.empty() && recorder.take_frames() > 0)
    fmt::print("wrote {} ({} frames at {:.0f} fps)\n", o.record, recorder.take_frames(), recorder.take_fps());
  if (!o.record_sensors.empty() && recorder.arrived_frames() > 0)
    fmt::print("wrote {} ({} frames as they arrived)\n", o.record_sensors, recorder.arrived_frames());
}

}  // namespace

void register_perf_live(CLI::App& perf) {
  auto o = std::make_shared<LiveCliOptions>();
  auto* cmd = perf.add_subcommand("live", "A live performance from VMC trackers over UDP (OSC), recorded as BVH.");
  cmd->add_option("--db", o->db, "Motion database (troupe perf build-db)")->required();
  cmd->add_option("--listen", o->listen, "Where to receive tracker messages, HOST:PORT")->capture_default_str();
  cmd->add_option("--map", o->map,
                  "Tracker map JSON {\"trackers\": {SERIAL: SENSOR}} (default: assigned from the first still T-pose)");
  cmd->add_option("--calibrate-after", o->live.calibrate_after_s,
                  "Calibrate this many seconds after every tracker is on, still or not (default: a still hold)")
      ->check(between(0, 600, "a delay in seconds"));
  add_number(*cmd, "--hold-seconds", o->live.hold_s, "Length of the calibration hold",
             above(0, 10, "a hold in seconds"));
  cmd->add_flag("!--no-mounting", o->live.mounting,
                "Do not refine the calibration from a still mounting pose (arms down, toes out) after the T-pose");
  add_number(*cmd, "--timeout-ms", o->timeout_ms, "A tracker silent this long is missing from the frame",
             above(0, 10000, "a timeout in milliseconds"));
  cmd->add_option("--record", o->record, "Write the take as BVH (at the end, and every 10 s)");
  cmd->add_option("--record-sensors", o->record_sensors,
                  "Write the frames as they arrived as sensor CSV (replay with perf run)");
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (default: at Ctrl+C)")
      ->check(between(0, 1e6, "a duration in seconds"));
  cmd->add_flag("--json", o->json, "Print a JSON summary at the end (no status line)");
  add_avatar_send_options(*cmd, o->avatar);
  add_pipeline_options(*cmd, o->pipeline);
  cmd->footer(
      "Hold the T-pose to calibrate; then stand relaxed (arms down a little away from the hips, toes out) as long\n"
      "to refine the sensors' offsets (the mounting calibration, docs/perf.md). Press Enter (or send\n"
      "/troupe/calibrate) to calibrate again at any time.\n"
      "Example:\n  troupe perf live --db perf.db --record take.bvh --send 127.0.0.1:39539\n"
      "  troupe perf send --sensors walk.sensors.csv --rate 120   # in another terminal: trackers for it");
  cmd->callback([o] { run_perf_live(*o); });
}

}  // namespace troupe::app
