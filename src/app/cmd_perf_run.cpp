// troupe perf run: drive the pipeline from a sensor stream as a live session
// would, frame by frame, optionally paced at the capture rate, with live fps
// and latency.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/perf_cli.h"
#include "base/clock.h"
#include "base/error.h"
#include "base/stats.h"
#include "motion/bvh.h"
#include "perf/evaluation.h"
#include "perf/motion_database.h"
#include "perf/pipeline.h"
#include "perf/sensor_stream.h"
#include "perf_live/avatar_output.h"

namespace troupe::app {

namespace {

using Clock = std::chrono::steady_clock;

struct RunOptions {
  std::string db, sensors, out;
  double calibration_s = 1.0;
  double mounting_s = 0;
  bool realtime = false;
  double speed = 1.0;
  bool json = false;
  perf::PipelineOptions pipeline;
  AvatarSendOptions avatar;
};

using base::ms_between;
using base::percentile;

// The live status line, over the last second: progress, the rate poses are
// produced at, the pipeline's time per frame and the latency (from a frame's
// arrival to its pose: the pipeline plus, when paced, the wake-up delay).
struct LiveStatus {
  Clock::time_point window_start;
  int window_frames = 0;
  double window_max_ms = 0, window_sum_ms = 0, window_pipeline_ms = 0;

  void add(double latency_ms, double pipeline_ms) {
    ++window_frames;
    window_sum_ms += latency_ms;
    window_pipeline_ms += pipeline_ms;
    window_max_ms = std::max(window_max_ms, latency_ms);
  }
  // Prints (every second) to the terminal, or as a log line when stderr is
  // not a terminal.
  void maybe_print(Clock::time_point now, int frame, int frames, int held, bool json) {
    const double span = std::chrono::duration<double>(now - window_start).count();
    if (span < 1.0 || json) return;
    const std::string line = fmt::format(
        "frame {}/{}  {:.1f} fps  pipeline {:.3f} ms  latency mean {:.3f} ms, max {:.3f} ms{}", frame, frames,
        window_frames / span, window_frames ? window_pipeline_ms / window_frames : 0.0,
        window_frames ? window_sum_ms / window_frames : 0.0, window_max_ms, held ? fmt::format("  held {}", held) : "");
    if (is_terminal_stderr())
      progress_line(line);
    else
      fmt::print(stderr, "{}\n", line);
    window_start = now;
    window_frames = 0;
    window_sum_ms = window_max_ms = window_pipeline_ms = 0;
  }
};

void run_perf_run(const RunOptions& o) {
  if (!(o.speed > 0) || !std::isfinite(o.speed)) throw base::Error("--speed must be a positive number");
  const perf::MotionDatabase db = perf::load_database(o.db);
  const perf::SensorStream stream = perf::read_sensor_csv(o.sensors);
  const int F = stream.frame_count();
  if (F < 2) throw base::Error(o.sensors + ": a stream needs at least two frames, it has " + std::to_string(F));
  const double dt_mean = (stream.times.back() - stream.times.front()) / (F - 1);
  const int t_pose_frames = std::max(1, static_cast<int>(std::lround(o.calibration_s / dt_mean)));
  const int mounting_frames = o.mounting_s > 0 ? std::max(1, static_cast<int>(std::lround(o.mounting_s / dt_mean))) : 0;
  const perf::Calibration calibration = perf::calibrate_stream(db, stream, t_pose_frames, mounting_frames);
  const int calibration_frames = t_pose_frames + mounting_frames;  // the performance starts after both holds
  perf::PerformancePipeline pipeline(db, calibration, o.pipeline);
  std::optional<perf_live::AvatarOutput> avatar;
  if (!o.avatar.send.empty())
    avatar.emplace(db, live::parse_endpoint(o.avatar.send, "--send"), o.avatar.retarget, db.units_per_metre());

  motion::Clip clip;
  clip.skeleton = db.skeleton;
  clip.frame_time = dt_mean;
  std::vector<double> latency_ms, pipeline_ms;
  latency_ms.reserve(static_cast<std::size_t>(F));
  pipeline_ms.reserve(static_cast<std::size_t>(F));
  int held = 0, late_frames = 0;
  if (!o.json && avatar)
    fmt::print("sending {} humanoid bones to {} (VMC)\n", avatar->bones(), live::to_string(avatar->to()));
  if (!o.json)
    fmt::print("{}: {} frames at {:.1f} fps, calibrated on the first {} ({}), method {}{}\n", o.sensors, F,
               1.0 / dt_mean, calibration_frames, fmt::format("{:.2f} s", calibration_frames * dt_mean),
               perf::to_string(o.pipeline.method),
               o.realtime ? fmt::format(", paced at {}× the capture rate", o.speed) : ", as fast as possible");
  const Clock::time_point start = Clock::now();
  LiveStatus live{start, 0, 0, 0, 0};
  const double t0 = stream.times[static_cast<std::size_t>(calibration_frames)];
  for (int f = calibration_frames; f < F; ++f) {
    // The frame "arrives" at its capture time (scaled by --speed) when paced.
    Clock::time_point arrival = Clock::now();
    if (o.realtime) {
      const double at_s = (stream.times[static_cast<std::size_t>(f)] - t0) / o.speed;
      const Clock::time_point due =
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(at_s));
      std::this_thread::sleep_until(due);
      arrival = due;
    }
    const double dt = stream.times[static_cast<std::size_t>(f)] - stream.times[static_cast<std::size_t>(f - 1)];
    const Clock::time_point begin = Clock::now();
    const perf::FrameReport r = pipeline.run(stream.frame(f), dt);
    const Clock::time_point done = Clock::now();
    const double latency = ms_between(arrival, done);
    latency_ms.push_back(latency);
    pipeline_ms.push_back(ms_between(begin, done));
    if (o.realtime && latency > 1000.0 * dt_mean / o.speed) ++late_frames;
    if (!r.posed) ++held;
    if (!o.out.empty()) clip.append(pipeline.pose().ref());
    if (avatar) avatar->send_pose(pipeline.pose(), stream.times[static_cast<std::size_t>(f)], !r.posed);
    live.add(latency, pipeline_ms.back());
    live.maybe_print(done, f - calibration_frames + 1, F - calibration_frames, held, o.json);
  }
  const double wall_s = base::seconds_since(start);
  progress_line("", true);
  if (!o.out.empty()) motion::write_bvh_file(clip, o.out);
  const int frames = F - calibration_frames;
  const double fps = wall_s > 0 ? frames / wall_s : 0;
  const double med = percentile(latency_ms, 0.5), p99 = percentile(latency_ms, 0.99),
               worst = latency_ms.empty() ? 0 : *std::max_element(latency_ms.begin(), latency_ms.end());
  const double pipe_med = percentile(pipeline_ms, 0.5), pipe_p99 = percentile(pipeline_ms, 0.99);
  if (o.json) {
    nlohmann::json j{{"frames", frames},
                     {"capture_fps", 1.0 / dt_mean},
                     {"realtime", o.realtime},
                     {"fps", fps},
                     {"wall_s", wall_s},
                     {"latency_ms_median", med},
                     {"latency_ms_p99", p99},
                     {"latency_ms_max", worst},
                     {"late_frames", late_frames},
                     {"held_frames", held},
                     {"method", std::string(perf::to_string(o.pipeline.method))},
                     {"pipeline_ms_median", pipe_med},
                     {"pipeline_ms_p99", pipe_p99}};
    if (!o.out.empty()) j["out"] = o.out;
    if (avatar) j["sent_poses"] = avatar->counts().poses;
    fmt::print("{}\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print(
      "{} frames in {:.2f} s: {:.1f} fps{}; pipeline median {:.3f} ms, p99 {:.3f} ms; latency median {:.3f} ms, "
      "p99 {:.3f} ms, max {:.3f} ms",
      frames, wall_s, fps, o.realtime ? fmt::format(" (capture rate {:.1f})", o.speed / dt_mean) : "", pipe_med,
      pipe_p99, med, p99, worst);
  if (o.realtime) fmt::print("; {} frames later than one frame period", late_frames);
  if (held) fmt::print("; {} frames held for missing sensors", held);
  fmt::print("\n");
  if (!o.out.empty()) fmt::print("wrote {}\n", o.out);
  if (avatar)
    fmt::print("sent {} poses to {}{}\n", avatar->counts().poses, live::to_string(avatar->to()),
               avatar->counts().refused ? fmt::format(" ({} refused)", avatar->counts().refused) : "");
}

}  // namespace

void register_perf_run(CLI::App& perf) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd =
      perf.add_subcommand("run", "Drive the pipeline from a sensor stream like a live session, with fps and latency.");
  cmd->add_option("--db", o->db, "Motion database (troupe perf build-db)")->required();
  cmd->add_option("--sensors", o->sensors,
                  "Sensor stream CSV (time,sensor,px,py,pz,qw,qx,qy,qz,valid); starts with the calibration hold")
      ->required();
  add_number(*cmd, "--calibration-seconds", o->calibration_s, "Length of the calibration hold at the start",
             above(0, 600, "a calibration hold in seconds"));
  add_number(*cmd, "--mounting-seconds", o->mounting_s,
             "Length of the mounting-pose hold after the T-pose (0: none; docs/perf.md, \"Mounting calibration\")",
             between(0, 600, "a mounting hold in seconds"));
  cmd->add_flag("--realtime", o->realtime, "Deliver frames at their capture times (else as fast as possible)");
  cmd->add_option("--speed", o->speed, "With --realtime: play the stream this many times faster")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Also write the poses as BVH");
  cmd->add_flag("--json", o->json, "Print a JSON summary (no live line)");
  add_avatar_send_options(*cmd, o->avatar);
  add_pipeline_options(*cmd, o->pipeline);
  cmd->footer(
      "Latency is the time from a frame's arrival (its capture time, when paced) to its pose.\n"
      "Example:\n  troupe perf reconstruct --db perf.db --from-bvh walk.bvh --out walk.bvh   # writes "
      "walk.sensors.csv\n"
      "  troupe perf run --db perf.db --sensors walk.sensors.csv --realtime\n"
      "  troupe perf run --db perf.db --sensors walk.sensors.csv --realtime --send 127.0.0.1:39539   # to an avatar");
  cmd->callback([o] { run_perf_run(*o); });
}

}  // namespace troupe::app
