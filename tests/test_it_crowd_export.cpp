// Full body and export on the real data: the locomotion library from the
// shared mocap, clips assigned by `troupe crowd import`, and `troupe crowd
// export` of a handful of zara01 characters to BVH + glTF + CSV, every
// output loaded back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "base/file_io.h"
#include "crowd/full_body.h"
#include "crowd/locomotion.h"
#include "crowd/scene_json.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "test_support.h"

using namespace troupe;
using troupe::test::parse_json;
using troupe::test::run_troupe;

namespace {

std::string zara01() { return troupe::test::data_dir() + "/crowd/ucy/zara01/obsmat.txt"; }

std::string q(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(LocomotionLibraryOnMocap, ClassicWalkRunDashAndSlowWalkWithLoopsAndSpeeds) {
  TROUPE_REQUIRE_DATA();
  crowd::LocomotionOptions classic;
  classic.library = crowd::LocomotionLibraryKind::classic;
  const crowd::LocomotionLibrary lib = crowd::load_locomotion_library(troupe::test::data_dir(), classic);
  EXPECT_EQ(lib.clips.size(), 6u);
  std::set<std::string> gaits;
  for (std::size_t i = 0; i < lib.clips.size(); ++i) {
    const auto& c = lib.clips[i];
    gaits.insert(c.gait);
    std::cout << "[ locomotion ] " << c.gait << " " << c.path << ": loop [" << c.loop_first << ", " << c.loop_last
              << ") " << c.loop_seconds() << " s, end poses " << c.loop_error_cm << " cm apart, " << c.speed
              << " m/s, facing offset " << c.facing_offset_deg << " deg\n";
    EXPECT_EQ(c.path.rfind("mocap/", 0), 0u) << c.path;
    EXPECT_TRUE(std::filesystem::is_regular_file(troupe::test::data_dir() + "/" + c.path)) << c.path;
    EXPECT_GE(c.loop_seconds(), 0.5) << c.path;
    EXPECT_LT(c.loop_error_cm, 20.0) << c.path;
    EXPECT_LT(std::fabs(c.facing_offset_deg), 15.0) << c.path;  // all of them walk or run forward
    if (i > 0) {
      EXPECT_LE(lib.clips[i - 1].speed, c.speed);
    }
    if (c.gait == "walk") {
      EXPECT_GT(c.speed, 1.0);
      EXPECT_LT(c.speed, 1.6);
      EXPECT_GT(c.loop_seconds(), 0.9);  // two steps, not one
      EXPECT_LT(c.loop_error_cm, 3.0);
    }
    if (c.gait == "slow-walk") {
      EXPECT_LT(c.speed, 1.0);
    }
    if (c.gait == "dash") {
      EXPECT_GT(c.speed, 3.5);
    }
  }
  EXPECT_EQ(gaits, (std::set<std::string>{"slow-walk", "walk", "run", "dash"}));
  EXPECT_EQ(lib.closest(1.2).gait, "walk");
  EXPECT_EQ(lib.closest(0.1).gait, "slow-walk");
  EXPECT_EQ(lib.closest(9.0).gait, "dash");
}

TEST(CrowdExportCli, ZaraCharactersToBvhGltfAndCsv) {
  TROUPE_REQUIRE_DATA();
  troupe::test::ScratchDir dir("crowd-export");
  const std::string scene_path = dir.file("zara01.json");
  auto r = run_troupe("crowd import --json " + q(zara01()) + " --out " + q(scene_path));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto imported = parse_json(r.output);
  EXPECT_EQ(imported.at("clips_assigned").get<int>(), 148);
  EXPECT_EQ(imported.at("clips").at("assigned").get<int>(), 148);
  EXPECT_GE(imported.at("clips").at("distinct").get<int>(), 20);  // varied, not one clip per gait
  const crowd::Scene scene = crowd::load_scene(scene_path);
  const crowd::LocomotionLibrary lib = crowd::load_locomotion_library(troupe::test::data_dir());
  for (const auto& c : scene.characters) {
    const crowd::LocomotionClip* l = lib.find(c.clip);
    ASSERT_NE(l, nullptr) << "id " << c.id << " clip '" << c.clip << "'";
    EXPECT_EQ(c.heading_offset_deg, l->facing_offset_deg);
  }
  // The old assignment, on request: the four-gait library, nearest speed.
  r = run_troupe("crowd import --library classic --match nearest --json " + q(zara01()) + " --out " +
                 q(dir.file("classic.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  crowd::LocomotionOptions classic;
  classic.library = crowd::LocomotionLibraryKind::classic;
  const crowd::LocomotionLibrary four = crowd::load_locomotion_library(troupe::test::data_dir(), classic);
  for (const auto& c : crowd::load_scene(dir.file("classic.json")).characters)
    EXPECT_EQ(c.clip, four.closest(crowd::character_speed(c, scene.fps)).path) << "id " << c.id;
  r = run_troupe("crowd import --no-clips --json " + q(zara01()) + " --out " + q(dir.file("bare.json")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(parse_json(r.output).at("clips_assigned").get<int>(), 0);
  EXPECT_TRUE(crowd::load_scene(dir.file("bare.json")).characters[0].clip.empty());

  // A handful: the first four and the longest.
  std::vector<int> pick{0, 1, 2, 3};
  int longest = 0;
  for (int c = 0; c < static_cast<int>(scene.characters.size()); ++c)
    if (scene.characters[c].path.size() > scene.characters[longest].path.size()) longest = c;
  pick.push_back(longest);
  std::string ids;
  for (const int c : pick) ids += (ids.empty() ? "" : ",") + std::to_string(scene.characters[c].id);
  const std::string bvh = dir.file("bvh"), gltf = dir.file("zara.gltf"), csv = dir.file("zara.csv");
  r = run_troupe("crowd export " + q(scene_path) + " --characters " + ids + " --bvh " + q(bvh) + " --gltf " + q(gltf) +
                 " --csv " + q(csv) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = parse_json(r.output);
  std::cout << "[ export ] " << j.at("characters") << " characters, " << j.at("frames") << " frames, "
            << j.at("contacts") << " contacts, foot sliding " << j.at("foot_sliding_before_cm_s") << " -> "
            << j.at("foot_sliding_after_cm_s") << " cm/s\n";
  EXPECT_EQ(j.at("characters").get<int>(), 5);
  EXPECT_EQ(j.at("clips").at("with_clip").get<int>(), 5);
  EXPECT_FALSE(j.at("clips").contains("assigned"));  // every one had its clip: none chosen here
  EXPECT_GT(j.at("contacts").get<int>(), 50);
  EXPECT_LT(j.at("foot_sliding_after_cm_s").get<double>(), 0.25 * j.at("foot_sliding_before_cm_s").get<double>());
  EXPECT_EQ(j.at("files").size(), 5u + 2u);

  long points = 0;
  for (const int c : pick) {
    const crowd::Character& ch = scene.characters[c];
    points += static_cast<long>(ch.path.size());
    const motion::Clip back = motion::read_bvh_file(bvh + "/" + std::to_string(ch.id) + ".bvh");
    ASSERT_EQ(back.frame_count(), static_cast<int>(ch.path.size())) << ch.id;
    EXPECT_NEAR(back.frame_time, 1 / scene.fps, 1e-9);
    const int hips = back.skeleton.find("Hips");
    ASSERT_GE(hips, 0);
    const std::vector<motion::Vec3> p = motion::joint_positions(back);
    double worst = 0;
    for (int k = 0; k < back.frame_count(); ++k) {
      worst = std::max({worst, std::fabs(back.translation(k, 0).x - 100 * ch.path[k].x),
                        std::fabs(back.translation(k, 0).z - 100 * ch.path[k].y),
                        std::fabs(p[static_cast<std::size_t>(k) * back.joint_count() + hips].x - 100 * ch.path[k].x),
                        std::fabs(p[static_cast<std::size_t>(k) * back.joint_count() + hips].z - 100 * ch.path[k].y)});
    }
    EXPECT_LT(worst, 1e-3) << "id " << ch.id << ": root off the path by " << worst << " cm";
  }
  std::ifstream in(csv);
  std::string line;
  long rows = -1;  // the header
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, points);
  EXPECT_EQ(j.at("csv_rows").get<long>(), points);
  const auto doc = nlohmann::json::parse(troupe::base::read_file(gltf));
  EXPECT_EQ(doc.at("nodes").size(), 5u * 24u);  // a character node, 22 joints and a body node each
  EXPECT_EQ(doc.at("skins").size(), 5u);
  // A body mesh per skeleton the clips have, shared by their characters.
  std::set<std::string> clips;
  for (const auto& c : j.at("per_character")) clips.insert(c.at("clip").get<std::string>());
  EXPECT_GE(doc.at("meshes").size(), 1u);
  EXPECT_LE(doc.at("meshes").size(), clips.size());

  // Bad requests: clear errors, nothing written.
  r = run_troupe("crowd export " + q(scene_path) + " --characters 1,99999 --csv " + q(dir.file("x.csv")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--characters: the scene has no character with id 99999"), std::string::npos) << r.output;
  r = run_troupe("crowd export " + q(scene_path) + " --characters 1,x --csv " + q(dir.file("x.csv")));
  EXPECT_NE(r.output.find("expected comma-separated character ids"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.csv")));
  r = run_troupe("crowd export " + q(scene_path));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nothing to export"), std::string::npos) << r.output;
  r = run_troupe("crowd export " + q(scene_path) + " --characters 1 --bvh " + q(dir.file("b1")) + " --gltf " +
                 q(dir.file("x.fbx")));
  EXPECT_NE(r.output.find("expected a .gltf or .glb file name"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("b1")));
  std::ofstream(dir.file("bad.json")) << "{\"format\": \"troupe-scene\"}\n";
  r = run_troupe("crowd export " + q(dir.file("bad.json")) + " --csv " + q(dir.file("x.csv")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
  r = run_troupe("crowd export " + q(scene_path) + " --characters 1 --bvh " + q(dir.file("b2")) + " --data " +
                 q(dir.file("no-such-data")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no-such-data"), std::string::npos) << r.output;
}
