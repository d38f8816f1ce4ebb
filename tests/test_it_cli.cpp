// The troupe command end to end on the shared data: info, convert and data
// check, their JSON output and their error messages.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "motion/fk.h"
#include "motion/mirror.h"
#include "test_support.h"

using troupe::test::parse_json;

using troupe::test::run_troupe;

namespace {

std::string walk() { return troupe::test::data_dir() + "/mocap/bandai1/dataset-1_walk_normal_001.bvh"; }

}  // namespace

TEST(Cli, InfoJsonHasTheDocumentedKeys) {
  TROUPE_REQUIRE_DATA();
  const auto r = run_troupe("info --json '" + walk() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = parse_json(r.output);
  EXPECT_EQ(j.at("joints").get<int>(), 22);
  EXPECT_EQ(j.at("frames").get<int>(), 195);
  EXPECT_NEAR(j.at("fps").get<double>(), 30, 1e-3);
  EXPECT_NEAR(j.at("duration_s").get<double>(), 194 / 30.0, 1e-3);
  EXPECT_GT(j.at("height").get<double>(), 100);
  EXPECT_TRUE(j.at("ground").contains("min_x"));
  EXPECT_EQ(j.at("joint_names").size(), 22u);
}

TEST(Cli, InfoTextSummary) {
  TROUPE_REQUIRE_DATA();
  const auto r = run_troupe("info '" + walk() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("22 (+5 end sites)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("195 at 30 fps"), std::string::npos) << r.output;
}

TEST(Cli, ConvertRoundTripAndMirrorResample) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("cli-convert");
  const std::string out = dir.file("walk.bvh");
  auto r = run_troupe("convert '" + walk() + "' '" + out + "' --verify");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("verify: read back 195 frames"), std::string::npos) << r.output;
  EXPECT_LE(
      troupe::motion::max_joint_distance(troupe::motion::read_bvh_file(walk()), troupe::motion::read_bvh_file(out)),
      1e-4);

  const std::string mirrored = dir.file("walk_m60.bvh");
  r = run_troupe("convert '" + walk() + "' '" + mirrored + "' --from 10 --to 40 --mirror --fps 60 --verify");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = troupe::motion::read_bvh_file(mirrored);
  EXPECT_EQ(m.frame_count(), 59);  // 30 frames = 29/30 s, at 60 fps → 59 frames
  EXPECT_NEAR(m.fps(), 60, 1e-6);
  // Frame 0 of the output is frame 10 of the input, mirrored: Hand_L where Hand_R was, reflected.
  const auto src = troupe::motion::read_bvh_file(walk());
  const auto gs = troupe::motion::forward_kinematics(src.skeleton, src.pose(10));
  const auto gm = troupe::motion::forward_kinematics(m.skeleton, m.pose(0));
  const auto hl = static_cast<std::size_t>(src.skeleton.find("Hand_L"));
  const auto hr = static_cast<std::size_t>(src.skeleton.find("Hand_R"));
  troupe::motion::Vec3 expect = gs[hr].translation;
  expect.x = -expect.x;  // the world mirror is x → −x
  EXPECT_NEAR(troupe::motion::distance(gm[hl].translation, expect), 0, 1e-3);
}

TEST(Cli, ConvertRejectsBadRange) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("cli-range");
  const auto r = run_troupe("convert '" + walk() + "' '" + dir.file("x.bvh") + "' --from 100 --to 50");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("troupe: error: slice"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.bvh")));
}

TEST(Cli, DataCheckReportsZeroFailuresOnSharedData) {
  TROUPE_REQUIRE_DATA();
  const auto r = run_troupe("data check --json --round-trip --data '" + troupe::test::data_dir() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  const auto j = parse_json(r.output);
  EXPECT_EQ(j.at("bvh_files").get<int>(), 1223);
  EXPECT_EQ(j.at("trajectory_files").get<int>(), 4);
  EXPECT_EQ(j.at("frames").get<long long>(), 138763);
  EXPECT_TRUE(j.at("failures").is_array());
  EXPECT_EQ(j.at("failures").size(), 0u);
  EXPECT_EQ(j.at("round_tripped").get<int>(), 1223);
  EXPECT_LE(j.at("max_round_trip_error").get<double>(), 1e-4);
}

TEST(Cli, DataCheckListsFailuresWithReasons) {
  troupe::test::ScratchDir dir("cli-datacheck");
  {
    std::ofstream(dir.file("good.bvh"))
        << "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 1 Yrotation\n"
           " End Site\n {\n  OFFSET 1 0 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n5\n";
    std::ofstream(dir.file("bad.bvh")) << "HIERARCHY\nROOT r\n{\n OFFSET 0 0\n";
    std::filesystem::create_directories(dir.path() / "crowd");
    std::ofstream(dir.file("crowd/obsmat.txt")) << "1 2 3 0 4 5 0 6\n1 2 3 0 4\n";
  }
  const auto r = run_troupe("data check --json --data '" + dir.path().string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto j = parse_json(r.output);
  EXPECT_EQ(j.at("bvh_files").get<int>(), 2);
  EXPECT_EQ(j.at("trajectory_files").get<int>(), 1);
  ASSERT_EQ(j.at("failures").size(), 2u);
  bool saw_bvh = false, saw_obsmat = false;
  for (const auto& f : j.at("failures")) {
    const std::string file = f.at("file"), reason = f.at("reason");
    if (file == "bad.bvh") {
      saw_bvh = true;
      EXPECT_NE(reason.find(":4: expected a number for OFFSET z"), std::string::npos) << reason;
    }
    if (file == "crowd/obsmat.txt") {
      saw_obsmat = true;
      EXPECT_NE(reason.find(":2: expected 8 values"), std::string::npos) << reason;
    }
  }
  EXPECT_TRUE(saw_bvh && saw_obsmat) << r.output;
}

TEST(Cli, DataCheckSaysWhatItLookedFor) {
  const auto r = run_troupe("data check --data /nonexistent/troupe");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--data does not exist"), std::string::npos) << r.output;
  const auto e =
      troupe::test::run_command("TROUPE_DATA=/nonexistent/env " + troupe::test::troupe_binary() + " data check");
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_NE(e.output.find("TROUPE_DATA"), std::string::npos) << e.output;
}

TEST(Cli, InfoOnMissingOrMalformedFileNamesTheFile) {
  troupe::test::ScratchDir dir("cli-info");
  auto r = run_troupe("info " + dir.file("nope.bvh"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nope.bvh: cannot open file"), std::string::npos) << r.output;
  std::ofstream(dir.file("junk.bvh")) << "\x01\x02garbage";
  r = run_troupe("info " + dir.file("junk.bvh"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("junk.bvh:1: expected 'HIERARCHY'"), std::string::npos) << r.output;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const std::string sub : {"info", "convert", "data check"}) {
    const auto r = run_troupe(sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Example"), std::string::npos) << sub << ": " << r.output;
  }
  const auto r = run_troupe("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("convert"), std::string::npos);
}

namespace {

// An out-of-range number option: status 1, the prefix, the option, the
// range and the value, and none of CLI11's 309-digit limits.
void expect_range_error(const std::string& args, const std::string& option, const std::string& value) {
  const auto r = run_troupe(args);
  EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
  EXPECT_NE(r.output.find("troupe: error: " + option + ": expected "), std::string::npos) << args << "\n" << r.output;
  EXPECT_NE(r.output.find("got " + value), std::string::npos) << args << "\n" << r.output;
  EXPECT_EQ(r.output.find("179769"), std::string::npos) << args << "\n" << r.output;
  EXPECT_LT(r.output.size(), 400u) << r.output;
}

}  // namespace

TEST(Cli, NumberOptionsOutOfRangeAreErrorsWithTheRange) {
  expect_range_error("convert in.bvh out.bvh --fps nan", "--fps", "nan");
  expect_range_error("convert in.bvh out.bvh --fps 0", "--fps", "0");
  expect_range_error("convert in.bvh out.bvh --fps 1e300", "--fps", "1e300");
  expect_range_error("perf reconstruct --db x.db --out y.bvh --calibration-seconds -1", "--calibration-seconds", "-1");
  expect_range_error("perf reconstruct --db x.db --out y.bvh --bases 1000000000", "--bases", "1000000000");
  expect_range_error("perf reconstruct --db x.db --out y.bvh --latency-frames 1000000000", "--latency-frames",
                     "1000000000");
  expect_range_error("perf eval --db x.db --noise-cm -1", "--noise-cm", "-1");
  expect_range_error("perf eval --db x.db --drift-cm-s 1e300", "--drift-cm-s", "1e300");
  expect_range_error("perf eval --db x.db --alpha 2", "--alpha", "2");
  expect_range_error("perf eval --db x.db --beta nan", "--beta", "nan");
  expect_range_error("perf run --db x.db --sensors s.csv --out y.bvh --smooth-cutoff 0", "--smooth-cutoff", "0");
  expect_range_error("perf run --db x.db --sensors s.csv --out y.bvh --smooth-stages 3", "--smooth-stages", "3");
  expect_range_error("perf reconstruct --db x.db --out y.bvh --sigma-scale -0.5", "--sigma-scale", "-0.5");
  expect_range_error("crowd render s.json --out s.png --radius 1e300", "--radius", "1e300");
  expect_range_error("crowd import t.csv --out s.json --fps 1e5", "--fps", "1e5");
  expect_range_error("crowd import t.csv --out s.json --source-fps 1e9", "--source-fps", "1e9");
  const auto r = run_troupe("convert in.bvh");  // a missing argument is an error like the others
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("troupe: error: "), std::string::npos) << r.output;
}

TEST(Cli, BvhValuesThatOverflowPositionsAreRefused) {
  troupe::test::ScratchDir dir("cli-bvh-huge");
  std::ofstream(dir.file("huge.bvh")) << "HIERARCHY\nROOT hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition "
                                         "Zposition\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 2\n"
                                         "Frame Time: 0.0333333\n0 0 0\n1e308 0 0\n";
  const auto r = run_troupe("info " + dir.file("huge.bvh"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("troupe: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("huge.bvh:15: value 1 of frame 2 (a translation of joint 'hips')"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("inf"), std::string::npos) << r.output;
}

TEST(Cli, SceneStartFramesFarOutAreRefusedInsteadOfRunningForMinutes) {
  troupe::test::ScratchDir dir("cli-scene-far");
  std::ofstream(dir.file("ops.json")) << R"([{"op": "resolve_collisions", "radius": 0.5}])";
  for (const char* f : {"-2147483648", "1000000000"}) {
    std::ofstream(dir.file("far.json")) << R"({"format": "troupe-scene", "version": 1, "fps": 30, "characters": [
  {"id": 1, "start_frame": 0, "path": [[0, 0], [1, 0]], "time": [0, 0.1]},
  {"id": 2, "start_frame": )" << f << R"(, "path": [[0, 0], [1, 0]], "time": [0, 0.1]}]})";
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_troupe("crowd edit " + dir.file("far.json") + " --ops " + dir.file("ops.json") + " --out " +
                              dir.file("out.json"));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("far.json:3: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("start_frame"), std::string::npos) << r.output;
  }
  std::ofstream(dir.file("near.json")) << R"({"format": "troupe-scene", "version": 1, "fps": 30, "characters": [
  {"id": 1, "start_frame": 0, "path": [[0, 0], [1, 0]], "time": [0, 0.1]}]})";
  std::ofstream(dir.file("steps.json"))
      << R"([{"op": "make_cage", "characters": [1]}, {"op": "drag", "cage": 0, "steps": 1000000000, "handles": [{"vertex": 0, "by": [1, 0]}]}])";
  const auto r = run_troupe("crowd edit " + dir.file("near.json") + " --ops " + dir.file("steps.json") + " --out " +
                            dir.file("out.json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("steps: must be from 1 to 10000"), std::string::npos) << r.output;
}

TEST(Cli, CrowdBenchPrintsThePerMoveAndPerDragFigures) {
  const auto r = run_troupe("crowd bench --json --repeats 1 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  const auto j = parse_json(r.output);
  ASSERT_EQ(j.at("rows").size(), 4u);
  for (const auto& row : j.at("rows")) {
    for (const char* key : {"solve_ms", "multiply_ms", "snapback_ms", "laplacian_ms", "precompute_ms", "bind_ms",
                            "laplacian_setup_ms", "speedup_vs_laplacian", "speedup_vs_laplacian_full"})
      EXPECT_GE(row.at(key).get<double>(), 0) << key;
    const double update = row.at("solve_ms").get<double>() + row.at("multiply_ms").get<double>();
    EXPECT_NEAR(row.at("speedup_vs_laplacian").get<double>(), row.at("laplacian_ms").get<double>() / update, 1e-9);
    ASSERT_EQ(row.at("drags").size(), 3u);
    int k = 0;
    for (const int n : {1, 10, 100}) {
      const auto& d = row.at("drags").at(k++);
      EXPECT_EQ(d.at("moves").get<int>(), n);
      EXPECT_NEAR(d.at("cage_ms").get<double>(),
                  row.at("bind_ms").get<double>() + row.at("precompute_ms").get<double>() + n * update, 1e-6);
      EXPECT_NEAR(d.at("laplacian_ms").get<double>(),
                  row.at("laplacian_setup_ms").get<double>() + n * row.at("laplacian_ms").get<double>(), 1e-6);
      EXPECT_NEAR(d.at("speedup").get<double>(), d.at("laplacian_ms").get<double>() / d.at("cage_ms").get<double>(),
                  1e-9);
    }
  }
}
