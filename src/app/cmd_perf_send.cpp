// troupe perf send: play a sensor stream out as VMC tracker messages over
// UDP, paced at a tracker's rate, optionally through a lossy, jittery link:
// a stand-in for SteamVR or SlimeVR trackers, for demos and tests.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/perf_cli.h"
#include "base/clock.h"
#include "base/error.h"
#include "live/faulty_link.h"
#include "live/udp_socket.h"
#include "perf/sensor_stream.h"
#include "perf_live/tracker_send.h"

namespace troupe::app {

namespace {

struct SendOptions {
  std::string sensors, to = "127.0.0.1:39540";
  double rate_hz = 0;  // 0: the stream's own
  double loss = 0, jitter_ms = 0;
  std::uint64_t seed = 1;
  int loops = 1;
  perf_live::TrackerAddress address = perf_live::TrackerAddress::vmc_tracker;
  bool json = false;
};

// The sensor CSV's positions are centimetres (perf/sensor_stream.h).
constexpr double kStreamUnitsPerMetre = 100;

void run_perf_send(const SendOptions& o) {
  const perf::SensorStream stream = perf::read_sensor_csv(o.sensors);
  if (stream.frame_count() < 2) throw base::Error(o.sensors + ": a stream to send needs at least 2 frames");
  const live::UdpEndpoint to = live::parse_endpoint(o.to, "--to");
  const double span_s = stream.times.back() - stream.times.front();
  const double rate = o.rate_hz > 0 ? o.rate_hz : (stream.frame_count() - 1) / span_s;
  const long frames_per_loop = static_cast<long>(std::floor(span_s * rate + 1e-9)) + 1;
  const long frames = frames_per_loop * o.loops;

  live::FaultyLink link(o.loss, o.jitter_ms / 1000, o.seed);
  live::UdpSocket socket = live::UdpSocket::unbound();
  std::vector<perf::SensorSample> samples(static_cast<std::size_t>(stream.sensor_count()));
  std::vector<std::byte> datagram;
  long sent = 0, refused = 0;
  const auto t0 = base::Clock::now();
  const auto at = [&](double s) {
    return t0 + std::chrono::duration_cast<base::Clock::duration>(std::chrono::duration<double>(s));
  };
  // Sends what the link has due by now; sleeps until `until_s`, sending what
  // falls due on the way.
  const auto deliver_until = [&](double until_s) {
    for (;;) {
      const double now = base::seconds_since(t0);
      while (link.pop_due(now, datagram)) (socket.send_to(to, datagram) ? sent : refused) += 1;
      if (now >= until_s) return;
      std::this_thread::sleep_until(at(std::min(until_s, link.next_due_s())));
    }
  };
  double last_report = 0;
  for (long k = 0; k < frames; ++k) {
    const double tick_s = static_cast<double>(k) / rate;
    deliver_until(tick_s);
    const double stream_t = stream.times.front() + static_cast<double>(k % frames_per_loop) / rate;
    perf::sample_stream_at(stream, stream_t, samples);
    link.push(perf_live::tracker_bundle(stream.names, samples, tick_s, kStreamUnitsPerMetre, o.address),
              base::seconds_since(t0));
    deliver_until(tick_s);
    if (!o.json && tick_s - last_report >= 1.0) {
      last_report = tick_s;
      progress_line(
          fmt::format("perf send: frame {}/{} to {}, {} dropped", k + 1, frames, live::to_string(to), link.dropped()));
    }
  }
  while (link.waiting() > 0) deliver_until(link.next_due_s());  // the jitter's stragglers
  const double wall_s = base::seconds_since(t0);
  if (o.json) {
    nlohmann::json j = {{"to", live::to_string(to)}, {"rate_hz", rate},           {"frames", frames},
                        {"bundles_sent", sent},      {"dropped", link.dropped()}, {"refused", refused},
                        {"sensors", stream.names},   {"seconds", wall_s}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  if (frames_per_loop > 1) progress_line("", true);
  fmt::print("sent {} of {} frames to {} at {:.1f} Hz in {:.2f} s ({} dropped by --loss{})\n", sent, frames,
             live::to_string(to), rate, wall_s, link.dropped(),
             refused ? fmt::format(", {} refused by the system", refused) : "");
}

}  // namespace

void register_perf_send(CLI::App& perf) {
  auto o = std::make_shared<SendOptions>();
  auto* cmd = perf.add_subcommand(
      "send", "Play a sensor stream out as VMC tracker messages over UDP (a stand-in for live trackers).");
  cmd->add_option("--sensors", o->sensors, "Sensor stream CSV (time,sensor,px,py,pz,qw,qx,qy,qz,valid)")->required();
  cmd->add_option("--to", o->to, "Receiver, HOST:PORT (perf live listens on 39540)")->capture_default_str();
  cmd->add_option("--rate", o->rate_hz, "Frames per second to send, resampled from the stream (default: its own)")
      ->check(between(0, 1000, "a rate in Hz"));
  cmd->add_option("--loss", o->loss, "Drop each bundle with this probability")
      ->capture_default_str()
      ->check(between(0, 1, "a probability"));
  cmd->add_option("--jitter-ms", o->jitter_ms, "Delay each bundle by up to this much (reorders them)")
      ->capture_default_str()
      ->check(between(0, 1000, "a delay in milliseconds"));
  cmd->add_option("--seed", o->seed, "Seed of the loss and jitter")->capture_default_str();
  cmd->add_option("--loops", o->loops, "Play the stream this many times")
      ->capture_default_str()
      ->check(between(1, 1e6, "a number of loops"));
  cmd->add_option("--as", o->address,
                  "vmc: /VMC/Ext/Tra/Pos, serial = sensor name; troupe: /troupe/sensor with the name")
      ->transform(CLI::CheckedTransformer(std::map<std::string, perf_live::TrackerAddress>{
          {"vmc", perf_live::TrackerAddress::vmc_tracker}, {"troupe", perf_live::TrackerAddress::troupe_sensor}}))
      ->default_str("vmc");
  cmd->add_flag("--json", o->json, "Print a JSON summary (no progress line)");
  cmd->footer(
      "Positions go out in metres in Unity's frame (left-handed, Y up), one bundle per frame ending with /VMC/Ext/T.\n"
      "Example:\n  troupe perf reconstruct --db perf.db --from-bvh walk.bvh --out walk.bvh   # writes "
      "walk.sensors.csv\n"
      "  troupe perf send --sensors walk.sensors.csv --rate 120 --loss 0.1 --jitter-ms 20");
  cmd->callback([o] { run_perf_send(*o); });
}

}  // namespace troupe::app
