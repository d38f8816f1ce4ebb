// The thesis's scenes as replayable edit scripts (examples/crowd/): each
// builds its scene from nothing through the edit ops, and the result has
// the size and the properties the scene is for.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "crowd/generate.h"
#include "crowd/polygon.h"
#include "crowd/proximity.h"
#include "crowd/scene_json.h"
#include "test_support.h"

using namespace troupe;

namespace {

std::string example(const std::string& name) {
  return std::string(TROUPE_TEST_CORPUS_DIR) + "/../../examples/crowd/" + name;
}

}  // namespace

// Small Town (thesis §4.6): at least 900 characters and 521,600 frames,
// built by generating, copying, pasting, stitching, deforming, cutting,
// cropping and transforming group clips among a town's blocks; every op is
// timed, and nobody walks through a building.
TEST(CrowdSceneScripts, SmallTownBuildsTheThesisSizeAndTimesEveryOp) {
  test::ScratchDir dir("small-town");
  const std::string out = dir.file("small-town.json");
  const auto r = test::run_troupe("crowd bench --scene " + example("small-town.json") + " --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_GE(j["characters"].get<int>(), 900);
  EXPECT_GE(j["frames"].get<long long>(), 521'600);
  std::set<std::string> names;
  for (const auto& op : j["ops"]) {
    names.insert(op["name"].get<std::string>());
    EXPECT_GE(op["ms"].get<double>(), 0);
  }
  for (const char* want :
       {"add_obstacle", "generate", "copy", "duplicate_with_variation", "stitch", "drag", "cut", "crop", "transform"})
    EXPECT_TRUE(names.count(want)) << want;
  EXPECT_EQ(j["ops"].back()["characters"], j["characters"]);

  const crowd::Scene s = crowd::load_scene(out);
  EXPECT_EQ(static_cast<int>(s.characters.size()), j["characters"].get<int>());
  EXPECT_EQ(s.path_points(), j["frames"].get<long long>());
  ASSERT_EQ(s.obstacles.size(), 12u);
  long long inside = 0;
  for (const auto& c : s.characters)
    for (const auto& p : c.path)
      for (const auto& o : s.obstacles) inside += crowd::point_in_polygon(o.polygon, p);
  EXPECT_EQ(inside, 0) << "path points inside a block";
  // The interactions of every pasted group came along and hold.
  EXPECT_GT(s.spatial.size(), 40'000u);
  EXPECT_LT(crowd::max_spatial_residual(s), 0.01);
}

// Dense group: the tightly packed synchronised group sorted by its columns,
// cut in the time-track plane into three, two of them converted back to
// space cages, untied and moved to two corners (one 2 s later): no two
// characters come closer than 0.5 m, and the ties left still hold.
TEST(CrowdSceneScripts, DenseGroupCutAndMovedToTwoCornersWithoutInterpenetration) {
  test::ScratchDir dir("dense-group");
  const std::string out = dir.file("dense-group.json");
  const auto r = test::run_troupe("crowd edit --ops " + example("dense-group.json") + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  int untied = 0, moved = 0;
  for (const auto& op : j["ops"]) {
    if (op["op"] == "untie") untied += op["interactions_removed"].get<int>();
    if (op["op"] == "transform") {
      EXPECT_EQ(op["moved_points"].get<long long>(), 16 * 600);  // two whole columns of 8, nothing else
      ++moved;
    }
  }
  EXPECT_EQ(moved, 2);
  EXPECT_GT(untied, 0);
  const crowd::Scene s = crowd::load_scene(out);
  ASSERT_EQ(s.characters.size(), 40u);
  EXPECT_TRUE(crowd::find_contacts(s, 0.5).empty());
  EXPECT_LT(crowd::max_spatial_residual(s), 0.01);
  // The two moved sub-groups are far from the one that stayed.
  const crowd::Scene before = crowd::generate_scene(crowd::GeneratedKind::dense_group);
  int far = 0;
  for (std::size_t c = 0; c < 40; ++c) far += base::norm(s.characters[c].path[0] - before.characters[c].path[0]) > 19;
  EXPECT_EQ(far, 32);
}

// Racing Track: one cage fits the 60-runner straight run onto a curved
// track between an infield and an outer wall; a low ceiling slows whoever
// runs under it to 30 %; each row's time tracks, in a time cage of their
// own, are shifted a little later than the row in front: nobody collides,
// nobody touches the track's walls.
TEST(CrowdSceneScripts, RacingTrackFitsTheRunSlowsItAndNobodyCollides) {
  test::ScratchDir dir("racing-track");
  const std::string out = dir.file("racing-track.json");
  const auto r = test::run_troupe("crowd edit --ops " + example("racing-track.json") + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  bool fitted = false, slowed = false;
  for (const auto& op : j["ops"]) {
    if (op["op"] == "fit") {
      fitted = true;
      EXPECT_LT(op["handle_residual"].get<double>(), 0.2);  // the cage reached the track
    }
    if (op["op"] == "slow_region") {
      slowed = true;
      EXPECT_EQ(op["slowed_characters"].get<int>(), 60);
    }
  }
  EXPECT_TRUE(fitted);
  EXPECT_TRUE(slowed);
  const crowd::Scene s = crowd::load_scene(out);
  ASSERT_EQ(s.characters.size(), 60u);
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_TRUE(crowd::find_contacts(s, 0.5).empty());
  long long inside = 0;
  double min_turn = 10;
  for (const auto& c : s.characters) {
    for (const auto& p : c.path)
      for (const auto& o : s.obstacles) inside += crowd::point_in_polygon(o.polygon, p);
    const base::Vec2 d0 = c.path[1] - c.path[0], d1 = c.path.back() - c.path[c.path.size() - 2];
    min_turn = std::min(min_turn, std::abs(std::atan2(cross(d0, d1), dot(d0, d1))));
  }
  EXPECT_EQ(inside, 0);
  EXPECT_GT(min_turn, 2.2);
  // The ceiling is kept as a region with a gait: the full body walks under it.
  ASSERT_EQ(s.regions.size(), 1u);
  EXPECT_EQ(s.regions[0].gait, "walk");
  TROUPE_REQUIRE_DATA();
  const auto e = test::run_troupe("crowd export " + out + " --data " + test::data_dir() + " --bvh " + dir.file("bvh") +
                                  " --characters 1,30,60 --json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const auto x = nlohmann::json::parse(e.output.substr(e.output.find('{')));
  EXPECT_EQ(x["gait_changes"].get<int>(), 3);
  for (const auto& c : x["per_character"]) {
    EXPECT_NE(c["gait_clip"].get<std::string>().find("_walk_"), std::string::npos) << c.dump();
    EXPECT_NE(c["clip"].get<std::string>().find("_run_"), std::string::npos) << c.dump();  // a run elsewhere
  }
  EXPECT_LT(x["foot_sliding_after_cm_s"].get<double>(),
            2.0);  // every runner came round the bend (66 m of a 26 m radius is 145°, 126° at its inside)
}
