// The live loop on loopback, as a user runs it: troupe perf send plays a
// held-out clip's synthetic trackers (with loss and jitter) into troupe
// perf live, which assigns the trackers from the T-pose, calibrates, and
// records the take as BVH and the arrivals as sensor CSV. Loopback only,
// about 10 s.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "live/udp_socket.h"
#include "motion/bvh.h"
#include "perf/sensor_stream.h"
#include "test_support.h"

using namespace troupe;

namespace {

// Whether a UDP socket is bound to 127.0.0.1:port, from the kernel's table
// (looking does not disturb the process that binds it).
bool udp_port_bound(std::uint16_t port) {
  std::ifstream table("/proc/net/udp");
  char want[16];
  std::snprintf(want, sizeof want, "0100007F:%04X", port);
  for (std::string line; std::getline(table, line);)
    if (line.find(want) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(PerfLive, TrackersFromPerfSendBecomeARecordedTake) {
  TROUPE_REQUIRE_DATA();
  test::ScratchDir dir("perf-live");
  const std::string d = test::data_dir() + "/mocap/bandai1/";
  auto r = test::run_troupe("perf build-db --files " + d + "dataset-1_walk_normal_001.bvh " + d +
                            "dataset-1_run_normal_001.bvh " + d + "dataset-1_bow_normal_001.bvh --out " +
                            dir.file("small.db"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_troupe("perf reconstruct --db " + dir.file("small.db") + " --from-bvh " + d +
                       "dataset-1_walk_happy_001.bvh --out " + dir.file("rec.bvh"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const perf::SensorStream sent = perf::read_sensor_csv(dir.file("rec.sensors.csv"));
  // A free port: bound, read, released.
  std::uint16_t port = 0;
  {
    live::UdpSocket probe = live::UdpSocket::bind({"127.0.0.1", 0});
    port = probe.port();
  }
  const std::string at = "127.0.0.1:" + std::to_string(port);
  const double seconds = sent.times.back() + 1.5;
  test::CommandResult live;
  std::thread receiver([&] {
    live = test::run_troupe("perf live --db " + dir.file("small.db") + " --listen " + at + " --duration " +
                            std::to_string(seconds) + " --record " + dir.file("take.bvh") + " --record-sensors " +
                            dir.file("take.csv") + " --json");
  });
  // Send once perf live listens (it loads the database first).
  for (int k = 0; k < 200 && !udp_port_bound(port); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_TRUE(udp_port_bound(port)) << "perf live did not bind " << at;  // (the thread is joined below either way)
  const auto send = test::run_troupe("perf send --sensors " + dir.file("rec.sensors.csv") + " --to " + at +
                                     " --rate 120 --loss 0.05 --jitter-ms 10 --json");
  receiver.join();
  ASSERT_EQ(send.exit_code, 0) << send.output;
  ASSERT_EQ(live.exit_code, 0) << live.output;
  const auto s = nlohmann::json::parse(send.output);
  const auto j = nlohmann::json::parse(live.output);
  EXPECT_EQ(j["packets"], s["bundles_sent"]);  // loopback loses nothing of what was sent
  EXPECT_EQ(j["malformed_packets"], 0);
  EXPECT_EQ(j["calibrations"], 1);
  EXPECT_TRUE(j["map_assigned"].get<bool>());
  for (const std::string name : {"pelvis", "hand_l", "hand_r", "ankle_l", "ankle_r"})
    EXPECT_EQ(j["map"][name], name);  // perf send names each tracker after its sensor
  EXPECT_GT(j["frames"].get<long>(), s["bundles_sent"].get<long>() * 3 / 4);
  // The take: every frame after calibration at the database's 30 fps.
  const motion::Clip take = motion::read_bvh_file(dir.file("take.bvh"));
  EXPECT_EQ(take.frame_count(), j["recorded_frames"]);
  EXPECT_NEAR(take.duration(), sent.times.back() - 1.0, 1.0);  // the clip after the ~1 s hold
  const perf::SensorStream arrived = perf::read_sensor_csv(dir.file("take.csv"));
  EXPECT_EQ(arrived.names, sent.names);
  EXPECT_GT(arrived.frame_count(), 500);
}
