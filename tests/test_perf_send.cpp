// troupe perf send on loopback: every frame leaves as one VMC bundle, in
// metres in Unity's frame, paced at the rate asked for; --loss drops what
// its summary says; invalid samples are not sent. Loopback only, under 3 s.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "live/osc_packet.h"
#include "live/udp_socket.h"
#include "live/vmc_input.h"
#include "test_support.h"

using namespace troupe;

namespace {

// 0.5 s at 30 fps of three sensors; hand_r lost in frames 5..7.
std::string write_stream(const test::ScratchDir& dir) {
  const std::string path = dir.file("s.csv");
  std::ofstream out(path);
  out << std::setprecision(17) << "time,sensor,px,py,pz,qw,qx,qy,qz,valid\n";
  for (int f = 0; f <= 15; ++f) {
    const double t = f / 30.0;
    out << t << ",pelvis," << 10 * t << ",95,0,1,0,0,0,1\n";
    out << t << ",hand_l,70,140," << -20 * t << ",0.70710678,0,0.70710678,0,1\n";
    out << t << ",hand_r,-70,140,0,1,0,0,0," << (f >= 5 && f <= 7 ? 0 : 1) << "\n";
  }
  return path;
}

struct Received {
  long packets = 0, malformed = 0, time_messages = 0;
  std::map<std::string, long> per_tracker;
  std::map<std::string, live::TrackerReading> last;
};

// Receives on `socket` until `stop` and 300 ms without a packet.
Received receive(live::UdpSocket& socket, const std::atomic<bool>& stop) {
  Received r;
  std::vector<std::byte> buffer(live::kMaxOscPacketBytes);
  std::vector<live::OscMessage> messages;
  for (int idle = 0; !stop || idle < 6;) {
    const std::size_t n = socket.receive(buffer, 50);
    if (n == 0) {
      ++idle;
      continue;
    }
    idle = 0;
    ++r.packets;
    messages.clear();
    if (!live::decode_osc_packet(std::span(buffer).first(n), messages)) ++r.malformed;
    for (const auto& m : messages) {
      const live::VmcInput in = live::read_vmc_input(m);
      if (in.kind == live::VmcInputKind::tracker) {
        ++r.per_tracker[in.tracker.name];
        r.last[in.tracker.name] = in.tracker;
      } else if (m.address == "/VMC/Ext/T") {
        ++r.time_messages;
      }
    }
  }
  return r;
}

}  // namespace

TEST(PerfSend, EveryFrameIsOneBundleInUnitysFrameAndMetres) {
  test::ScratchDir dir("perf-send");
  const std::string csv = write_stream(dir);
  live::UdpSocket socket = live::UdpSocket::bind({"127.0.0.1", 0});
  std::atomic<bool> stop{false};
  Received got;
  std::thread rx([&] { got = receive(socket, stop); });
  const auto r = test::run_troupe("perf send --sensors " + csv + " --to 127.0.0.1:" + std::to_string(socket.port()) +
                            " --rate 60 --json");
  stop = true;
  rx.join();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["frames"], 31);  // 0.5 s at 60 Hz, both ends
  EXPECT_EQ(j["bundles_sent"], 31);
  EXPECT_EQ(j["dropped"], 0);
  EXPECT_GE(j["seconds"].get<double>(), 0.45);  // paced, not as fast as possible
  EXPECT_EQ(got.packets, 31);
  EXPECT_EQ(got.malformed, 0);
  EXPECT_EQ(got.time_messages, 31);
  EXPECT_EQ(got.per_tracker["pelvis"], 31);
  EXPECT_EQ(got.per_tracker["hand_l"], 31);
  // Lost in stream frames 5..7 (times 1/6..7/30 s): 60 Hz ticks 10..15 are
  // at or between lost frames, and 16 (8/30 s) interpolates from frame 7.
  EXPECT_EQ(got.per_tracker["hand_r"], 31 - 7);
  // The last frame, in metres, x mirrored; the quaternion's y mirrored too
  // (a turn of +90° about Y here is −90° in Unity).
  const auto& hand = got.last["hand_l"].pose;
  EXPECT_NEAR(hand.position_m.x, -0.70, 1e-6);
  EXPECT_NEAR(hand.position_m.y, 1.40, 1e-6);
  EXPECT_NEAR(hand.position_m.z, -0.10, 1e-6);
  EXPECT_NEAR(hand.rotation.w, std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(hand.rotation.y, -std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(got.last["pelvis"].pose.position_m.x, -0.05, 1e-6);
}

TEST(PerfSend, LossDropsWhatTheSummarySaysAndJitterKeepsEveryBundle) {
  test::ScratchDir dir("perf-send-loss");
  const std::string csv = write_stream(dir);
  live::UdpSocket socket = live::UdpSocket::bind({"127.0.0.1", 0});
  std::atomic<bool> stop{false};
  Received got;
  std::thread rx([&] { got = receive(socket, stop); });
  const auto r = test::run_troupe("perf send --sensors " + csv + " --to 127.0.0.1:" + std::to_string(socket.port()) +
                            " --rate 120 --loss 0.3 --jitter-ms 25 --seed 7 --as troupe --json");
  stop = true;
  rx.join();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const long dropped = j["dropped"];
  EXPECT_EQ(j["frames"], 61);
  EXPECT_GT(dropped, 5);
  EXPECT_LT(dropped, 35);
  EXPECT_EQ(j["bundles_sent"].get<long>(), 61 - dropped);
  EXPECT_EQ(got.packets, 61 - dropped);  // loopback loses nothing itself
  EXPECT_EQ(got.malformed, 0);
  EXPECT_EQ(got.per_tracker["pelvis"], 61 - dropped);
}

TEST(PerfSend, BadOptionsAreClearErrors) {
  test::ScratchDir dir("perf-send-bad");
  const std::string csv = write_stream(dir);
  auto r = test::run_troupe("perf send --sensors " + csv + " --to nowhere:1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("troupe: error: --to: expected HOST:PORT"), std::string::npos) << r.output;
  r = test::run_troupe("perf send --sensors " + csv + " --loss 2");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--loss: expected a probability between 0 and 1, got 2"), std::string::npos) << r.output;
  r = test::run_troupe("perf send --sensors " + dir.file("missing.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.csv"), std::string::npos) << r.output;
}
