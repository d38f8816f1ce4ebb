// The troupe perf commands end to end: build-db, reconstruct (synthesised
// and recorded sensors), eval --json with the documented keys, and errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "test_support.h"

using troupe::test::parse_json;

using troupe::test::run_troupe;

namespace {

std::string clip(const std::string& name) { return troupe::test::data_dir() + "/mocap/bandai1/" + name; }

}  // namespace

TEST(PerfCli, BuildReconstructEvaluate) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-cli");
  const std::string db = dir.file("small.db");
  auto r = run_troupe("perf build-db --json --knn scan --out '" + db + "' --files '" +
                      clip("dataset-1_walk_normal_001.bvh") + "' '" + clip("dataset-1_run_normal_001.bvh") + "' '" +
                      clip("dataset-1_bye_normal_001.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = parse_json(r.output);
  EXPECT_EQ(j.at("clips").get<int>(), 3);
  EXPECT_EQ(j.at("query_dim").get<int>(), 35);  // 5 sensors × (position 3 + orientation 4)

  // From a clip: writes the BVH and the synthesised sensors, prints errors.
  const std::string out = dir.file("walk.bvh");
  r = run_troupe("perf reconstruct --json --db '" + db + "' --from-bvh '" + clip("dataset-1_walk_happy_001.bvh") +
                 "' --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = parse_json(r.output);
  const auto& m = j.at("metrics");
  for (const char* key : {"mjae_deg", "mpjpe_cm", "mpjve_cm_s", "jitter", "ee_cm", "ms_median", "ms_p99"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_GT(m.at("mjae_deg").get<double>(), 0);
  EXPECT_LT(m.at("mjae_deg").get<double>(), 30);
  const auto back = troupe::motion::read_bvh_file(out);
  EXPECT_EQ(back.frame_count(), j.at("frames").get<int>());
  EXPECT_EQ(back.joint_count(), 22);

  // From the recorded (here: synthesised) CSV, with another method.
  const std::string sensors = dir.file("walk.sensors.csv");
  ASSERT_TRUE(std::filesystem::exists(sensors));
  r = run_troupe("perf reconstruct --db '" + db + "' --sensors '" + sensors + "' --method knn_blend --out '" +
                 dir.file("walk2.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(knn_blend)"), std::string::npos) << r.output;

  // A live session from the CSV: as fast as possible, then paced at 8× the
  // capture rate (the wall time follows the stream's timestamps).
  r = run_troupe("perf run --json --db '" + db + "' --sensors '" + sensors + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = parse_json(r.output);
  const int frames = j.at("frames").get<int>();
  EXPECT_EQ(frames, back.frame_count());
  EXPECT_NEAR(j.at("capture_fps").get<double>(), 30.0, 0.1);
  EXPECT_FALSE(j.at("realtime").get<bool>());
  EXPECT_GT(j.at("fps").get<double>(), 30.0);
  EXPECT_LE(j.at("pipeline_ms_median").get<double>(), j.at("pipeline_ms_p99").get<double>());
  EXPECT_EQ(j.at("held_frames").get<int>(), 0);
  r = run_troupe("perf run --json --realtime --speed 8 --db '" + db + "' --sensors '" + sensors + "' --out '" +
                 dir.file("live.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = parse_json(r.output);
  EXPECT_TRUE(j.at("realtime").get<bool>());
  const double paced_s = (frames - 1) / (30.0 * 8);
  EXPECT_GE(j.at("wall_s").get<double>(), 0.95 * paced_s);
  EXPECT_LE(j.at("fps").get<double>(), 1.05 * 30.0 * 8);
  EXPECT_EQ(troupe::motion::read_bvh_file(dir.file("live.bvh")).frame_count(), frames);
  r = run_troupe("perf run --realtime --speed 0 --db '" + db + "' --sensors '" + sensors + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--speed must be a positive number"), std::string::npos) << r.output;

  // Every method on the held-out split, with the documented JSON.
  const std::string report = dir.file("report");
  r = run_troupe("perf eval --json --db '" + db + "' --report '" + report + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  j = parse_json(r.output);
  EXPECT_EQ(j.at("db_frames").get<long long>(), 195 + 24 + 111);
  EXPECT_GT(j.at("test_frames").get<long long>(), 5000);
  for (const char* method : {"ik", "knn_blend", "local_pca", "local_linear", "global_linear", "kcca"}) {
    ASSERT_TRUE(j.at("methods").contains(method)) << method;
    for (const char* key : {"mjae_deg", "mpjpe_cm", "mpjve_cm_s", "jitter", "ee_cm", "ms_median", "ms_p99"})
      EXPECT_TRUE(j.at("methods").at(method).contains(key)) << method << " " << key;
  }
  // The report folder: markdown with the table, CSVs, charts and pose pictures.
  std::ifstream md(report + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| kcca |"), std::string::npos) << text.substr(0, 500);
  EXPECT_NE(text.find("![error per method](methods.png)"), std::string::npos);
  std::ifstream csv(report + "/methods.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("method,mjae_deg,mpjpe_cm,", 0), 0u) << line;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 7);  // six methods and the ground truth
  int pngs = 0, poses = 0;
  for (const auto& e : std::filesystem::directory_iterator(report)) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    if (e.path().filename().string().rfind("poses_", 0) == 0) ++poses;
    std::ifstream png(e.path(), std::ios::binary);
    char sig[8] = {};
    png.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << e.path();
    EXPECT_GT(std::filesystem::file_size(e.path()), 2000u) << e.path();
  }
  EXPECT_EQ(poses, 4);
  EXPECT_EQ(pngs, 2 + 4 + 4);  // methods, clips; per-frame error and poses of 4 sampled clips
}

TEST(PerfCli, TheMountingHoldCalibratesFromBothPoses) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-cli-mounting");
  const std::string db = dir.file("small.db");
  auto r =
      run_troupe("perf build-db --knn scan --out '" + db + "' --files '" + clip("dataset-1_walk_normal_001.bvh") +
                 "' '" + clip("dataset-1_run_normal_001.bvh") + "' '" + clip("dataset-1_bye_normal_001.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // A synthetic performer who holds the T-pose, then the mounting pose, a
  // second each, with quiet trackers strapped 3 cm off: the errors against
  // the clip, with and without the second hold.
  const std::string common = " --db '" + db + "' --from-bvh '" + clip("dataset-1_walk_happy_001.bvh") +
                             "' --noise lighthouse --mount-cm 3 --json --out '";
  r = run_troupe("perf reconstruct" + common + dir.file("t.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double ee_t_pose = parse_json(r.output).at("metrics").at("ee_cm").get<double>();
  r = run_troupe("perf reconstruct --mounting-hold" + common + dir.file("tm.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = parse_json(r.output);
  const double ee_mounting = j.at("metrics").at("ee_cm").get<double>();
  EXPECT_LT(ee_mounting, ee_t_pose) << "end effectors: T-pose " << ee_t_pose << " cm, with the mounting pose "
                                    << ee_mounting << " cm";
  const int frames = j.at("frames").get<int>();
  // Its sensor file replays with --mounting-seconds 1 (the 30 frames at 30 fps).
  const std::string sensors = dir.file("tm.sensors.csv");
  r = run_troupe("perf run --json --mounting-seconds 1 --db '" + db + "' --sensors '" + sensors + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(parse_json(r.output).at("frames").get<int>(), frames);
  r = run_troupe("perf reconstruct --mounting-seconds 1 --db '" + db + "' --sensors '" + sensors + "' --out '" +
                 dir.file("tm2.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(troupe::motion::read_bvh_file(dir.file("tm2.bvh")).frame_count(), frames);
  // A file without the mounting hold: the walk is not the mounting pose.
  r = run_troupe("perf run --mounting-seconds 1 --db '" + db + "' --sensors '" + dir.file("t.sensors.csv") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("was the mounting pose held?"), std::string::npos) << r.output;
}

TEST(PerfCli, ClearErrors) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-cli-errors");
  std::ofstream(dir.file("junk.db")) << "not a database";
  auto r = run_troupe("perf reconstruct --db '" + dir.file("junk.db") + "' --from-bvh '" +
                      clip("dataset-1_walk_happy_001.bvh") + "' --out '" + dir.file("x.bvh") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("not a troupe motion database"), std::string::npos) << r.output;
  r = run_troupe("perf reconstruct --db '" + dir.file("junk.db") + "' --out '" + dir.file("x.bvh") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("exactly one of --sensors"), std::string::npos) << r.output;
  r = run_troupe("perf build-db --weights p=0.6,z=1 --out '" + dir.file("w.db") + "' --files '" +
                 clip("dataset-1_walk_normal_001.bvh") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("feature weights"), std::string::npos) << r.output;
  for (const std::string sub : {"build-db", "reconstruct", "eval", "bench"}) {
    r = run_troupe("perf " + sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.output.find("Example"), std::string::npos) << sub;
  }
}

TEST(PerfCli, UnitsAreFoundOrGivenAndNoisePresetsNamed) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-cli-units");
  // A clip in metres: build-db finds metres; --units-per-metre overrides.
  auto r = run_troupe("convert '" + clip("dataset-1_walk_normal_001.bvh") + "' '" + dir.file("m.bvh") +
                      "' --scale 0.01 --verify");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("lengths ×0.01"), std::string::npos) << r.output;
  r = run_troupe("perf build-db --files '" + dir.file("m.bvh") + "' --out '" + dir.file("m.db") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["units_per_metre"], 1.0);
  r = run_troupe("perf build-db --files '" + dir.file("m.bvh") + "' --out '" + dir.file("m2.db") +
                 "' --units-per-metre 2.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("units: 2.5 to a metre\n"), std::string::npos) << r.output;
  r = run_troupe("perf build-db --files '" + dir.file("m.bvh") + "' --out '" + dir.file("m4.db") + "' --units in");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("units: 39.37 to a metre\n"), std::string::npos) << r.output;
  r = run_troupe("perf build-db --files '" + dir.file("m.bvh") + "' --out '" + dir.file("m3.db") +
                 "' --units-per-metre 0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--units-per-metre: expected units per metre above 0"), std::string::npos) << r.output;
  r = run_troupe("perf eval --db '" + dir.file("m.db") + "' --noise loud");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown tracker noise 'loud' (expected optical, lighthouse, noisy or imu)"),
            std::string::npos)
      << r.output;
}

TEST(PerfCli, BenchLiveRunsTheLoopOnLoopback) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-cli-bench-live");
  auto r = run_troupe("perf build-db --files '" + clip("dataset-1_walk_normal_001.bvh") + "' '" +
                      clip("dataset-1_bow_normal_001.bvh") + "' --out '" + dir.file("s.db") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_troupe("perf bench --live --db '" + dir.file("s.db") + "' --rates 60 --seconds 1.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["runs"].size(), 1u);
  const auto& run = j["runs"][0];
  EXPECT_EQ(run["rate_hz"], 60);
  EXPECT_EQ(run["sent"], 90);
  EXPECT_EQ(run["lost"].get<long>(), run["sent"].get<long>() - run["received"].get<long>());
  // The session calibrates on the first 0.75 s, then every bundle is a pose.
  EXPECT_GT(run["poses"].get<long>(), 30);
  EXPECT_GT(run["latency_ms_median"].get<double>(), 0);
  EXPECT_LE(run["latency_ms_median"].get<double>(), run["latency_ms_p99"].get<double>());
  r = run_troupe("perf bench --live");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("perf bench --live needs --db"), std::string::npos) << r.output;
}

TEST(PerfCli, BenchPrintsTheDocumentedJson) {
  TROUPE_REQUIRE_DATA();
  // Held out: the database without the split, performances of the split's
  // clips (few queries and clips: this checks the command, not the speed).
  const auto r = run_troupe("perf bench --json --held-out --queries 200 --clips 2");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  const auto j = parse_json(r.output);
  for (const char* key : {"db_frames", "fps", "ms_median", "ms_p99", "knn_speedup", "recall_at_8", "live_recall_at_8",
                          "build_s", "load_s", "model_fit_predict_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j.at("held_out").get<bool>());
  EXPECT_EQ(j.at("db_frames").get<long long>(), 131069);
  EXPECT_GT(j.at("fps").get<double>(), 0);
  EXPECT_LE(j.at("ms_median").get<double>(), j.at("ms_p99").get<double>());
  EXPECT_GT(j.at("knn_speedup").get<double>(), 1.0);
  for (const char* key : {"recall_at_8", "live_recall_at_8"}) {
    EXPECT_GT(j.at(key).get<double>(), 0.9) << key;
    EXPECT_LE(j.at(key).get<double>(), 1.0) << key;
  }
}
