// troupe crowd import on the real ETH/UCY trajectories: counts, the scene
// loads back and validates, the walking-together interactions hold, and
// CSV input and bad files through the command line.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "crowd/scene_json.h"
#include "test_support.h"

using troupe::test::parse_json;

using troupe::test::run_troupe;

namespace {

// Largest residual (m) of eq. 4.1 over the scene's spatial interactions.
double worst_spatial_residual(const troupe::crowd::Scene& s) {
  double worst = 0;
  for (const auto& it : s.spatial) {
    const auto &a = s.characters.at(static_cast<std::size_t>(it.a)),
               &b = s.characters.at(static_cast<std::size_t>(it.b));
    const auto pa = a.path.at(static_cast<std::size_t>(it.i)), pb = b.path.at(static_cast<std::size_t>(it.j));
    const auto tb = troupe::crowd::path_tangent(b, it.j);
    worst = std::max({worst, std::abs(pb.x + it.cx * tb.x - it.cy * tb.y - pa.x),
                      std::abs(pb.y + it.cx * tb.y + it.cy * tb.x - pa.y)});
  }
  return worst;
}

}  // namespace

TEST(CrowdImportCli, StudentsAndEthWithGroups) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("crowd-import");
  const std::string students = dir.file("students03.json");
  auto r = run_troupe("crowd import --json '" + troupe::test::data_dir() + "/crowd/ucy/students03/obsmat.txt' --out '" +
                      students + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = parse_json(r.output);
  EXPECT_EQ(j.at("format").get<std::string>(), "obsmat");
  EXPECT_EQ(j.at("pedestrians").get<int>(), 428);
  EXPECT_EQ(j.at("characters").get<int>(), 428);
  EXPECT_DOUBLE_EQ(j.at("source_fps").get<double>(), 25.0);  // frames every 10 of 25 fps video: 0.4 s
  EXPECT_EQ(j.at("groups").get<int>(), 104);
  EXPECT_GT(j.at("spatial_interactions").get<int>(), 1000);
  const auto scene = troupe::crowd::load_scene(students);
  EXPECT_EQ(static_cast<long long>(scene.characters.size()), 428);
  EXPECT_EQ(scene.path_points(), j.at("path_points").get<long long>());
  EXPECT_EQ(scene.spatial.size(), j.at("spatial_interactions").get<std::size_t>());
  EXPECT_LT(worst_spatial_residual(scene), 1e-6);  // walking-together constraints hold as imported

  const std::string eth = dir.file("eth.json");
  r = run_troupe("crowd import --json '" + troupe::test::data_dir() + "/crowd/eth/seq_eth/obsmat.txt' --groups '" +
                 troupe::test::data_dir() + "/crowd/eth/seq_eth/groups.txt' --out '" + eth + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = parse_json(r.output);
  EXPECT_DOUBLE_EQ(j.at("source_fps").get<double>(), 15.0);  // frames every 6: 0.4 s
  EXPECT_EQ(j.at("characters").get<int>(), 360);
  EXPECT_GT(j.at("spatial_interactions").get<int>(), 500);
  EXPECT_LT(worst_spatial_residual(troupe::crowd::load_scene(eth)), 1e-6);

  r = run_troupe("crowd import --no-groups --json '" + troupe::test::data_dir() +
                 "/crowd/eth/seq_eth/obsmat.txt' --out '" + eth + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(parse_json(r.output).at("spatial_interactions").get<int>(), 0);
}

TEST(CrowdImportCli, CsvAndBadFiles) {
  troupe::test::ScratchDir dir("crowd-import-csv");
  std::ofstream(dir.file("walk.csv")) << "id,frame,x,y\n1,0,0,0\n1,30,1.2,0\n1,60,2.4,0.1\n2,0,0,1\n2,60,2.4,1\n";
  auto r = run_troupe("crowd import --json '" + dir.file("walk.csv") + "' --out '" + dir.file("walk.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = parse_json(r.output);
  EXPECT_EQ(j.at("format").get<std::string>(), "csv");
  EXPECT_EQ(j.at("characters").get<int>(), 2);
  EXPECT_EQ(j.at("path_points").get<int>(), 2 * 61);
  std::ofstream(dir.file("bad.csv")) << "1,0,0,0\n1,1,x,0\n";
  r = run_troupe("crowd import '" + dir.file("bad.csv") + "' --out '" + dir.file("bad.json") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.csv:2: expected a finite number for x"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.json")));
  std::ofstream(dir.file("junk.txt")) << "hello world\n";
  r = run_troupe("crowd import '" + dir.file("junk.txt") + "' --out '" + dir.file("junk.json") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("junk.txt:1: expected an ETH/UCY obsmat line"), std::string::npos) << r.output;
  r = run_troupe("crowd import '" + dir.file("missing.txt") + "' --out '" + dir.file("m.json") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.txt"), std::string::npos) << r.output;
}
