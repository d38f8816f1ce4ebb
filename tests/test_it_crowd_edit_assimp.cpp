// The crowd engine end to end on real trajectories, through the command
// line: import (with groups and clips) → scripted cage edit and collision
// resolution → replay of the history → export BVH and glTF → render. The
// outputs load back (BVH with our reader, glTF with assimp).
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <filesystem>
#include <fstream>

#include "base/file_io.h"
#include "crowd/scene_json.h"
#include "motion/bvh.h"
#include "test_support.h"

namespace fs = std::filesystem;
using troupe::test::data_dir;
using troupe::test::parse_json;
using troupe::test::run_troupe;

namespace {

struct Case {
  const char* name;
  const char* obsmat;  // under the data folder
  const char* lasso;   // a region of the scene
  const char* export_ids;
};

void run_case(const Case& c) {
  const fs::path dir = fs::temp_directory_path() / (std::string("troupe-it-crowd-") + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = (dir / "scene.json").string(), edited = (dir / "edited.json").string();
  const std::string ops = (dir / "ops.json").string(), history = (dir / "history.json").string();
  auto r = run_troupe("crowd import " + data_dir() + "/" + c.obsmat + " --out " + scene);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_NE(r.output.find("walking-together interactions"), std::string::npos) << r.output;

  troupe::base::write_file_atomic(
      ops,
      std::string("{\"format\": \"troupe-ops\", \"version\": 1, \"ops\": [\n") +
          "{\"op\": \"make_cage\", \"lasso\": " + c.lasso + ", \"margin\": 0.5, \"max_vertices\": 30},\n" +
          "{\"op\": \"pin\", \"cage\": 0, \"vertex\": 10},\n" +
          "{\"op\": \"drag\", \"cage\": 0, \"handles\": [{\"vertex\": 0, \"by\": [-0.6, -0.3]}], \"steps\": 10},\n" +
          "{\"op\": \"resolve_collisions\", \"radius\": 0.3}\n]}\n");
  r = run_troupe("crowd edit " + scene + " --ops " + ops + " --out " + edited + " --history " + history + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rep = parse_json(r.output);
  ASSERT_EQ(rep["ops"].size(), 4u);
  const auto& drag = rep["ops"][2];
  EXPECT_GT(drag["moved_points"].get<long>(), 1000) << drag.dump();
  EXPECT_GT(drag["interactions"].get<int>(), 10);
  EXPECT_LT(drag["interaction_residual_m"].get<double>(), 0.01) << drag.dump();  // eq. 4.1, metres
  const auto& resolve = rep["ops"][3];
  EXPECT_LT(resolve["partner_distance_change_m"].get<double>(), 1e-9) << resolve.dump();  // groups move as one
  EXPECT_GE(drag["min_ratio"].get<double>(), 0.5 - 1e-3);
  EXPECT_LE(drag["max_ratio"].get<double>(), 2.0 + 1e-3);
  EXPECT_EQ(rep["ops"][3]["collisions_after"].get<long>(), 0) << rep["ops"][3].dump();

  // Replaying the history reproduces the edited scene byte for byte.
  const std::string replay = (dir / "replay.json").string();
  r = run_troupe("crowd edit " + scene + " --ops " + history + " --out " + replay);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(troupe::base::read_file(replay), troupe::base::read_file(edited));

  // Export a few characters as BVH and all as glTF; they load back.
  const std::string bvh = (dir / "bvh").string(), glb = (dir / "crowd.glb").string();
  r = run_troupe("crowd export " + edited + " --bvh " + bvh + " --characters " + c.export_ids + " --gltf " + glb);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = troupe::crowd::load_scene(edited);
  int files = 0;
  for (const auto& e : fs::directory_iterator(bvh)) {
    const auto clip = troupe::motion::read_bvh_file(e.path().string());
    const long id = std::stol(e.path().stem().string());
    for (const auto& ch : s.characters)
      if (ch.id == id) {
        EXPECT_EQ(clip.frame_count(), static_cast<int>(ch.path.size())) << e.path();
        // The root follows the edited path (metres → the clip's centimetres, ground x/y → BVH x/z).
        EXPECT_NEAR(clip.translation(0, 0).x, 100 * ch.path[0].x, 0.01);
      }
    ++files;
  }
  EXPECT_GE(files, 2);
  Assimp::Importer importer;
  const aiScene* a = importer.ReadFile(glb, 0);
  ASSERT_NE(a, nullptr) << importer.GetErrorString();
  EXPECT_GE(a->mNumAnimations, 1u);
  EXPECT_GT(a->mRootNode->mNumChildren, 0u);

  const std::string png = (dir / "edit.png").string();
  r = run_troupe("crowd render " + edited + " --before " + scene + " --cages --out " + png);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream f(png, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  fs::remove_all(dir);
}

}  // namespace

TEST(CrowdEditRealData, Students03ImportEditResolveExportRender) {
  run_case({"students03", "crowd/ucy/students03/obsmat.txt", "[[-8.5, -8.5], [0.5, -8.5], [0.5, 0.5], [-8.5, 0.5]]",
            "1,2,3"});
}

TEST(CrowdEditRealData, SeqEthImportEditResolveExportRender) {
  run_case({"seq_eth", "crowd/eth/seq_eth/obsmat.txt", "[[-8, -4], [4, -4], [4, 5], [-8, 5]]", "1,2,3"});
}
