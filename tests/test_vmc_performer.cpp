// VMC performer output: the humanoid map from joint names and from a file,
// and the bones' normalised local transforms, checked by chaining them back
// (as a receiver does) on hand-built skeletons with known poses.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>

#include "base/error.h"
#include "live/humanoid_map.h"
#include "live/osc_packet.h"
#include "live/unity_frame.h"
#include "live/vmc_performer.h"
#include "motion/clip.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "test_support_humanoid.h"

using namespace troupe;
using live::HumanoidBone;
using motion::Quat;
using motion::Vec3;

namespace {

using test::body;

motion::Pose random_pose(const motion::Skeleton& s, std::uint32_t seed, double max_angle) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  motion::Pose p = motion::rest_pose(s);
  for (std::size_t j = 0; j < p.rotations.size(); ++j)
    p.rotations[j] = motion::quat_from_axis_angle(Vec3{u(rng), u(rng), u(rng)}, max_angle * u(rng));
  p.translations[0] = {u(rng) * 300, u(rng) * 5, u(rng) * 300};
  return p;
}

struct Received {
  std::vector<std::string> order;                // addresses, in the bundle's order
  std::map<std::string, live::UnityPose> bones;  // Bone/Pos by name
  std::vector<std::string> bone_names;           // in order
  std::vector<double> ok;                        // /VMC/Ext/OK arguments
  double time = -1;
};

Received decode(const std::vector<std::byte>& packet) {
  std::vector<live::OscMessage> m;
  EXPECT_TRUE(live::decode_osc_packet(packet, m));
  Received r;
  for (const auto& msg : m) {
    r.order.push_back(msg.address);
    if (msg.address == "/VMC/Ext/Bone/Pos") {
      EXPECT_EQ(msg.arguments.size(), 8u);
      const auto& a = msg.arguments;
      r.bones[a[0].text] = {{a[1].number, a[2].number, a[3].number},
                            Quat{a[7].number, a[4].number, a[5].number, a[6].number}};
      r.bone_names.push_back(a[0].text);
    } else if (msg.address == "/VMC/Ext/OK") {
      for (const auto& a : msg.arguments) r.ok.push_back(a.number);
    } else if (msg.address == "/VMC/Ext/T") {
      r.time = msg.arguments.at(0).number;
    }
  }
  return r;
}

// What a receiver does with a normalised humanoid: chain the local
// transforms from the Hips down the humanoid's hierarchy (missing bones
// are the identity), in Unity's frame.
std::map<std::string, motion::Transform> chain(const Received& r) {
  std::map<std::string, motion::Transform> world;
  for (int i = 0; i < live::kHumanoidBoneCount; ++i) {
    const auto b = static_cast<HumanoidBone>(i);
    const std::string name(live::to_string(b));
    if (!r.bones.count(name)) continue;
    const live::UnityPose& u = r.bones.at(name);
    const motion::Transform local{u.rotation, u.position_m};
    HumanoidBone p = b;
    motion::Transform parent{};  // Hips: under the root, at rest
    while (live::humanoid_parent(p, p))
      if (world.count(std::string(live::to_string(p)))) {
        parent = world.at(std::string(live::to_string(p)));
        break;
      }
    world[name] = parent * local;
  }
  return world;
}

double angle_from_identity(const Quat& q) { return 2 * std::acos(std::min(1.0, std::abs(q.w))); }

}  // namespace

TEST(HumanoidMap, SharedSkeletonNamesMapEveryBodyBone) {
  const auto s = body();
  const live::HumanoidMap m = live::guess_humanoid_map(s);
  EXPECT_EQ(m.mapped_count(), 21);  // all but UpperChest; joint_Root is no humanoid bone
  EXPECT_EQ(s.joint(m.of(HumanoidBone::hips)).name, "Hips");
  EXPECT_EQ(s.joint(m.of(HumanoidBone::left_shoulder)).name, "Shoulder_L");
  EXPECT_EQ(s.joint(m.of(HumanoidBone::right_lower_arm)).name, "LowerArm_R");
  EXPECT_EQ(s.joint(m.of(HumanoidBone::left_toes)).name, "Toes_L");
  EXPECT_EQ(m.of(HumanoidBone::upper_chest), -1);
  // The printed map reads back as the same map.
  const live::HumanoidMap back = live::parse_humanoid_map(m.to_json(s), "printed.json", s);
  EXPECT_EQ(back.joint, m.joint);
}

TEST(HumanoidMap, MixamoUnrealAndBlenderSpellings) {
  const auto mixamo = body({{"Hips", "mixamorig:Hips"},
                            {"Spine", "mixamorig:Spine"},
                            {"Chest", "mixamorig:Spine1"},
                            {"Neck", "mixamorig:Neck"},
                            {"Head", "mixamorig:Head"},
                            {"Shoulder_L", "mixamorig:LeftShoulder"},
                            {"UpperArm_L", "mixamorig:LeftArm"},
                            {"LowerArm_L", "mixamorig:LeftForeArm"},
                            {"Hand_L", "mixamorig:LeftHand"},
                            {"UpperLeg_R", "mixamorig:RightUpLeg"},
                            {"LowerLeg_R", "mixamorig:RightLeg"},
                            {"Toes_R", "mixamorig:RightToeBase"}});
  const live::HumanoidMap m = live::guess_humanoid_map(mixamo);
  EXPECT_EQ(mixamo.joint(m.of(HumanoidBone::chest)).name, "mixamorig:Spine1");
  EXPECT_EQ(mixamo.joint(m.of(HumanoidBone::left_upper_arm)).name, "mixamorig:LeftArm");
  EXPECT_EQ(mixamo.joint(m.of(HumanoidBone::left_lower_arm)).name, "mixamorig:LeftForeArm");
  EXPECT_EQ(mixamo.joint(m.of(HumanoidBone::right_lower_leg)).name, "mixamorig:RightLeg");
  EXPECT_EQ(mixamo.joint(m.of(HumanoidBone::right_toes)).name, "mixamorig:RightToeBase");
  const auto blender = body({{"UpperArm_L", "upper_arm.L"},
                             {"LowerArm_L", "forearm.L"},
                             {"UpperLeg_L", "thigh.L"},
                             {"LowerLeg_L", "shin.L"},
                             {"Hand_R", "hand_r"},
                             {"Foot_R", "foot_r"}});
  const live::HumanoidMap b = live::guess_humanoid_map(blender);
  EXPECT_EQ(blender.joint(b.of(HumanoidBone::left_upper_arm)).name, "upper_arm.L");
  EXPECT_EQ(blender.joint(b.of(HumanoidBone::left_lower_leg)).name, "shin.L");
  EXPECT_EQ(blender.joint(b.of(HumanoidBone::right_hand)).name, "hand_r");
}

TEST(HumanoidMap, UnknownNamesAskForAMapFile) {
  const auto s = body({{"Hand_L", "gripper_a"}, {"Foot_R", "pad_b"}});
  try {
    live::guess_humanoid_map(s);
    FAIL() << "expected an error";
  } catch (const base::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no joint for the humanoid bone(s) LeftHand, RightFoot"), std::string::npos) << what;
    EXPECT_NE(what.find("gripper_a"), std::string::npos) << what;  // the joints there are
    EXPECT_NE(what.find("retarget map"), std::string::npos) << what;
  }
}

TEST(HumanoidMap, FileErrorsNameTheLine) {
  const auto s = body();
  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      live::parse_humanoid_map(text, "rig.json", s);
    } catch (const base::ParseError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string all = live::guess_humanoid_map(s).to_json(s);
  EXPECT_NE(error_of("[1]").find("rig.json:1: expected {\"bones\""), std::string::npos) << error_of("[1]");
  std::string t = all;
  t.replace(t.find("\"Neck\": \"Neck\""), 14, "\"Nek\": \"Neck\"");
  EXPECT_NE(error_of(t).find("rig.json:6: the skeleton has no joint 'Nek' (it has joint_Root, Hips"), std::string::npos)
      << error_of(t);
  t = all;
  t.replace(t.find("\"Head\": \"Head\""), 14, "\"Head\": \"Kopf\"");
  EXPECT_NE(error_of(t).find("rig.json:7: joint 'Head': 'Kopf' is not a humanoid bone (one of Hips, Spine"),
            std::string::npos)
      << error_of(t);
  t = all;
  t.replace(t.find("\"Head\": \"Head\""), 14, "\"Head\": \"Neck\"");
  EXPECT_NE(error_of(t).find("rig.json:6: bone Neck is given to both 'Head' and 'Neck'"), std::string::npos)
      << error_of(t);
  t = all;
  t.replace(t.find("\"Hand_L\": \"LeftHand\","), 22, "");
  EXPECT_NE(error_of(t).find("rig.json:1: no joint for the humanoid bone(s) LeftHand"), std::string::npos)
      << error_of(t);
  // The left hand's joint under the right arm: joints that do not nest as the bones do.
  t = all;
  t.replace(t.find("\"Hand_L\": \"LeftHand\""), 20, "\"Hand_L\": \"RightHand\"");
  t.replace(t.find("\"Hand_R\": \"RightHand\""), 21, "\"Hand_R\": \"LeftHand\"");
  EXPECT_NE(error_of(t).find("rig.json:15: joint 'Hand_R' (LeftHand) is below 'LowerArm_R' (RightLowerArm), but a "
                             "LeftHand is not below a RightLowerArm in a humanoid"),
            std::string::npos)
      << error_of(t);
  EXPECT_NE(error_of("{\"bones\": {\"Hips\": 3}}").find("expected a humanoid bone name"), std::string::npos);
}

TEST(VmcPerformer, TPoseSendsIdentityRotationsAndTheBundleInOrder) {
  const auto s = body();
  const motion::Pose t_pose = motion::rest_pose(s);
  live::VmcPerformer out(live::make_vmc_rig(s, t_pose, live::guess_humanoid_map(s), 100));
  EXPECT_EQ(out.messages_per_pose(), 24);
  const Received r = decode(out.pose_bundle(t_pose, 2.5, live::VmcCalibration::calibrated, true));
  ASSERT_EQ(r.order.size(), 24u);
  EXPECT_EQ(r.order.front(), "/VMC/Ext/Root/Pos");
  EXPECT_EQ(r.order[22], "/VMC/Ext/OK");
  EXPECT_EQ(r.order[23], "/VMC/Ext/T");
  EXPECT_EQ(r.bone_names.front(), "Hips");
  EXPECT_EQ(r.bone_names.size(), 21u);
  EXPECT_EQ(r.ok, (std::vector<double>{1, 3, 0, 1}));
  EXPECT_EQ(r.time, 2.5);
  for (const auto& [name, u] : r.bones) EXPECT_LT(angle_from_identity(u.rotation), 1e-6) << name;
  // Hips at its world place in metres; a child at its offset from the parent, x mirrored into Unity's axes.
  EXPECT_NEAR(r.bones.at("Hips").position_m.y, 0.95, 1e-6);
  EXPECT_NEAR(r.bones.at("LeftUpperArm").position_m.x, -0.12, 1e-6);
  EXPECT_NEAR(r.bones.at("LeftLowerLeg").position_m.y, -0.42, 1e-6);
}

TEST(VmcPerformer, TurnedTPoseIsStillTheRestTheHipsCarryTheHeading) {
  const auto s = body();
  motion::Pose t_pose = motion::rest_pose(s);
  t_pose.rotations[0] = motion::quat_from_axis_angle({0, 1, 0}, 1.2);  // the body faces 1.2 rad left of +Z
  live::VmcPerformer out(live::make_vmc_rig(s, t_pose, live::guess_humanoid_map(s), 100));
  // The rest is the T-pose turned to face +Z: the rest pose here.
  const Received front = decode(out.pose_bundle(motion::rest_pose(s), 0, live::VmcCalibration::calibrated, true));
  for (const auto& [name, u] : front.bones) EXPECT_LT(angle_from_identity(u.rotation), 1e-6) << name;
  // The turned T-pose: every bone at rest but the Hips, which turn the
  // avatar as the body turned (about −Y in Unity's mirrored axes).
  const Received turned = decode(out.pose_bundle(t_pose, 0, live::VmcCalibration::calibrated, true));
  for (const auto& [name, u] : turned.bones)
    if (name != "Hips") {
      EXPECT_LT(angle_from_identity(u.rotation), 1e-6) << name;
    }
  const Quat hips = turned.bones.at("Hips").rotation;
  EXPECT_NEAR(angle_from_identity(hips), 1.2, 1e-5);
  EXPECT_LT(hips.y * hips.w, 0);
  EXPECT_NEAR(hips.x, 0, 1e-7);
  EXPECT_NEAR(hips.z, 0, 1e-7);
}

TEST(VmcPerformer, ChainingTheBonesGivesBackEveryJointsPosition) {
  const auto s = body();
  const live::HumanoidMap map = live::guess_humanoid_map(s);
  live::VmcPerformer out(live::make_vmc_rig(s, motion::rest_pose(s), map, 100));
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const motion::Pose pose = random_pose(s, seed, 1.5);
    const auto g = motion::forward_kinematics(s, pose.ref());
    const auto world = chain(decode(out.pose_bundle(pose, seed, live::VmcCalibration::calibrated, true)));
    ASSERT_EQ(world.size(), 21u);
    for (int i = 0; i < live::kHumanoidBoneCount; ++i) {
      const int j = map.joint[static_cast<std::size_t>(i)];
      if (j < 0) continue;
      const std::string name(live::to_string(static_cast<HumanoidBone>(i)));
      const live::UnityPose truth = live::to_unity(g[static_cast<std::size_t>(j)], 100);
      EXPECT_LT(motion::distance(world.at(name).translation, truth.position_m), 1e-5) << name << " seed " << seed;
    }
  }
}

TEST(VmcPerformer, ChainingWorksAcrossUnmappedJointsAndInMetres) {
  // A spine joint between Spine and Chest that no bone names, in a skeleton in metres.
  motion::Skeleton s;
  const motion::Skeleton cm = body();
  for (int j = 0; j < cm.joint_count(); ++j) {
    motion::Joint joint = cm.joint(j);
    joint.offset = joint.offset / 100;
    if (joint.name == "Chest") {
      s.add_joint({"Spine_mid", s.joint_count() - 1, {0, 0.1, 0}, {}});
      joint.parent = s.joint_count() - 1;
      joint.offset = {0, 0.1, 0};
    } else if (joint.parent >= 3) {
      joint.parent += 1;  // everything after Chest moved down by one
    }
    s.add_joint(joint);
  }
  const live::HumanoidMap map = live::guess_humanoid_map(s);
  live::VmcPerformer out(live::make_vmc_rig(s, motion::rest_pose(s), map, 1));
  const motion::Pose pose = random_pose(s, 7, 1.0);
  const auto g = motion::forward_kinematics(s, pose.ref());
  const auto world = chain(decode(out.pose_bundle(pose, 0, live::VmcCalibration::calibrated, true)));
  for (const char* joint : {"Hand_L", "Hand_R", "Head", "Foot_L"}) {
    int j = 0;
    while (s.joint(j).name != joint) ++j;
    const int b = static_cast<int>(std::find(map.joint.begin(), map.joint.end(), j) - map.joint.begin());
    const std::string name(live::to_string(static_cast<HumanoidBone>(b)));
    EXPECT_LT(
        motion::distance(world.at(name).translation, live::to_unity(g[static_cast<std::size_t>(j)], 1).position_m),
        1e-5)
        << joint;
  }
}

TEST(VmcPerformer, RefusesPosesThatDoNotFitAndStatusBundles) {
  const auto s = body();
  live::VmcPerformer out(live::make_vmc_rig(s, motion::rest_pose(s), live::guess_humanoid_map(s), 100));
  motion::Pose bad = motion::rest_pose(s);
  bad.rotations.pop_back();
  EXPECT_THROW(out.pose_bundle(bad, 0, live::VmcCalibration::calibrated, true), base::Error);
  bad = motion::rest_pose(s);
  bad.translations[3].y = std::nan("");
  EXPECT_THROW(out.pose_bundle(bad, 0, live::VmcCalibration::calibrated, true), base::Error);
  const Received st = decode(out.status_bundle(4, live::VmcCalibration::waiting));
  EXPECT_EQ(st.order, (std::vector<std::string>{"/VMC/Ext/OK", "/VMC/Ext/T"}));
  EXPECT_EQ(st.ok, (std::vector<double>{1, 1, 0, 0}));
  EXPECT_THROW(live::make_vmc_rig(s, motion::rest_pose(s), live::guess_humanoid_map(s), 0), base::Error);
  // A "T-pose" whose left and right are not apart sideways has no facing.
  motion::Skeleton flat;
  for (const auto& j : s.joints()) {
    motion::Joint k = j;
    k.offset.x = 0;
    flat.add_joint(k);
  }
  EXPECT_THROW(live::make_vmc_rig(flat, motion::rest_pose(flat), live::guess_humanoid_map(flat), 100), base::Error);
}

TEST(HumanoidMap, TheExampleMapIsTheDefaultForTheSharedSkeleton) {
  const auto s = body();
  const std::string path = std::string(TROUPE_TEST_CORPUS_DIR) + "/../../examples/perf/humanoid-map.json";
  EXPECT_EQ(live::read_humanoid_map(path, s).joint, live::guess_humanoid_map(s).joint);
}
