// Live trackers into the pipeline's frames: the map file, the T-pose
// assignment, the newest reading per sensor, timeouts, reordering and a
// sender that restarts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "base/error.h"
#include "perf/sensor_layout.h"
#include "perf_live/tracker_frame.h"
#include "perf_live/tracker_map.h"

using namespace troupe;
using perf_live::TrackerFrame;
using perf_live::TrackerMap;

namespace {

std::pair<long, std::string> map_error(const std::string& text) {
  try {
    perf_live::parse_tracker_map(text, "trackers.json", perf::default_layout());
  } catch (const base::ParseError& e) {
    return {e.line(), e.what()};
  }
  return {-1, "no error"};
}

live::TrackerReading reading(const std::string& name, double x_m, double y_m, double z_m) {
  live::TrackerReading r;
  r.name = name;
  r.pose = {{x_m, y_m, z_m}, motion::Quat::identity()};
  return r;
}

}  // namespace

TEST(TrackerMap, AMapFileNamesTheSensorsAndErrorsNameTheLine) {
  const perf::SensorLayout layout = perf::default_layout();
  const TrackerMap m =
      perf_live::parse_tracker_map(R"({"trackers": {"LHR-A": "hand_r", "LHR-B": "pelvis"}})", "trackers.json", layout);
  ASSERT_EQ(m.sensor_of.size(), 2u);
  EXPECT_EQ(m.sensor_of.at("LHR-A"), 2);
  EXPECT_EQ(m.sensor_of.at("LHR-B"), 0);
  EXPECT_EQ(perf_live::parse_tracker_map(m.to_json(layout), "again.json", layout).sensor_of, m.sensor_of);
  EXPECT_EQ(map_error("{\n  \"trackers\": {\n    \"A\": \"pelvis\",\n    \"B\": \"tail\"\n  }\n}\n"),
            (std::pair<long, std::string>{
                4,
                "trackers.json:4: tracker 'B': the layout has no sensor 'tail' (it has pelvis, hand_l, hand_r, "
                "ankle_l, ankle_r)"}));
  EXPECT_EQ(map_error("{\"trackers\": {\"A\": \"pelvis\",\n \"B\": \"pelvis\"}}").second,
            "trackers.json:2: sensor 'pelvis' is given to both 'A' and 'B'");
  EXPECT_EQ(map_error("{\"trackers\": {\"A\": 3}}").second,
            "trackers.json:1: tracker 'A': expected the name of a sensor");
  EXPECT_EQ(map_error("[1]").second, "trackers.json:1: expected {\"trackers\": {\"TRACKER\": \"SENSOR\", ...}}");
  EXPECT_NE(map_error("{\"trackers\": {\"A\": \"pelvis\", \"A\": \"hand_l\"}}").second.find("trackers.json:1"),
            std::string::npos);
}

TEST(TrackerMap, TheTPoseAssignsTrackersByHeightAndSide) {
  // The layout's sites in a T-pose (cm, facing +Z: the character's left is +X).
  const std::vector<motion::Vec3> sites = {{0, 95, 0}, {75, 140, 0}, {-75, 140, 0}, {12, 8, -5}, {-12, 8, -5}};
  // A smaller performer 2 m away, trackers listed in another order, with noise.
  const std::vector<std::string> names = {"T-ankleR", "T-handL", "T-pelvis", "T-ankleL", "T-handR"};
  const std::vector<int> truth = {4, 1, 0, 3, 2};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 2);
  std::vector<motion::Vec3> seen;
  for (int s : truth) {
    const motion::Vec3 p = sites[static_cast<std::size_t>(s)];
    seen.push_back({200 + 0.9 * p.x + noise(rng), 0.9 * p.y + noise(rng), 150 + p.z + noise(rng)});
  }
  const TrackerMap m = perf_live::assign_by_t_pose(names, seen, sites);
  for (std::size_t t = 0; t < names.size(); ++t) EXPECT_EQ(m.sensor_of.at(names[t]), truth[t]) << names[t];
  EXPECT_THROW(perf_live::assign_by_t_pose(std::span(names).first(4), std::span(seen).first(4), sites), base::Error);
}

TEST(TrackerFrame, NewestReadingPerSensorTimeoutsAndUnmappedTrackers) {
  TrackerFrame frame(3, 0.1, 100);
  TrackerMap map;
  map.sensor_of = {{"A", 0}, {"B", 1}, {"C", 2}};
  frame.set_map(map);
  std::vector<perf::SensorSample> out(3);
  frame.frame(0, out);
  EXPECT_FALSE(out[0].valid);  // never heard from
  EXPECT_TRUE(std::isinf(frame.age_s(0, 0)));
  EXPECT_TRUE(frame.take(reading("A", 0.5, 1.0, 0.25), 1.00, NAN));
  EXPECT_TRUE(frame.take(reading("B", 0, 1, 0), 1.02, NAN));
  EXPECT_FALSE(frame.take(reading("Z", 0, 1, 0), 1.02, NAN));
  frame.frame(1.05, out);
  ASSERT_TRUE(out[0].valid);
  EXPECT_NEAR(out[0].position.x, -50, 1e-12);  // Unity metres → troupe centimetres, x mirrored
  EXPECT_NEAR(out[0].position.z, 25, 1e-12);
  EXPECT_TRUE(out[1].valid);
  EXPECT_FALSE(out[2].valid);
  EXPECT_EQ(frame.fresh(1.05), 2);
  EXPECT_NEAR(frame.age_s(1, 1.05), 0.03, 1e-12);
  // A's reading goes stale after the timeout; B's is still fresh.
  frame.frame(1.11, out);
  EXPECT_FALSE(out[0].valid);
  EXPECT_TRUE(out[1].valid);
  // Back: taken at once.
  EXPECT_TRUE(frame.take(reading("A", 0.6, 1.0, 0.25), 1.2, NAN));
  frame.frame(1.2, out);
  EXPECT_TRUE(out[0].valid);
  EXPECT_NEAR(out[0].position.x, -60, 1e-12);
  EXPECT_EQ(frame.counts().taken, 3);
  EXPECT_EQ(frame.counts().unmapped, 1);
  EXPECT_EQ(frame.unmapped_names(), std::vector<std::string>{"Z"});
}

TEST(TrackerFrame, ReorderedReadingsAreDroppedAndASenderRestartIsTaken) {
  TrackerFrame frame(1, 0.5, 100);
  TrackerMap map;
  map.sensor_of = {{"A", 0}};
  frame.set_map(map);
  std::vector<perf::SensorSample> out(1);
  EXPECT_TRUE(frame.take(reading("A", 0.10, 1, 0), 0.00, 20.000));
  EXPECT_TRUE(frame.take(reading("A", 0.30, 1, 0), 0.01, 20.016));
  EXPECT_FALSE(frame.take(reading("A", 0.20, 1, 0), 0.02, 20.008));  // sent before the one kept
  frame.frame(0.02, out);
  EXPECT_NEAR(out[0].position.x, -30, 1e-12);
  EXPECT_EQ(frame.counts().stale, 1);
  // The sender restarts: its clock goes back to 0.
  EXPECT_TRUE(frame.take(reading("A", 0.40, 1, 0), 0.03, 0.0));
  EXPECT_TRUE(frame.take(reading("A", 0.50, 1, 0), 0.04, 0.008));
  frame.frame(0.04, out);
  EXPECT_NEAR(out[0].position.x, -50, 1e-12);
}

TEST(TrackerFrame, RefusesNonsenseSettings) {
  EXPECT_THROW(TrackerFrame(0, 0.1, 100), base::Error);
  EXPECT_THROW(TrackerFrame(9, 0.1, 100), base::Error);
  EXPECT_THROW(TrackerFrame(3, 0, 100), base::Error);
  EXPECT_THROW(TrackerFrame(3, 0.1, -1), base::Error);
  EXPECT_THROW(TrackerFrame(3, NAN, 100), base::Error);
}
