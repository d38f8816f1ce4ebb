// The sensor CSV format: round trip, and clear errors for malformed streams.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "motion/quat.h"
#include "motion/skeleton.h"
#include "perf/sensor_layout.h"
#include "perf/sensor_stream.h"

using namespace troupe;

namespace {

const char* kHeader = "time,sensor,px,py,pz,qw,qx,qy,qz,valid\n";

void expect_error(const std::string& text, long line, const std::string& part) {
  try {
    perf::parse_sensor_csv(text, "s.csv");
    FAIL() << "expected an error containing " << part;
  } catch (const troupe::base::ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(SensorCsv, RoundTrip) {
  perf::SensorStream s;
  s.names = {"pelvis", "hand_l"};
  s.times = {0.0, 1.0 / 30};
  s.samples = {{{1, 2, 3}, {1, 0, 0, 0}, true},
               {{4, 5, 6}, {0.7071068, 0.7071068, 0, 0}, true},
               {{1.5, 2, 3}, {1, 0, 0, 0}, true},
               {{}, {1, 0, 0, 0}, false}};
  const perf::SensorStream back = perf::parse_sensor_csv(perf::sensor_csv(s), "rt.csv");
  ASSERT_EQ(back.sensor_count(), 2);
  ASSERT_EQ(back.frame_count(), 2);
  EXPECT_NEAR(back.frame(1)[0].position.x, 1.5, 1e-9);
  EXPECT_NEAR(back.frame(0)[1].orientation.x, 0.7071068, 1e-6);
  EXPECT_FALSE(back.frame(1)[1].valid);
  EXPECT_EQ(back.find("hand_l"), 1);
}

TEST(SensorCsv, NanOrInfiniteReadingsBecomeInvalidSamples) {
  const std::string text = std::string(kHeader) + "0,pelvis,nan,0,0,1,0,0,0,1\n0,hand,0,0,0,inf,0,0,0,1\n";
  const auto s = perf::parse_sensor_csv(text, "nan.csv");
  EXPECT_FALSE(s.frame(0)[0].valid);
  EXPECT_FALSE(s.frame(0)[1].valid);
  EXPECT_TRUE(std::isfinite(s.frame(0)[0].position.x));  // NaN never stays in the sample
}

TEST(SensorCsv, MalformedStreamsAreClearErrors) {
  expect_error("", 0, "expected the header");
  expect_error("t,s\n", 1, "expected the header");
  expect_error(std::string(kHeader) + "0,pelvis,1,2,3,1,0,0\n", 2, "expected 10 comma-separated fields, got 8");
  expect_error(std::string(kHeader) + "0,pelvis,x,2,3,1,0,0,0,1\n", 2, "expected a number for px");
  expect_error(std::string(kHeader) + "0,pelvis,1,2,3,1,0,0,0,2\n", 2, "valid to be 0 or 1");
  // Time must increase.
  expect_error(std::string(kHeader) + "0.1,pelvis,1,2,3,1,0,0,0,1\n0.05,pelvis,1,2,3,1,0,0,0,1\n", 3,
               "does not increase");
  // A frame lacking a sensor of the first frame.
  expect_error(
      std::string(kHeader) +
          "0,pelvis,1,2,3,1,0,0,0,1\n0,hand,1,2,3,1,0,0,0,1\n0.1,pelvis,1,2,3,1,0,0,0,1\n0.2,pelvis,1,2,3,1,0,0,0,1\n"
          "0.2,hand,1,2,3,1,0,0,0,1\n",
      4, "lacks sensor(s) hand");
  // A sensor repeated within a frame, and an unknown one.
  expect_error(std::string(kHeader) + "0,pelvis,1,2,3,1,0,0,0,1\n0,pelvis,1,2,3,1,0,0,0,1\n", 3, "appears twice");
  expect_error(std::string(kHeader) + "0,pelvis,1,2,3,1,0,0,0,1\n0.1,ghost,1,2,3,1,0,0,0,1\n", 3, "not among");
  expect_error(std::string(kHeader), 0, "no sensor rows");
}

TEST(SensorStream, SampledBetweenFramesByInterpolation) {
  perf::SensorStream s;
  s.names = {"a", "b"};
  s.times = {0.0, 0.1, 0.2};
  const motion::Quat q90 = motion::quat_from_axis_angle({0, 1, 0}, 1.5707963267948966);
  s.samples = {{{0, 0, 0}, {}, true},  {{5, 0, 0}, {}, true},  {{10, 0, 0}, q90, true},
               {{7, 0, 0}, {}, false}, {{20, 0, 0}, {}, true}, {{9, 9, 9}, {}, true}};
  std::vector<perf::SensorSample> out(2);
  ASSERT_TRUE(perf::sample_stream_at(s, 0.05, out));
  EXPECT_NEAR(out[0].position.x, 5, 1e-12);
  EXPECT_NEAR(motion::geodesic_angle(out[0].orientation, motion::quat_from_axis_angle({0, 1, 0}, 0.7853981633974483)),
              0, 1e-9);
  EXPECT_FALSE(out[1].valid);  // b is lost at 0.1 s: so is every time next to it
  ASSERT_TRUE(perf::sample_stream_at(s, 0.1, out));
  EXPECT_NEAR(out[0].position.x, 10, 1e-12);
  EXPECT_FALSE(out[1].valid);
  ASSERT_TRUE(perf::sample_stream_at(s, 0.2, out));
  EXPECT_TRUE(out[1].valid);
  EXPECT_EQ(out[1].position.x, 9);
  // Before the first frame, after the last, NaN: the nearest end.
  ASSERT_TRUE(perf::sample_stream_at(s, -3, out));
  EXPECT_EQ(out[1].position.x, 5);
  ASSERT_TRUE(perf::sample_stream_at(s, 99, out));
  EXPECT_EQ(out[1].position.x, 9);
  ASSERT_TRUE(perf::sample_stream_at(s, std::nan(""), out));
  EXPECT_EQ(out[0].position.x, 0);
  std::vector<perf::SensorSample> three(3);
  EXPECT_FALSE(perf::sample_stream_at(s, 0.05, three));
  EXPECT_FALSE(perf::sample_stream_at(perf::SensorStream{}, 0, std::span<perf::SensorSample>{}));
}

TEST(SensorLayout, DefaultSubsetsAndJson) {
  const perf::SensorLayout l = perf::default_layout();
  ASSERT_EQ(l.size(), 5);
  EXPECT_EQ(l.sites[0].joint, "Hips");
  // Exactly the sensors named, in layout order (the pelvis only if named).
  const perf::SensorLayout s = l.subset({"hand_r"});
  ASSERT_EQ(s.size(), 1);
  EXPECT_EQ(s.sites[0].name, "hand_r");
  EXPECT_EQ(l.subset({"ankle_r", "pelvis", "hand_l"}).names(),
            (std::vector<std::string>{"pelvis", "hand_l", "ankle_r"}));
  EXPECT_THROW(l.subset({"tail"}), troupe::base::Error);
  EXPECT_THROW(l.subset({}), troupe::base::Error);
  EXPECT_THROW(l.subset({"hand_r", "hand_r"}), troupe::base::Error);
  const perf::SensorLayout back = perf::parse_layout_json(perf::layout_to_json(l), "l.json");
  ASSERT_EQ(back.size(), 5);
  EXPECT_EQ(back.sites[4].joint, "Foot_R");
  EXPECT_THROW(perf::parse_layout_json("{}", "bad.json"), troupe::base::ParseError);
  EXPECT_THROW(perf::parse_layout_json(R"({"sensors":[{"name":"a","joint":"b","rotation":[2,0,0,0]}]})", "bad.json"),
               troupe::base::ParseError);
  motion::Skeleton sk;
  sk.add_joint({"Hips", -1, {}, {}});
  try {
    l.joint_indices(sk);
    FAIL();
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("Hand_L (sensor hand_l)"), std::string::npos) << e.what();
  }
}

TEST(SensorLayout, ErrorsNameTheLineOfTheSensor) {
  const auto error = [](const std::string& text) -> std::pair<long, std::string> {
    try {
      perf::parse_layout_json(text, "rig.json");
    } catch (const troupe::base::ParseError& e) {
      return {e.line(), e.what()};
    }
    return {-1, "no error"};
  };
  const std::string head = "{\n  \"sensors\": [\n    {\"name\": \"pelvis\", \"joint\": \"Hips\"},\n";
  // Line 4: the second sensor.
  EXPECT_EQ(error(head + "    {\"name\": \"hand\", \"joint\": \"Hand_L\", \"offset\": [1, 2]}\n  ]\n}\n"),
            (std::pair<long, std::string>{4, "rig.json:4: sensor 2: expected \"offset\" as [x, y, z]"}));
  EXPECT_EQ(error(head + "    {\"name\": \"pelvis\", \"joint\": \"Head\"}\n  ]\n}\n").first, 4);
  const auto rotation =
      error(head + "    {\"name\": \"h\", \"joint\": \"Head\",\n     \"rotation\": [2, 0, 0, 0]}\n  ]\n}\n");
  EXPECT_EQ(rotation.first, 5) << rotation.second;
  EXPECT_NE(rotation.second.find("unit quaternion"), std::string::npos) << rotation.second;
  EXPECT_EQ(
      error(head + "    7\n  ]\n}\n"),
      (std::pair<long, std::string>{4, "rig.json:4: sensor 2: expected an object with string \"name\" and \"joint\""}));
}

TEST(SensorLayout, PelvisJointIsTheFirstBranchingJointFromTheRoot) {
  auto skeleton = [](const std::vector<int>& parents) {
    motion::Skeleton s;
    for (std::size_t j = 0; j < parents.size(); ++j) s.add_joint({"j" + std::to_string(j), parents[j], {0, 1, 0}, {}});
    return s;
  };
  // joint_Root → Hips → {Spine, UpperLeg_L, UpperLeg_R} (the Bandai rig's top).
  EXPECT_EQ(perf::pelvis_joint(skeleton({-1, 0, 1, 1, 1})), 1);
  // A root that branches itself.
  EXPECT_EQ(perf::pelvis_joint(skeleton({-1, 0, 0, 1})), 0);
  // A chain that never branches: the root.
  EXPECT_EQ(perf::pelvis_joint(skeleton({-1, 0, 1, 2})), 0);
  EXPECT_EQ(perf::pelvis_joint(skeleton({-1})), 0);
  EXPECT_EQ(perf::site_on_joint({4, 1, 7}, 1), 1);
  EXPECT_EQ(perf::site_on_joint({4, 7}, 1), -1);
}
