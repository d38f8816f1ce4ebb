// Cross-check of troupe's BVH reader and forward kinematics against Assimp's
// BVH importer on real motion-capture files.
//
// How Assimp 5.2's BVH loader (code/AssetLib/BVH/BVHLoader.cpp) builds the
// scene, which the reconstruction below follows:
//   - one aiNode per ROOT/JOINT, named as in the file, whose mTransformation
//     is a pure translation by the OFFSET;
//   - one extra leaf aiNode per End Site, named "EndSite_<parent name>", with
//     no animation channel (so node count = joints + end sites);
//   - one aiAnimation "Motion" with one aiNodeAnim per joint (end sites
//     excluded), mTicksPerSecond = 1 / Frame Time, mDuration = frames − 1 and
//     key i at mTime = i (ticks are frames, no resampling);
//   - position keys: only when the joint has exactly 6 channels, one per
//     frame, holding the X/Y/Zposition values, which *replace* the OFFSET
//     (not added to it); otherwise a single key equal to the OFFSET;
//   - rotation keys: one per frame, R = R_c0·R_c1·R_c2 over the rotation
//     channels in file order (column vectors, degrees), converted to a
//     quaternion — the same convention as motion/euler.h;
//   - scaling: a single key (1, 1, 1);
//   - everything is single precision (ai_real = float, numbers parsed with
//     fast_atof into float, sin/cos and the matrix → quaternion in float).
// So a node's local transform at frame f is T(position key f)·R(rotation key
// f) and its global transform is parent·local. The float storage bounds the
// agreement we can expect: ~1e-5 cm for coordinates of a few hundred cm.
// The loader also keeps its node list between reads on the same Importer (a
// second BVH read through one Importer fails with "Unexpected end of file
// while trying to read a float"), so every file gets a fresh Importer.
#include <assimp/config.h>
#include <assimp/matrix4x4.h>
#include <assimp/quaternion.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "motion/bvh.h"
#include "motion/clip.h"
#include "motion/fk.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using troupe::motion::Clip;
using troupe::motion::Vec3;

constexpr double kToleranceCm = 1e-3;
constexpr std::size_t kStride = 50;  // every 50th file of the sorted list
constexpr std::size_t kMinFiles = 20;
constexpr const char* kEndSitePrefix = "EndSite_";

using M4 = aiMatrix4x4t<double>;

// Every .bvh file of mocap/bandai1 and mocap/bandai2, sorted by their path
// relative to mocap/ (so bandai1 files come first).
std::vector<std::string> all_bvh_files(const std::string& mocap) {
  std::vector<std::string> rel;
  for (const char* folder : {"bandai1", "bandai2"}) {
    const fs::path dir = fs::path(mocap) / folder;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".bvh")
        rel.push_back(std::string(folder) + "/" + e.path().filename().string());
  }
  std::sort(rel.begin(), rel.end());
  return rel;
}

// The Assimp scene flattened: nodes in pre-order (parents first).
struct FlatNode {
  const aiNode* node = nullptr;
  int parent = -1;
  const aiNodeAnim* anim = nullptr;  // the node's channel, or null
};

// Failed assertions of the current test so far.
int failures_so_far() {
  const ::testing::TestResult* r = ::testing::UnitTest::GetInstance()->current_test_info()->result();
  int n = 0;
  for (int i = 0; i < r->total_part_count(); ++i) n += r->GetTestPartResult(i).failed() ? 1 : 0;
  return n;
}

void flatten(const aiNode* node, int parent, std::vector<FlatNode>& out) {
  const int self = static_cast<int>(out.size());
  out.push_back({node, parent, nullptr});
  for (unsigned i = 0; i < node->mNumChildren; ++i) flatten(node->mChildren[i], self, out);
}

bool is_end_site(const aiNode* node) { return std::string_view(node->mName.C_Str()).substr(0, 8) == kEndSitePrefix; }

// Local transform of a node at frame f: T(pos)·R(rot)·S(scale) from its keys
// (a single key is constant), or the node's own matrix when it has no channel.
M4 local_at(const FlatNode& n, unsigned f) {
  if (n.anim == nullptr) {
    const aiMatrix4x4& m = n.node->mTransformation;
    return M4(m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4);
  }
  const aiNodeAnim& a = *n.anim;
  const aiVector3D& p = a.mPositionKeys[a.mNumPositionKeys == 1 ? 0 : f].mValue;
  const aiQuaternion& q = a.mRotationKeys[a.mNumRotationKeys == 1 ? 0 : f].mValue;
  const aiVector3D& s = a.mScalingKeys[a.mNumScalingKeys == 1 ? 0 : f].mValue;
  aiQuaterniont<double> qd(q.w, q.x, q.y, q.z);
  qd.Normalize();  // the float quaternion is unit only to ~1e-7
  return M4(aiVector3t<double>(s.x, s.y, s.z), qd, aiVector3t<double>(p.x, p.y, p.z));
}

struct FileResult {
  double max_diff = 0;
  int frames = 0;
  int joints = 0;
  std::string worst;      // where the max difference occurs
  bool compared = false;  // false when the structures differ (failures already added)
};

// Compares one file; adds GoogleTest failures for structural mismatches.
FileResult compare_file(const std::string& path) {
  FileResult r;
  const int failures_before = failures_so_far();
  const Clip clip = troupe::motion::read_bvh_file(path);
  const int J = clip.joint_count();
  const int F = clip.frame_count();
  r.frames = F;
  r.joints = J;

  Assimp::Importer importer;  // fresh per file: the BVH loader is not reusable
  importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr) {
    ADD_FAILURE() << path << ": Assimp failed: " << importer.GetErrorString();
    return r;
  }
  if (scene->mRootNode == nullptr || scene->mNumAnimations != 1) {
    ADD_FAILURE() << path << ": Assimp scene has no root or not exactly one animation";
    return r;
  }
  const aiAnimation& anim = *scene->mAnimations[0];

  std::vector<FlatNode> nodes;
  flatten(scene->mRootNode, -1, nodes);
  std::map<std::string, int> by_name;
  int assimp_joints = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    by_name[nodes[i].node->mName.C_Str()] = static_cast<int>(i);
    if (!is_end_site(nodes[i].node)) ++assimp_joints;
  }
  EXPECT_EQ(assimp_joints, J) << path << ": joint count (Assimp nodes without End Sites)";
  EXPECT_EQ(nodes.size() - static_cast<std::size_t>(assimp_joints), clip.skeleton.end_sites().size())
      << path << ": End Site count";
  EXPECT_EQ(static_cast<int>(anim.mNumChannels), J) << path << ": animation channel count";

  for (unsigned c = 0; c < anim.mNumChannels; ++c) {
    const aiNodeAnim* ch = anim.mChannels[c];
    const auto it = by_name.find(ch->mNodeName.C_Str());
    if (it == by_name.end()) {
      ADD_FAILURE() << path << ": channel for unknown node " << ch->mNodeName.C_Str();
      return r;
    }
    nodes[static_cast<std::size_t>(it->second)].anim = ch;
    // Keys per frame (or a single constant key), at time = frame index.
    for (const unsigned n : {ch->mNumPositionKeys, ch->mNumRotationKeys, ch->mNumScalingKeys}) {
      if (n != 1 && n != static_cast<unsigned>(F)) {
        ADD_FAILURE() << path << ": node " << ch->mNodeName.C_Str() << " has " << n << " keys for " << F << " frames";
        return r;
      }
    }
    EXPECT_EQ(ch->mNumRotationKeys, static_cast<unsigned>(F)) << path << ": frame count";
    for (unsigned f = 0; f < ch->mNumRotationKeys; ++f)
      if (ch->mRotationKeys[f].mTime != static_cast<double>(f)) {
        ADD_FAILURE() << path << ": rotation key " << f << " of " << ch->mNodeName.C_Str() << " at time "
                      << ch->mRotationKeys[f].mTime;
        return r;
      }
    for (unsigned f = 0; f < ch->mNumPositionKeys; ++f)
      if (ch->mPositionKeys[f].mTime != static_cast<double>(f)) {
        ADD_FAILURE() << path << ": position key " << f << " of " << ch->mNodeName.C_Str() << " at time "
                      << ch->mPositionKeys[f].mTime;
        return r;
      }
  }
  EXPECT_NEAR(anim.mDuration, F - 1, 1e-9) << path;
  EXPECT_NEAR(anim.mTicksPerSecond, clip.fps(), 1e-3 * clip.fps()) << path;

  // troupe joint j ↔ Assimp node, by name; parents must agree too.
  std::vector<int> node_of(static_cast<std::size_t>(J), -1);
  for (int j = 0; j < J; ++j) {
    const auto& joint = clip.skeleton.joint(j);
    const auto it = by_name.find(joint.name);
    if (it == by_name.end()) {
      ADD_FAILURE() << path << ": joint " << joint.name << " missing in Assimp's scene";
      return r;
    }
    node_of[static_cast<std::size_t>(j)] = it->second;
    const int ap = nodes[static_cast<std::size_t>(it->second)].parent;
    const std::string assimp_parent = ap < 0 ? "" : nodes[static_cast<std::size_t>(ap)].node->mName.C_Str();
    const std::string troupe_parent = joint.parent < 0 ? "" : clip.skeleton.joint(joint.parent).name;
    EXPECT_EQ(assimp_parent, troupe_parent) << path << ": parent of " << joint.name;
    if (nodes[static_cast<std::size_t>(it->second)].anim == nullptr) {
      ADD_FAILURE() << path << ": joint " << joint.name << " has no Assimp channel";
      return r;
    }
  }
  if (failures_so_far() != failures_before) return r;  // structure differs: no point comparing positions

  const std::vector<Vec3> ours = troupe::motion::joint_positions(clip);
  std::vector<M4> global(nodes.size());
  for (int f = 0; f < F; ++f) {
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const M4 local = local_at(nodes[i], static_cast<unsigned>(f));
      global[i] = nodes[i].parent < 0 ? local : global[static_cast<std::size_t>(nodes[i].parent)] * local;
    }
    for (int j = 0; j < J; ++j) {
      const M4& g = global[static_cast<std::size_t>(node_of[static_cast<std::size_t>(j)])];
      const Vec3& p = ours[static_cast<std::size_t>(f) * static_cast<std::size_t>(J) + static_cast<std::size_t>(j)];
      const double d = std::max({std::abs(g.a4 - p.x), std::abs(g.b4 - p.y), std::abs(g.c4 - p.z)});
      if (d > r.max_diff || !std::isfinite(d)) {
        r.max_diff = std::isfinite(d) ? d : INFINITY;
        std::ostringstream where;
        where << "frame " << f << " joint " << clip.skeleton.joint(j).name << ": troupe (" << p.x << ", " << p.y << ", "
              << p.z << ") Assimp (" << g.a4 << ", " << g.b4 << ", " << g.c4 << ")";
        r.worst = where.str();
      }
    }
  }
  r.compared = true;
  return r;
}

TEST(AssimpCrossCheck, JointPositionsAgreeOnRealBvh) {
  TROUPE_REQUIRE_DATA();
  Assimp::DefaultLogger::kill();  // the null logger: Assimp stays silent

  const std::string mocap = troupe::test::data_dir() + "/mocap";
  const std::vector<std::string> all = all_bvh_files(mocap);
  std::vector<std::string> picked;
  for (std::size_t i = 0; i < all.size(); i += kStride) picked.push_back(all[i]);
  ASSERT_GE(picked.size(), kMinFiles) << "only " << all.size() << " BVH files under " << mocap;
  const auto in_folder = [&](const char* folder) {
    return std::any_of(picked.begin(), picked.end(),
                       [&](const std::string& p) { return p.rfind(std::string(folder) + "/", 0) == 0; });
  };
  ASSERT_TRUE(in_folder("bandai1")) << "the selection must cover bandai1";
  ASSERT_TRUE(in_folder("bandai2")) << "the selection must cover bandai2";

  double overall = 0;
  long long frames = 0;
  std::string overall_where;
  for (const auto& rel : picked) {
    SCOPED_TRACE(rel);
    const FileResult r = compare_file(mocap + "/" + rel);
    if (!r.compared) {
      std::cout << "  " << rel << ": structure differs, positions not compared\n";
      continue;
    }
    EXPECT_LE(r.max_diff, kToleranceCm) << rel << ": max joint position difference " << r.max_diff << " cm at "
                                        << r.worst;
    std::cout << "  " << rel << ": " << r.frames << " frames, " << r.joints << " joints, max diff " << r.max_diff
              << " cm\n";
    frames += r.frames;
    if (r.max_diff > overall) {
      overall = r.max_diff;
      overall_where = rel + " " + r.worst;
    }
  }
  std::cout << "Assimp cross-check: " << picked.size() << " files (of " << all.size() << "), " << frames
            << " frames, overall max joint position difference " << overall << " cm (tolerance " << kToleranceCm
            << " cm)\n  worst: " << overall_where << "\n";
  RecordProperty("files", static_cast<int>(picked.size()));
  RecordProperty("frames", std::to_string(frames));
  RecordProperty("max_diff_cm", std::to_string(overall));
}

}  // namespace
