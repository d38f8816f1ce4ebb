// The crowd's glTF export (crowd/export_gltf.h) read by an independent
// glTF importer, Assimp's: a few zara01 characters with clips from the
// shared mocap, saved as .gltf and .glb, must load with the expected node
// count and animation length, and a foot's world position at a frame,
// rebuilt from Assimp's nodes and animation keys, must equal our forward
// kinematics (in metres; the file is float32, so to ~1e-5 m) put in glTF's
// axes (export_gltf.h): the root joint's ground (X, Z) on (X, −Z) and the
// body turned about the vertical through it by twice its direction of
// travel, here taken from the scene's path (full_body.h facing_track less
// the heading offset).
//
// Assimp 5's glTF 2 importer makes one aiNode per glTF node under an extra
// root node, and one aiNodeAnim per animated node with its translation and
// rotation keys at the sampler's times in milliseconds
// (mTicksPerSecond = 1000); a node without a translation channel keeps its
// node translation.
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "crowd/export_gltf.h"
#include "crowd/full_body.h"
#include "crowd/import.h"
#include "crowd/locomotion.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "test_support.h"

using namespace troupe;

namespace {

const aiNodeAnim* channel_of(const aiAnimation& a, const std::string& node) {
  for (unsigned i = 0; i < a.mNumChannels; ++i)
    if (node == a.mChannels[i]->mNodeName.C_Str()) return a.mChannels[i];
  return nullptr;
}

// Local transform of `node` at key `k` of its animation channel (or its rest transform).
aiMatrix4x4 local_at(const aiNode* node, const aiAnimation& anim, unsigned k) {
  aiVector3D scale, position;
  aiQuaternion rotation;
  node->mTransformation.Decompose(scale, rotation, position);
  if (const aiNodeAnim* ch = channel_of(anim, node->mName.C_Str())) {
    if (ch->mNumPositionKeys > k) position = ch->mPositionKeys[k].mValue;
    if (ch->mNumRotationKeys > k) rotation = ch->mRotationKeys[k].mValue;
  }
  aiMatrix4x4 t, r(rotation.GetMatrix());
  aiMatrix4x4::Translation(position, t);
  return t * r;
}

// World position of `node` at key k: its local transforms multiplied up to the root.
aiVector3D world_at(const aiNode* node, const aiAnimation& anim, unsigned k) {
  aiMatrix4x4 m;
  for (const aiNode* n = node; n != nullptr; n = n->mParent) m = local_at(n, anim, k) * m;
  return m * aiVector3D(0, 0, 0);
}

int count_nodes(const aiNode* n) {
  int c = 1;
  for (unsigned i = 0; i < n->mNumChildren; ++i) c += count_nodes(n->mChildren[i]);
  return c;
}

}  // namespace

TEST(CrowdGltfAssimp, ZaraCharactersLoadWithTheirJointsWhereOurFkPutsThem) {
  TROUPE_REQUIRE_DATA();
  crowd::Scene scene = crowd::import_trajectories(troupe::test::data_dir() + "/crowd/ucy/zara01/obsmat.txt", {});
  scene.characters.resize(3);
  const crowd::LocomotionLibrary lib = crowd::load_locomotion_library(troupe::test::data_dir());
  crowd::assign_clips(scene, lib);
  std::vector<motion::Clip> bodies;
  for (const auto& c : scene.characters) bodies.push_back(crowd::synthesize_full_body(c, scene.fps, *lib.find(c.clip)));
  std::vector<crowd::GltfCharacter> chars;
  int first = 1 << 30, last = -(1 << 30);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const auto& c = scene.characters[i];
    chars.push_back({c.id, c.start_frame, &bodies[i]});
    first = std::min(first, c.start_frame);
    last = std::max(last, c.start_frame + static_cast<int>(c.path.size()) - 1);
  }
  const int J = bodies[0].joint_count();
  // The distinct skeletons (joint names and offsets) among them.
  unsigned skeletons = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    bool seen = false;
    for (std::size_t k = 0; k < i && !seen; ++k) {
      bool same = bodies[k].joint_count() == bodies[i].joint_count();
      for (int j = 0; same && j < bodies[i].joint_count(); ++j) {
        const auto &a = bodies[i].skeleton.joint(j), &b = bodies[k].skeleton.joint(j);
        same = a.name == b.name && a.parent == b.parent && a.offset.x == b.offset.x && a.offset.y == b.offset.y &&
               a.offset.z == b.offset.z;
      }
      seen = same;
    }
    skeletons += seen ? 0 : 1;
  }
  std::cout << "[ glTF ] " << bodies.size() << " characters of " << skeletons << " skeletons\n";
  troupe::test::ScratchDir dir("crowd-gltf-assimp");
  for (const std::string name : {"crowd.gltf", "crowd.glb"}) {
    crowd::save_gltf(chars, scene.fps, dir.file(name));
    Assimp::Importer importer;
    const aiScene* s = importer.ReadFile(dir.file(name), 0);
    ASSERT_NE(s, nullptr) << name << ": " << importer.GetErrorString();
    EXPECT_EQ(count_nodes(s->mRootNode), 1 + 3 * (2 + J)) << name;  // a character, its joints and its body
    EXPECT_EQ(s->mNumMeshes, skeletons) << name;                    // a body per skeleton, shared
    ASSERT_EQ(s->mNumAnimations, 1u);
    const aiAnimation& anim = *s->mAnimations[0];
    // A frame of margin at each end of the characters' frames.
    EXPECT_NEAR(anim.mDuration / anim.mTicksPerSecond, (last - first + 2) / scene.fps, 1e-4) << name;

    double worst = 0;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const auto& c = scene.characters[i];
      const std::vector<motion::Vec3> p = motion::joint_positions(bodies[i]);
      const std::vector<double> facing = crowd::facing_track(c, *lib.find(c.clip));
      for (const char* joint : {"Foot_L", "Hand_R", "Hips"}) {
        const int j = bodies[i].skeleton.find(joint);
        ASSERT_GE(j, 0);
        const aiNode* node = s->mRootNode->FindNode(("c" + std::to_string(c.id) + "_" + joint).c_str());
        ASSERT_NE(node, nullptr) << joint;
        for (const int k : {0, static_cast<int>(c.path.size()) / 2, static_cast<int>(c.path.size()) - 1}) {
          const aiVector3D w = world_at(node, anim, static_cast<unsigned>(k));
          const motion::Vec3 root = p[static_cast<std::size_t>(k) * J] * 0.01;  // cm → m
          const double travel = (facing[k] - c.heading_offset_deg) * std::numbers::pi / 180;
          const motion::Vec3 ours = motion::Vec3{root.x, root.y, -root.z} +
                                    motion::rotate(motion::quat_from_axis_angle({0, 1, 0}, 2 * travel),
                                                   p[static_cast<std::size_t>(k) * J + j] * 0.01 - root);
          worst = std::max({worst, std::fabs(w.x - ours.x), std::fabs(w.y - ours.y), std::fabs(w.z - ours.z)});
        }
      }
      const aiNodeAnim* hips = channel_of(anim, "c" + std::to_string(c.id) + "_Hips");
      ASSERT_NE(hips, nullptr);
      EXPECT_EQ(hips->mNumRotationKeys, c.path.size());
      EXPECT_NEAR(hips->mRotationKeys[0].mTime / anim.mTicksPerSecond, (c.start_frame - first + 1) / scene.fps, 1e-4);
    }
    std::cout << "[ glTF ] " << name << ": " << count_nodes(s->mRootNode) << " nodes, "
              << anim.mDuration / anim.mTicksPerSecond << " s; joints within " << worst << " m of our FK\n";
    EXPECT_LT(worst, 1e-4) << name;
  }
}
