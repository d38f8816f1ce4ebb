// The live loop on loopback, as a user runs it: troupe perf send plays a
// held-out clip's synthetic trackers (with loss and jitter) into troupe
// perf live, which assigns the trackers from the T-pose, calibrates, and
// records the take as BVH and the arrivals as sensor CSV, and sends the
// poses to an independent VMC receiver. Loopback only, about 10 s.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "motion/bvh.h"
#include "perf/sensor_stream.h"
#include "test_support.h"
#include "test_support_live.h"

using namespace troupe;

TEST(PerfLive, TrackersFromPerfSendBecomeARecordedTake) {
  TROUPE_REQUIRE_DATA();
  test::ScratchDir dir("perf-live");
  const test::CliPerformance p = test::small_cli_performance(dir);
  ASSERT_TRUE(p.ok) << p.output;
  const perf::SensorStream sent = perf::read_sensor_csv(p.sensors);
  // A free port: bound, read, released.
  const std::uint16_t port = test::free_udp_port();
  const std::string at = "127.0.0.1:" + std::to_string(port);
  // And an avatar: an independent VMC receiver (tests/vmc_receiver.py).
  const std::uint16_t avatar_port = test::free_udp_port();
  const double seconds = sent.times.back() + 1.5;
  test::CommandResult live, send;
  const test::CommandResult avatar = test::with_vmc_receiver(avatar_port, dir.file("avatar.json"), 3, [&] {
    std::thread receiver([&] {
      live = test::run_troupe("perf live --db " + p.db + " --listen " + at + " --duration " + std::to_string(seconds) +
                              " --record " + dir.file("take.bvh") + " --record-sensors " + dir.file("take.csv") +
                              " --send 127.0.0.1:" + std::to_string(avatar_port) + " --json < /dev/null");
    });
    // Send once perf live listens (it loads the database first).
    EXPECT_TRUE(test::wait_for_udp_port(port)) << "perf live did not bind " << at;
    send = test::run_troupe("perf send --sensors " + p.sensors + " --to " + at +
                            " --rate 120 --loss 0.05 --jitter-ms 10 --json");
    receiver.join();
  });
  ASSERT_EQ(send.exit_code, 0) << send.output;
  ASSERT_EQ(avatar.exit_code, 0) << avatar.output;
  ASSERT_EQ(live.exit_code, 0) << live.output;
  const auto s = nlohmann::json::parse(send.output);
  const auto j = nlohmann::json::parse(live.output);
  EXPECT_EQ(j["packets"], s["bundles_sent"]);  // loopback loses nothing of what was sent
  EXPECT_EQ(j["malformed_packets"], 0);
  EXPECT_EQ(j["calibrations"], 1);
  EXPECT_EQ(j["mounting_calibrations"], 0);  // the performer walks off after the T-pose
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
  // The avatar got every pose, each with the 21 bones, at the trackers' rate
  // (120 Hz less the 5 % lost), and the calibration states before them.
  std::ifstream in(dir.file("avatar.json"));
  const nlohmann::json got = nlohmann::json::parse(in);
  EXPECT_EQ(got["pose_bundles"], j["sent_poses"]);
  EXPECT_EQ(got["pose_bundles"], j["frames"].get<long>() - j["held_frames"].get<long>());
  EXPECT_EQ(got["bones_min"], 21);
  EXPECT_EQ(got["bones_max"], 21);
  EXPECT_NEAR(got["rate_hz"].get<double>(), 114, 20);
  const std::vector<int> states = got["calibration_states"];
  EXPECT_EQ(states.back(), 3);   // calibrated
  EXPECT_GE(states.size(), 2u);  // waiting or calibrating (status bundles) before it
}
