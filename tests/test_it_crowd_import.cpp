// troupe crowd import on the real ETH/UCY trajectories: counts, the scene
// loads back and validates, the walking-together interactions hold, the
// same observations written as frame id x y text and as CSV (with frame
// numbers, with seconds) give the same scene, and CSV input and bad files
// through the command line.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "crowd/obsmat.h"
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
  EXPECT_NE(r.output.find("junk.txt:1: no known trajectory format fits: expected ETH/UCY obsmat (8 numbers"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("got 'hello world' (2 fields)"), std::string::npos) << r.output;
  r = run_troupe("crowd import '" + dir.file("missing.txt") + "' --out '" + dir.file("m.json") + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("missing.txt"), std::string::npos) << r.output;
}

namespace {

// "%.17g": the shortest text that reads back as the same double is at most this long.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The characters of two scenes, in order: same ids, start frames and path
// lengths, and the largest difference of their path points (m) and times (s).
double largest_difference(const troupe::crowd::Scene& a, const troupe::crowd::Scene& b) {
  EXPECT_EQ(a.characters.size(), b.characters.size());
  double worst = 0;
  for (std::size_t c = 0; c < std::min(a.characters.size(), b.characters.size()); ++c) {
    const auto &ca = a.characters[c], &cb = b.characters[c];
    EXPECT_EQ(ca.id, cb.id);
    EXPECT_EQ(ca.start_frame, cb.start_frame) << ca.id;
    EXPECT_EQ(ca.path.size(), cb.path.size()) << ca.id;
    if (ca.path.size() != cb.path.size()) return 1e9;
    for (std::size_t i = 0; i < ca.path.size(); ++i)
      worst = std::max({worst, std::abs(ca.path[i].x - cb.path[i].x), std::abs(ca.path[i].y - cb.path[i].y),
                        std::abs(ca.time[i] - cb.time[i])});
  }
  return worst;
}

}  // namespace

// seq_eth's observations (frames every 6 of a 15 fps video) written as the
// other formats in the layouts of the sets that use them: Social-GAN's
// tab-separated frame id x y text with float frames, OpenTraj's CSV with a
// header and a timestamp column in seconds, a CSV of frame numbers; each
// imported through the command line gives the obsmat's scene.
TEST(CrowdImportCli, EthWrittenInEveryFormatGivesTheObsmatScene) {
  TROUPE_REQUIRE_DATA();
  const std::string obsmat = troupe::test::data_dir() + "/crowd/eth/seq_eth/obsmat.txt";
  const auto observations = troupe::crowd::read_obsmat_file(obsmat);
  ASSERT_EQ(observations.size(), 8908u);
  troupe::test::ScratchDir dir("crowd-import-formats");
  {
    std::ofstream text(dir.file("seq_eth.txt")), seconds(dir.file("seq_eth_seconds.csv")),
        frames(dir.file("seq_eth_frames.csv"));
    seconds << "frame_id,agent_id,pos_x,pos_y,label,timestamp\n";
    frames << "Agent_ID,Frame,Pos_Y,Pos_X\n";
    for (const auto& o : observations) {
      text << o.frame << ".0\t" << o.id << ".0\t" << exact(o.x) << "\t" << exact(o.y) << "\n";
      seconds << o.frame << "," << o.id << "," << exact(o.x) << "," << exact(o.y) << ",pedestrian,"
              << exact(static_cast<double>(o.frame) / 15.0) << "\n";
      frames << o.id << "," << o.frame << "," << exact(o.y) << "," << exact(o.x) << "\n";
    }
  }
  auto import = [&](const std::string& file, const std::string& flags, nlohmann::json& summary) {
    const std::string out = dir.file(std::filesystem::path(file).filename().string() + ".json");
    const auto r =
        run_troupe("crowd import --no-groups --no-clips --json " + flags + " '" + file + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    summary = parse_json(r.output);
    return troupe::crowd::load_scene(out);
  };
  nlohmann::json j;
  const auto reference = import(obsmat, "", j);
  ASSERT_EQ(reference.characters.size(), 360u);
  EXPECT_DOUBLE_EQ(j.at("source_fps").get<double>(), 15.0);

  const auto text = import(dir.file("seq_eth.txt"), "", j);
  EXPECT_EQ(j.at("format").get<std::string>(), "frame-id-x-y");
  EXPECT_DOUBLE_EQ(j.at("source_fps").get<double>(), 15.0);  // the 6-frame step taken as 0.4 s, as for obsmat
  EXPECT_EQ(j.at("source_rate").get<std::string>(), "frame step 6 = 0.4 s");
  EXPECT_EQ(j.at("observations").get<int>(), 8908);
  EXPECT_EQ(largest_difference(reference, text), 0.0);

  const auto seconds = import(dir.file("seq_eth_seconds.csv"), "", j);
  EXPECT_EQ(j.at("format").get<std::string>(), "csv");
  EXPECT_EQ(j.at("columns").get<std::string>(), "agent_id,timestamp,pos_x,pos_y");
  EXPECT_TRUE(j.at("times_in_seconds").get<bool>());
  EXPECT_EQ(largest_difference(reference, seconds), 0.0);

  const auto frames = import(dir.file("seq_eth_frames.csv"), "--source-fps 15", j);
  EXPECT_EQ(j.at("columns").get<std::string>(), "Agent_ID,Frame,Pos_X,Pos_Y");
  EXPECT_EQ(j.at("source_rate").get<std::string>(), "--source-fps");
  EXPECT_EQ(largest_difference(reference, frames), 0.0);
  // Without --source-fps a CSV's frame numbers are at --fps: 30 per second, every track half as long.
  const auto fast = import(dir.file("seq_eth_frames.csv"), "", j);
  EXPECT_EQ(j.at("source_rate").get<std::string>(), "--fps");
  EXPECT_LT(fast.path_points(), reference.path_points() * 6 / 10);
}
