// The sensors experiment (thesis fig. 3.6) with quick = true on the real
// data, run through the library: one CSV row per subset with finite numbers,
// the chart, the finding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/perf_cli.h"
#include "perf/evaluation.h"
#include "perf/experiments/driver.h"
#include "perf/experiments/experiments.h"
#include "perf_viz/experiment_charts.h"
#include "test_support.h"

using namespace troupe;

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (const char c : s) {
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

}  // namespace

TEST(SensorsExperiment, QuickRunWritesOneRowPerSubsetAChartAndAFinding) {
  TROUPE_REQUIRE_DATA();
  test::ScratchDir dir("sensors-experiment");
  perf::experiments::Context ctx;
  ctx.data = test::data_dir();
  const auto project = std::filesystem::path(test::corpus_dir()).parent_path().parent_path();
  ctx.test_clips = perf::read_split_file((project / "splits" / "perf-default.txt").string(), ctx.data);
  ctx.db_files = perf::database_files(ctx.data, ctx.test_clips);
  ctx.out_dir = (dir.path() / "out").string();
  ctx.quick = true;
  ctx.performer = app::default_performer();
  const perf::experiments::Outcome r = perf::experiments::run_experiment(perf::experiments::sensors_spec(), ctx);
  perf::experiments::write_tables_and_finding(r, ctx.out_dir);
  perf_viz::write_experiment_charts(r, ctx.out_dir);

  for (const std::string f : {"sensors.csv", "sensors.png", "finding.md"}) {
    EXPECT_NE(std::find(r.files.begin(), r.files.end(), f), r.files.end()) << f;
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / f)) << f;
  }

  // The CSV: the header, one row per subset (4 with quick), finite numbers.
  const std::string csv = read(ctx.out_dir + "/sensors.csv");
  std::vector<std::string> rows;
  for (const auto& l : split(csv, '\n'))
    if (!l.empty()) rows.push_back(l);
  ASSERT_EQ(rows.size(), 1u + 4u) << csv;
  EXPECT_EQ(rows[0], "sensors,count,mjae_deg,mpjpe_cm,ee_cm,jitter");
  std::vector<std::string> labels;
  double five = 0, right_hand = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto f = split(rows[i], ',');
    ASSERT_EQ(f.size(), 6u) << rows[i];
    labels.push_back(f[0]);
    EXPECT_EQ(std::stoi(f[1]), static_cast<int>(split(f[0], '+').size())) << rows[i];
    for (std::size_t c = 2; c < 6; ++c) {
      std::size_t used = 0;
      const double v = std::stod(f[c], &used);
      EXPECT_EQ(used, f[c].size()) << rows[i];
      EXPECT_TRUE(std::isfinite(v) && v > 0) << rows[i];
    }
    EXPECT_LT(std::stod(f[2]), 60) << rows[i];
    if (f[0] == "PEL+LH+RH+LA+RA") five = std::stod(f[2]);
    if (f[0] == "RH") right_hand = std::stod(f[2]);
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"PEL", "RH", "LH+RH", "PEL+LH+RH+LA+RA"}));
  EXPECT_LT(five, right_hand) << "five sensors against the right hand alone";

  // The chart is a PNG.
  const std::string png = read(ctx.out_dir + "/sensors.png");
  ASSERT_GT(png.size(), 100u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  // The finding: non-empty, with the numbers, and in finding.md.
  EXPECT_GT(r.finding.size(), 200u);
  EXPECT_NE(r.finding.find("PEL+LH+RH+LA+RA"), std::string::npos) << r.finding;
  EXPECT_NE(r.finding.find("--quick"), std::string::npos) << r.finding;
  EXPECT_NE(read(ctx.out_dir + "/finding.md").find(r.finding), std::string::npos);
}

TEST(SensorsExperiment, RefusesAnEmptyContext) {
  perf::experiments::Context ctx;
  EXPECT_THROW(perf::experiments::run_experiment(perf::experiments::sensors_spec(), ctx), std::exception);
}
