// Every BVH file of the shared mocap data parses, has the documented
// skeleton, and survives write → read with joint positions equal to 1e-4 cm.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

#include "motion/bvh.h"
#include "motion/fk.h"
#include "motion/mirror.h"
#include "motion/quat.h"
#include "test_support.h"

using namespace troupe::motion;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> bvh_files(const std::string& folder) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == ".bvh") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(AllMocap, EveryFileParsesAndRoundTrips) {
  TROUPE_REQUIRE_DATA();
  const auto files = bvh_files(troupe::test::data_dir() + "/mocap");
  ASSERT_EQ(files.size(), 1223u) << "bandai1 (174) + bandai2 (1049) BVH files";
  long long frames = 0;
  double worst = 0;
  std::string worst_file;
  int bandai1 = 0;
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const Clip c = read_bvh_file(f);
    ASSERT_EQ(c.joint_count(), 22);
    ASSERT_EQ(c.skeleton.channel_count(), 132);
    ASSERT_GT(c.frame_count(), 0);
    ASSERT_NEAR(c.fps(), 30, 0.01);
    frames += c.frame_count();
    if (f.find("bandai1") != std::string::npos) ++bandai1;

    const Clip back = parse_bvh(write_bvh(c), f + " (written)");
    ASSERT_EQ(back.frame_count(), c.frame_count());
    const auto a = joint_positions(c), b = joint_positions(back);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double d = distance(a[i], b[i]);
      if (d > worst) {
        worst = d;
        worst_file = f;
      }
    }
  }
  EXPECT_EQ(bandai1, 174);
  EXPECT_EQ(frames, 138763) << "31,914 (bandai1) + 106,849 (bandai2) frames";
  EXPECT_LE(worst, 1e-4) << "in " << worst_file;
  std::cout << "files " << files.size() << ", frames " << frames << ", largest round-trip joint difference " << worst
            << " cm\n";
}

TEST(AllMocap, SkeletonMatchesTheDocumentedHierarchy) {
  TROUPE_REQUIRE_DATA();
  const Clip c = read_bvh_file(troupe::test::data_dir() + "/mocap/bandai1/dataset-1_walk_normal_001.bvh");
  const std::vector<std::pair<std::string, std::string>> expected = {{"joint_Root", ""},
                                                                     {"Hips", "joint_Root"},
                                                                     {"Spine", "Hips"},
                                                                     {"Chest", "Spine"},
                                                                     {"Neck", "Chest"},
                                                                     {"Head", "Neck"},
                                                                     {"Shoulder_L", "Chest"},
                                                                     {"UpperArm_L", "Shoulder_L"},
                                                                     {"LowerArm_L", "UpperArm_L"},
                                                                     {"Hand_L", "LowerArm_L"},
                                                                     {"Shoulder_R", "Chest"},
                                                                     {"UpperArm_R", "Shoulder_R"},
                                                                     {"LowerArm_R", "UpperArm_R"},
                                                                     {"Hand_R", "LowerArm_R"},
                                                                     {"UpperLeg_L", "Hips"},
                                                                     {"LowerLeg_L", "UpperLeg_L"},
                                                                     {"Foot_L", "LowerLeg_L"},
                                                                     {"Toes_L", "Foot_L"},
                                                                     {"UpperLeg_R", "Hips"},
                                                                     {"LowerLeg_R", "UpperLeg_R"},
                                                                     {"Foot_R", "LowerLeg_R"},
                                                                     {"Toes_R", "Foot_R"}};
  ASSERT_EQ(c.joint_count(), static_cast<int>(expected.size()));
  for (int j = 0; j < c.joint_count(); ++j) {
    EXPECT_EQ(c.skeleton.joint(j).name, expected[static_cast<std::size_t>(j)].first);
    const int p = c.skeleton.joint(j).parent;
    EXPECT_EQ(p < 0 ? std::string() : c.skeleton.joint(p).name, expected[static_cast<std::size_t>(j)].second);
  }
  EXPECT_EQ(c.skeleton.end_sites().size(), 5u);
  // Y is up and the performer stands: the head is well above the feet.
  const auto g = forward_kinematics(c.skeleton, c.pose(0));
  EXPECT_GT(g[static_cast<std::size_t>(c.skeleton.find("Head"))].translation.y -
                g[static_cast<std::size_t>(c.skeleton.find("Foot_L"))].translation.y,
            100.0);
}

TEST(AllMocap, MirrorIsConsistentAndExactOnRealClips) {
  TROUPE_REQUIRE_DATA();
  const auto files = bvh_files(troupe::test::data_dir() + "/mocap");
  ASSERT_FALSE(files.empty());
  // The per-joint reflections depend on motion only where a chain starts and
  // the offsets leave the roll free; they must come out the same for every
  // clip of the one shared skeleton, whatever the motion (one-handed waves,
  // side steps, dances).
  const Clip first = read_bvh_file(files.front());
  const MirrorMap reference = mirror_map(first.skeleton, &first);
  EXPECT_EQ(reference.pair_count, 8);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const Clip c = read_bvh_file(files[i]);
    const MirrorMap m = mirror_map(c.skeleton, &c);
    for (int j = 0; j < c.joint_count(); ++j)
      EXPECT_EQ(m.reflection[static_cast<std::size_t>(j)], reference.reflection[static_cast<std::size_t>(j)])
          << files[i] << " joint " << c.skeleton.joint(j).name;
  }
  // A walk: mirrored joint positions are the reflections of the partners',
  // and mirroring twice gives the clip back.
  const Clip walk = read_bvh_file(troupe::test::data_dir() + "/mocap/bandai1/dataset-1_walk_normal_001.bvh");
  const MirrorMap map = mirror_map(walk.skeleton, &walk);
  const Clip m = mirror(walk, map);
  const auto pw = joint_positions(walk), pm = joint_positions(m);
  const std::size_t J = static_cast<std::size_t>(walk.joint_count());
  double worst = 0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(walk.frame_count()); ++f)
    for (std::size_t j = 0; j < J; ++j) {
      const Vec3 b = pw[f * J + static_cast<std::size_t>(map.partner[j])];
      worst = std::max(worst, distance(pm[f * J + j], {-b.x, b.y, b.z}));
    }
  EXPECT_LT(worst, 1e-9);
  const Clip back = mirror(m, map);
  for (std::size_t i = 0; i < walk.rotations.size(); ++i)
    ASSERT_NEAR(geodesic_angle(back.rotations[i], walk.rotations[i]), 0, 1e-9);
  // The mirrored left hand does what the right hand did, in the left hand's
  // own frame convention: its local rotation stays near the right hand's.
  // A wrongly chosen reflection (a bone frame rolled by 180°) would put it
  // near π away.
  const int hl = walk.skeleton.find("Hand_L"), hr = walk.skeleton.find("Hand_R");
  double mean = 0;
  for (int f = 0; f < walk.frame_count(); ++f) mean += geodesic_angle(m.rotation(f, hl), walk.rotation(f, hr));
  mean /= walk.frame_count();
  EXPECT_LT(mean, 0.5) << "radians";  // a flipped frame would be near π
}
