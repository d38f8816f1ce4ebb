// troupe perf experiment NAME end to end, each experiment with --quick (3
// test clips × 150 frames, a small database): the CSV's header and finite
// numbers, the PNG charts, finding.md, the --json keys, and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

using troupe::test::parse_json;

using troupe::test::run_troupe;

namespace {

const char* const kMetricHeader =
    "label,mjae_deg,mpjpe_cm,mpjve_cm_s,jitter,jitter_truth,jitter_ratio,ee_cm,ms_median,ms_p99,held_frames,frames";
constexpr int kMetricColumns = 12;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The fields of one CSV line ("..." quoted fields with "" for a quote).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l))
    if (!l.empty()) out.push_back(l);
  return out;
}

// A PNG: the signature, an IHDR chunk first with a non-zero size, IEND last.
void expect_png(const std::string& path) {
  const std::string b = read(path);
  ASSERT_GT(b.size(), 33u + 12u) << path;
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(b.substr(12, 4), "IHDR") << path;
  auto be32 = [&](std::size_t o) {
    return (static_cast<unsigned>(static_cast<unsigned char>(b[o])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(b[o + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(b[o + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(b[o + 3]));
  };
  EXPECT_GE(be32(16), 100u) << path;  // width
  EXPECT_GE(be32(20), 100u) << path;  // height
  EXPECT_EQ(b.substr(b.size() - 8, 4), "IEND") << path;
}

struct Expected {
  std::string name;
  std::vector<std::string> extra_columns;  // after the metric columns
  int min_rows;
  std::vector<std::string> labels;  // some rows that must be there
  std::vector<std::string> pngs;
};

std::string args(const std::string& name, const std::string& out) {
  return "perf experiment " + name + " --quick --data '" + troupe::test::data_dir() + "' --out '" + out + "'";
}

void check_experiment(const Expected& e) {
  troupe::test::ScratchDir dir("perf-experiment-" + e.name);
  const std::string out = (dir.path() / "out").string();
  auto r = run_troupe(args(e.name, out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 3000);
  const auto j = parse_json(r.output);

  // The CSV: header, rows with finite numbers.
  const std::string csv = read(out + "/" + e.name + ".csv");
  const auto rows = lines(csv);
  ASSERT_FALSE(rows.empty()) << e.name;
  std::string header = kMetricHeader;
  for (const auto& c : e.extra_columns) header += "," + c;
  EXPECT_EQ(rows[0], header) << e.name;
  EXPECT_GE(static_cast<int>(rows.size()) - 1, e.min_rows) << csv;
  for (const std::string bad : {"nan", "NaN", "inf"})
    EXPECT_EQ(csv.find(bad), std::string::npos) << bad << " in\n" << csv;
  std::vector<std::string> labels;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto f = fields(rows[i]);
    ASSERT_EQ(f.size(), fields(rows[0]).size()) << rows[i];
    labels.push_back(f[0]);
    for (int c = 1; c < kMetricColumns; ++c) {
      std::size_t used = 0;
      const double v = std::stod(f[static_cast<std::size_t>(c)], &used);
      EXPECT_EQ(used, f[static_cast<std::size_t>(c)].size()) << rows[i];
      EXPECT_TRUE(std::isfinite(v)) << rows[i];
      EXPECT_GE(v, 0) << rows[i];
    }
    EXPECT_GT(std::stod(f[1]), 0) << rows[i];  // joint angle error
    EXPECT_LT(std::stod(f[1]), 60) << rows[i];
    EXPECT_GT(std::stoi(f[11]), 0) << rows[i];  // frames
  }
  for (const auto& l : e.labels)
    EXPECT_NE(std::find(labels.begin(), labels.end(), l), labels.end()) << l << " in\n" << csv;

  // Charts and the finding.
  for (const auto& p : e.pngs) expect_png(out + "/" + p);
  const std::string finding = read(out + "/finding.md");
  EXPECT_GT(finding.size(), 100u) << e.name;

  // The JSON: the experiment, a row per CSV row with the metrics, the finding.
  EXPECT_EQ(j.at("experiment").get<std::string>(), e.name);
  ASSERT_TRUE(j.at("rows").is_array());
  ASSERT_EQ(j.at("rows").size(), rows.size() - 1);
  for (std::size_t i = 0; i < j.at("rows").size(); ++i) {
    const auto& row = j.at("rows")[i];
    EXPECT_EQ(row.at("label").get<std::string>(), labels[i]);
    for (const char* key : {"mjae_deg", "mpjpe_cm", "mpjve_cm_s", "jitter", "ee_cm", "ms_median", "ms_p99"})
      EXPECT_TRUE(row.at(key).is_number()) << key;
    for (const auto& c : e.extra_columns) EXPECT_TRUE(row.contains(c)) << c;
  }
  const std::string jf = j.at("finding").get<std::string>();
  EXPECT_FALSE(jf.empty());
  EXPECT_NE(finding.find(jf), std::string::npos);
  for (const auto& p : e.pngs) {
    const auto& files = j.at("files");
    EXPECT_NE(std::find(files.begin(), files.end(), p), files.end()) << p;
  }
}

}  // namespace

TEST(PerfExperiment, Features) {
  TROUPE_REQUIRE_DATA();
  check_experiment(
      {"features", {"weights", "db_frames", "db_clips", "build_s"}, 4, {"POS", "ANG", "POS+ANG"}, {"features.png"}});
}

TEST(PerfExperiment, Baselines) {
  TROUPE_REQUIRE_DATA();
  check_experiment({"baselines",
                    {"db_frames"},
                    6,
                    {"ik", "knn_blend", "local_pca", "local_linear", "global_linear", "kcca"},
                    {"baselines.png", "baselines_frames.png"}});
}

TEST(PerfExperiment, SparseDb) {
  TROUPE_REQUIRE_DATA();
  check_experiment({"sparse-db",
                    {"angle_below_pelvis_deg", "db_frames", "ik_applied"},
                    6,
                    {"kcca", "knn_blend", "local_pca", "ik"},
                    {"sparse-db.png", "sparse-db_poses.png"}});
}

TEST(PerfExperiment, Kernels) {
  TROUPE_REQUIRE_DATA();
  check_experiment(
      {"kernels", {"kernel", "sigma_scale", "poly_degree", "poly_c"}, 3, {"gaussian 1σ", "poly p=1"}, {"kernels.png"}});
}

TEST(PerfExperiment, Bases) {
  TROUPE_REQUIRE_DATA();
  check_experiment({"bases", {"bases"}, 3, {"l=1", "l=5", "l=10"}, {"bases.png"}});
}

TEST(PerfExperiment, DbSize) {
  TROUPE_REQUIRE_DATA();
  check_experiment(
      {"db-size",
       {"db_frames", "db_seconds", "db_clips", "build_s", "knn", "queries", "knn_k8_ms_median", "knn_k8_ms_mean",
        "knn_k16_ms_median", "knn_k16_ms_mean", "scan_k8_ms_median", "scan_k8_ms_mean", "recall_k8"},
       2,
       {},
       {"db-size.png", "db-size_accuracy.png"}});
}

// Without --json: the table, the finding and the files written, on stdout.
TEST(PerfExperiment, PrintsTableAndFinding) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("perf-experiment-text");
  const std::string out = (dir.path() / "bases").string();
  const auto r = run_troupe(args("bases", out) + " --max-frames 60");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mjae_deg"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("l=5"), std::string::npos) << r.output;
  const std::string finding = read(out + "/finding.md");
  ASSERT_FALSE(finding.empty());
  EXPECT_NE(r.output.find(finding.substr(0, 80)), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wrote bases.csv"), std::string::npos) << r.output;
  EXPECT_NE(finding.find("at most 60 per clip"), std::string::npos) << finding;
}

TEST(PerfExperiment, UnknownNameAndHelp) {
  troupe::test::ScratchDir dir("perf-experiment-errors");
  auto r = run_troupe("perf experiment nonsense --out '" + dir.file("x") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown experiment 'nonsense'"), std::string::npos) << r.output;
  const std::vector<std::string> names = {"sensors", "features", "baselines", "sparse-db",
                                          "kernels", "bases",    "db-size"};
  for (const auto& n : names) EXPECT_NE(r.output.find(n), std::string::npos) << n << " in " << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x"))) << "an unknown experiment must not create its output folder";

  r = run_troupe("perf experiment --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const auto& n : names) EXPECT_NE(r.output.find("\n  " + n + " "), std::string::npos) << n << " in " << r.output;
  EXPECT_NE(r.output.find("Example"), std::string::npos);

  r = run_troupe("perf experiment");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("name"), std::string::npos) << r.output;
}
