// Every reader bounds what it accepts: counts, frame indices and magnitudes
// that would make an operation run for minutes, overflow positions or
// recurse without end are refused with a message naming the field and the
// limit, and JSON nested 100,000 deep is refused by every JSON reader.
#include <gtest/gtest.h>

#include <string>

#include "base/error.h"
#include "crowd/edit_ops.h"
#include "crowd/edit_session.h"
#include "crowd/import.h"
#include "crowd/scene.h"
#include "crowd/scene_json.h"
#include "motion/bvh.h"
#include "perf/sensor_layout.h"
#include "perf/sensor_stream.h"

using namespace troupe;

namespace {

// The message of the base::Error `f` throws ("no error" when it does not).
// Unlike test_support.h's error_of, only troupe's own error is caught: a
// limit refused with any other exception is a failure of the test.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const base::Error& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

const std::string kDeep = std::string(100000, '[') + std::string(100000, ']');

std::string scene_text(const std::string& start_frame, const std::string& path = "[[0, 0], [1, 0]]",
                       const std::string& time = "[0, 0.1]") {
  return R"({"format": "troupe-scene", "version": 1, "fps": 30, "characters": [
  {"id": 1, "start_frame": )" +
         start_frame + R"(, "path": )" + path + R"(, "time": )" + time + "}]}";
}

std::string ops_error(const std::string& op) {
  return error_of([&] { crowd::parse_ops("[" + op + "]", "edit.json"); });
}

// A BVH of a root with three channels and one frame of `values`.
std::string bvh(const std::string& values, const std::string& frame_time = "0.0333333") {
  return "HIERARCHY\nROOT hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zrotation\n"
         "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: " +
         frame_time + "\n" + values + "\n";
}

}  // namespace

TEST(SceneLimits, StartFrameBeyondTenMillionIsRefusedNamingTheField) {
  for (const char* f : {"-2147483648", "1000000000", "10000001"}) {
    const std::string e = error_of([&] { crowd::scene_from_json(scene_text(f), "s.json"); });
    EXPECT_HAS(e, "characters[0].start_frame");
    EXPECT_HAS(e, "10000000");
  }
  EXPECT_EQ(error_of([&] { crowd::scene_from_json(scene_text("-10000000"), "s.json"); }), "no error");
}

TEST(SceneLimits, CharacterWithOnePathPointIsRefused) {
  const std::string e = error_of([&] { crowd::scene_from_json(scene_text("0", "[[0, 0]]", "[0]"), "s.json"); });
  EXPECT_HAS(e, "1 path point, expected at least 2");
}

TEST(SceneLimits, FpsAboveAThousandIsRefused) {
  crowd::Scene s;
  s.fps = 1e9;
  EXPECT_HAS(error_of([&] { crowd::validate(s); }), "fps must be at most 1000");
}

TEST(SceneLimits, DeepNestingIsRefused) {
  EXPECT_HAS(error_of([&] { crowd::scene_from_json(kDeep, "deep.json"); }), "deep.json:1");
}

TEST(EditOpLimits, DragStepsAreBoundedNamingTheLimit) {
  const std::string e =
      ops_error(R"({"op": "drag", "cage": 0, "steps": 1000000000, "handles": [{"vertex": 0, "to": [0, 0]}]})");
  EXPECT_HAS(e, "[0].steps: must be from 1 to 10000, got 1000000000");
  EXPECT_HAS(ops_error(R"({"op": "time_drag", "cage": 0, "steps": 20000, "handles": [{"vertex": 0, "by": 1}]})"),
             "steps: must be from 1 to 10000");
}

TEST(EditOpLimits, MarginMaxVerticesAndRadiusAreBounded) {
  EXPECT_HAS(ops_error(R"({"op": "make_cage", "lasso": [[0, 0], [1, 0], [1, 1]], "margin": 1e9})"),
             "margin: must be positive and at most 100");
  EXPECT_HAS(ops_error(R"({"op": "make_cage", "lasso": [[0, 0], [1, 0], [1, 1]], "max_vertices": 1000000000})"),
             "max_vertices: must be from 4 to 1000");
  EXPECT_HAS(ops_error(R"({"op": "resolve_collisions", "radius": 1e6})"), "radius: must be positive and at most 10 m");
  EXPECT_HAS(ops_error(R"({"op": "resolve_collisions", "radius": 1e300})"), "radius: must be positive");
  EXPECT_HAS(ops_error(R"({"op": "resolve_collisions", "radius": 0})"), "radius: must be positive");
  EXPECT_HAS(ops_error(R"({"op": "resolve_collisions", "radius": -0.5})"), "radius: must be positive");
  EXPECT_HAS(ops_error(R"({"op": "make_cage", "characters": [1], "frames": [0, 1000000000]})"), "frames[1]");
}

TEST(EditOpLimits, LassoOfTwoPointsIsRefused) {
  EXPECT_HAS(ops_error(R"({"op": "make_cage", "lasso": [[0, 0], [1, 0]]})"), "lasso: expected a lasso of at least 3");
  EXPECT_HAS(ops_error(R"({"op": "append", "cage": 0, "lasso": [[0, 0], [1, 0]]})"), "at least 3");
}

TEST(EditOpLimits, TimeDragByAnArraySaysSeconds) {
  EXPECT_HAS(ops_error(R"({"op": "time_drag", "cage": 0, "handles": [{"vertex": 0, "by": [1, 2]}]})"),
             "by: expected a number of seconds");
}

TEST(EditOpLimits, CageOrCharacterThatDoesNotExistIsAnErrorOfTheOp) {
  crowd::Scene s;
  for (int c = 0; c < 2; ++c) {
    crowd::Character ch;
    ch.id = c + 1;
    for (int k = 0; k < 10; ++k) ch.path.push_back({0.1 * k, 1.0 * c}), ch.time.push_back(k / 30.0);
    s.characters.push_back(ch);
  }
  crowd::EditSession session(s);
  const auto apply = [&](const std::string& op) {
    return error_of([&] { session.apply(crowd::parse_ops("[" + op + "]", "edit.json").at(0).op); });
  };
  EXPECT_HAS(apply(R"({"op": "drag", "cage": 3, "handles": [{"vertex": 0, "to": [0, 0]}]})"), "no cage 3");
  EXPECT_HAS(apply(R"({"op": "delete_cage", "cage": 0})"), "cage");
  EXPECT_HAS(apply(R"({"op": "make_cage", "characters": [99]})"), "no character with id 99");
  EXPECT_HAS(apply(R"({"op": "move_track", "character": 42, "row": 0})"), "42");
  EXPECT_EQ(session.scene(), s);  // a failed op leaves the scene as it was
}

TEST(EditOpLimits, DeepNestingIsRefused) {
  EXPECT_HAS(error_of([&] { crowd::parse_ops(kDeep, "deep.json"); }), "deep.json:1");
}

TEST(BvhLimits, HugeFrameValuesAreRefusedSayingWhich) {
  const std::string t = error_of([&] { motion::parse_bvh(bvh("1e308 0 0"), "big.bvh"); });
  EXPECT_HAS(t, "big.bvh:14");
  EXPECT_HAS(t, "a translation of joint 'hips'");
  EXPECT_HAS(t, "beyond ±1e7");
  const std::string r = error_of([&] { motion::parse_bvh(bvh("0 0 -2e7"), "big.bvh"); });
  EXPECT_HAS(r, "value 3 of frame 1 (a rotation of joint 'hips')");
  EXPECT_HAS(r, "degrees");
  EXPECT_EQ(error_of([&] { motion::parse_bvh(bvh("1e7 -1e7 360"), "ok.bvh"); }), "no error");
}

TEST(BvhLimits, ZeroNegativeAndAbsurdFrameTimesAreRefused) {
  for (const char* dt : {"0", "-0.03", "1e-300", "1e300"})
    EXPECT_HAS(error_of([&] { motion::parse_bvh(bvh("0 0 0", dt), "dt.bvh"); }), "frame time") << dt;
}

TEST(BvhLimits, HierarchyTenThousandDeepIsRefusedWithoutRecursion) {
  std::string text = "HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n CHANNELS 0\n";
  for (int k = 1; k < 10000; ++k) text += "JOINT j" + std::to_string(k) + "\n{\n OFFSET 0 1 0\n CHANNELS 0\n";
  for (int k = 0; k < 10000; ++k) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.04\n\n";
  EXPECT_HAS(error_of([&] { motion::parse_bvh(text, "deep.bvh"); }), "nested more than 256 deep");
}

TEST(LayoutLimits, DeepNestingIsRefused) {
  EXPECT_HAS(error_of([&] { perf::parse_layout_json(kDeep, "deep.json"); }), "deep.json:1");
}

TEST(SensorCsvLimits, HugePositionsTimesAndTimeStepsAreRefused) {
  const std::string header = "time,sensor,px,py,pz,qw,qx,qy,qz,valid\n";
  const auto csv_error = [&](const std::string& rows) {
    return error_of([&] { perf::parse_sensor_csv(header + rows, "s.csv"); });
  };
  EXPECT_HAS(csv_error("0,pelvis,1e308,0,0,1,0,0,0,1\n"), "s.csv:2: expected px within ±1e7 cm");
  EXPECT_HAS(csv_error("1e300,pelvis,0,0,0,1,0,0,0,1\n"), "expected a time within ±1e7 s");
  EXPECT_HAS(csv_error("0,pelvis,0,0,0,1,0,0,0,1\n1e-300,pelvis,0,0,0,1,0,0,0,1\n"), "less than a microsecond");
  EXPECT_EQ(csv_error("0,pelvis,nan,0,0,1,0,0,0,1\n0.04,pelvis,0,0,0,1,0,0,0,1\n"),
            "no error");  // NaN: an invalid sample
}

TEST(ImportLimits, ResampledPointsFramesAndRatesAreBounded) {
  using crowd::TrackPoint;
  crowd::ImportOptions o;
  o.fps = 1000;
  // Two observations 10^4 s apart at 1000 fps: 10^7 points.
  const std::vector<TrackPoint> long_track = {{1, 0, 0, 0}, {1, 250000, 1, 0}};
  EXPECT_HAS(error_of([&] { crowd::scene_from_tracks(long_track, 25, {}, o); }), "more than 5000000 path points");
  // Seen at frame 10^9 of a 25 fps video: scene frame 1.2e9.
  const std::vector<TrackPoint> late = {{1, 1000000000, 0, 0}, {1, 1000000010, 1, 0}};
  EXPECT_HAS(error_of([&] { crowd::scene_from_tracks(late, 25, {}, crowd::ImportOptions{}); }), "beyond ±10000000");
  // A source rate far too high leaves every track shorter than a frame; the message names both rates.
  const std::vector<TrackPoint> brief = {{1, 0, 0, 0}, {1, 10, 1, 0}};
  const std::string e = error_of([&] { crowd::scene_from_tracks(brief, 10000, {}, crowd::ImportOptions{}); });
  EXPECT_HAS(e, "10000 per second");
  EXPECT_HAS(e, "--source-fps");
  EXPECT_HAS(error_of([&] { crowd::scene_from_tracks(brief, 1e6, {}, crowd::ImportOptions{}); }), "--source-fps");
  crowd::ImportOptions fast;
  fast.fps = 1e5;
  EXPECT_HAS(error_of([&] { crowd::scene_from_tracks(brief, 25, {}, fast); }), "at most 1000");
}
