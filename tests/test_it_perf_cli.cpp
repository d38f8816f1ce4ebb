// The troupe perf commands end to end: build-db, reconstruct (synthesised
// and recorded sensors), eval --json with the documented keys, and errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "test_support.h"

using troupe::test::run_troupe;

namespace {

nlohmann::json parse_json(const std::string& s) {
  const auto start = s.find('{');
  EXPECT_NE(start, std::string::npos) << s;
  return nlohmann::json::parse(s.substr(start == std::string::npos ? 0 : start));
}

std::string clip(const std::string& name) { return troupe::test::data_dir() + "/mocap/bandai1/" + name; }

}  // namespace

TEST(PerfCli, BuildReconstructEvaluate) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-cli");
  const std::string db = dir.file("small.db");
  auto r = run_troupe("perf build-db --json --knn scan --out '" + db + "' --files '" + clip("dataset-1_walk_normal_001.bvh") +
                      "' '" + clip("dataset-1_run_normal_001.bvh") + "' '" + clip("dataset-1_bye_normal_001.bvh") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = parse_json(r.output);
  EXPECT_EQ(j.at("clips").get<int>(), 3);
  EXPECT_EQ(j.at("query_dim").get<int>(), 50);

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

  // Every method on the held-out split, with the documented JSON.
  r = run_troupe("perf eval --json --db '" + db + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  j = parse_json(r.output);
  EXPECT_EQ(j.at("db_frames").get<long long>(), 195 + 24 + 111);
  EXPECT_GT(j.at("test_frames").get<long long>(), 5000);
  for (const char* method : {"ik", "knn_blend", "local_pca", "local_linear", "global_linear", "kcca"}) {
    ASSERT_TRUE(j.at("methods").contains(method)) << method;
    for (const char* key : {"mjae_deg", "mpjpe_cm", "mpjve_cm_s", "jitter", "ee_cm", "ms_median", "ms_p99"})
      EXPECT_TRUE(j.at("methods").at(method).contains(key)) << method << " " << key;
  }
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
