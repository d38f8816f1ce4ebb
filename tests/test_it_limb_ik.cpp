// Limb IK on real mocap (motion/limb_ik.h): every frame of a few clips is
// perturbed — the root moved and turned, each upper arm / forearm / thigh /
// shin turned by 20° about a random axis — then the pelvis is put back with
// place_root() and the four limbs are solved to the ORIGINAL hand and foot
// global positions and orientations. The end effectors must come back
// exactly; the elbows and knees come back only as far as the perturbed swivel
// planes allow (the IK keeps the input's plane), so their error is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "motion/bvh.h"
#include "motion/clip.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"
#include "test_support.h"

using namespace troupe::motion;
using troupe::motion::LimbIkJob;
using troupe::motion::LimbIkResult;

namespace {

struct LimbNames {
  const char* upper;
  const char* mid;
  const char* end;
};
constexpr LimbNames kLimbs[] = {{"UpperArm_L", "LowerArm_L", "Hand_L"},
                                {"UpperArm_R", "LowerArm_R", "Hand_R"},
                                {"UpperLeg_L", "LowerLeg_L", "Foot_L"},
                                {"UpperLeg_R", "LowerLeg_R", "Foot_R"}};

Vec3 random_unit_vec(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 v{n(rng), n(rng), n(rng)};
  return v / norm(v);
}

struct Stats {
  int frames = 0;
  double worst_end_cm = 0, worst_end_rad = 0, worst_other_cm = 0;
  double arm_mid_sum = 0, leg_mid_sum = 0, worst_mid_cm = 0;
  double perturbed_arm_mid_sum = 0, perturbed_leg_mid_sum = 0;  // before the IK, for scale
  int soft_zone_solves = 0, pole_solves = 0;
  double worst_soft_end_cm = 0;  // end error with the default softness
};

Stats run_clip(const std::string& path, std::uint64_t seed) {
  const Clip clip = read_bvh_file(path);
  const Skeleton& s = clip.skeleton;
  const int J = clip.joint_count();
  const int root = s.find("joint_Root"), hips = s.find("Hips");
  EXPECT_EQ(root, 0);
  EXPECT_GE(hips, 0);
  int chain[4][3];
  for (int l = 0; l < 4; ++l) {
    chain[l][0] = s.find(kLimbs[l].upper);
    chain[l][1] = s.find(kLimbs[l].mid);
    chain[l][2] = s.find(kLimbs[l].end);
    for (int k = 0; k < 3; ++k) EXPECT_GE(chain[l][k], 0) << kLimbs[l].upper;
  }
  std::vector<bool> in_limb(static_cast<std::size_t>(J), false);
  for (const auto& c : chain)
    for (int k = 0; k < 3; ++k) in_limb[static_cast<std::size_t>(c[k])] = true;

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> sym(-1.0, 1.0);
  const double deg20 = 20.0 * std::numbers::pi / 180.0;
  Stats st;
  Pose original, work, soft;
  original.rotations.resize(static_cast<std::size_t>(J));
  original.translations.resize(static_cast<std::size_t>(J));
  for (int f = 0; f < clip.frame_count(); ++f) {
    const PoseRef ref = clip.pose(f);
    std::copy(ref.rotations.begin(), ref.rotations.end(), original.rotations.begin());
    std::copy(ref.translations.begin(), ref.translations.end(), original.translations.begin());
    const auto g0 = forward_kinematics(s, original.ref());

    work = original;
    work.rotations[static_cast<std::size_t>(root)] =
        quat_from_axis_angle(random_unit_vec(rng), deg20) * work.rotations[static_cast<std::size_t>(root)];
    work.translations[static_cast<std::size_t>(root)] += Vec3{sym(rng), sym(rng), sym(rng)} * 10.0;
    for (const auto& c : chain)
      for (int k = 0; k < 2; ++k) {
        Quat& q = work.rotations[static_cast<std::size_t>(c[k])];
        q = q * quat_from_axis_angle(random_unit_vec(rng), deg20);
      }
    const auto& hips0 = g0[static_cast<std::size_t>(hips)];
    EXPECT_TRUE(
        troupe::motion::place_root(s, work.rotations, work.translations, hips, hips0.translation, hips0.rotation));
    {
      // Mid-joint error of the perturbed limbs with the pelvis back in place, for scale.
      const auto gp = forward_kinematics(s, work.ref());
      for (int l = 0; l < 4; ++l) {
        const auto m = static_cast<std::size_t>(chain[l][1]);
        (l < 2 ? st.perturbed_arm_mid_sum : st.perturbed_leg_mid_sum) += distance(gp[m].translation, g0[m].translation);
      }
    }
    soft = work;
    for (int l = 0; l < 4; ++l) {
      const auto& target = g0[static_cast<std::size_t>(chain[l][2])];
      for (Pose* pose : {&work, &soft}) {
        LimbIkResult r;
        LimbIkJob job;
        job.skeleton = &s;
        job.rotations = pose->rotations;
        job.translations = pose->translations;
        job.upper = chain[l][0];
        job.mid = chain[l][1];
        job.end = chain[l][2];
        job.target_position = target.translation;
        job.use_target_orientation = true;
        job.target_orientation = target.rotation;
        job.pole = rotate(hips0.rotation, Vec3{0, 0, 1});  // unused unless a limb is straight
        job.softness = pose == &work ? 0.0 : LimbIkJob{}.softness;
        job.result = &r;
        EXPECT_TRUE(job.Run()) << path << " frame " << f << " limb " << l;
        if (pose == &work) {
          st.pole_solves += r.used_pole ? 1 : 0;
        } else {
          st.soft_zone_solves += r.reached ? 0 : 1;
          st.worst_soft_end_cm = std::max(st.worst_soft_end_cm, r.end_error);
        }
      }
    }

    const auto g1 = forward_kinematics(s, work.ref());
    for (int l = 0; l < 4; ++l) {
      const auto e = static_cast<std::size_t>(chain[l][2]), m = static_cast<std::size_t>(chain[l][1]);
      st.worst_end_cm = std::max(st.worst_end_cm, distance(g1[e].translation, g0[e].translation));
      st.worst_end_rad = std::max(st.worst_end_rad, geodesic_angle(g1[e].rotation, g0[e].rotation));
      const double mid_error = distance(g1[m].translation, g0[m].translation);
      (l < 2 ? st.arm_mid_sum : st.leg_mid_sum) += mid_error;
      st.worst_mid_cm = std::max(st.worst_mid_cm, mid_error);
    }
    // Every joint outside the limbs' upper/mid (the trunk, head, toes, ...)
    // is back in place: the pelvis by place_root, hands and feet by the IK.
    for (int j = 0; j < J; ++j) {
      if (j == root) continue;  // deliberately moved; Hips compensates
      const auto jj = static_cast<std::size_t>(j);
      if (in_limb[jj] && s.joint(j).name.find("Upper") != std::string::npos) continue;
      if (in_limb[jj] && s.joint(j).name.find("Lower") != std::string::npos) continue;
      st.worst_other_cm = std::max(st.worst_other_cm, distance(g1[jj].translation, g0[jj].translation));
    }
    ++st.frames;
  }
  return st;
}

}  // namespace

TEST(LimbIkOnMocap, EndEffectorsReturnToTheOriginalAfterPerturbation) {
  TROUPE_REQUIRE_DATA();
  const std::string clips[] = {"bandai1/dataset-1_walk_normal_001.bvh", "bandai1/dataset-1_bye_happy_001.bvh",
                               "bandai2/dataset-2_raise-up-both-hands_active_001.bvh"};
  std::uint64_t seed = 2024;
  for (const auto& rel : clips) {
    SCOPED_TRACE(rel);
    const std::string path = troupe::test::data_dir() + "/mocap/" + rel;
    const Stats st = run_clip(path, seed++);
    ASSERT_GT(st.frames, 0);
    EXPECT_LE(st.worst_end_cm, 1e-4);
    EXPECT_LE(st.worst_end_rad, 1e-6);
    EXPECT_LE(st.worst_other_cm, 1e-4);
    EXPECT_EQ(st.pole_solves, 0);
    const double n = 2.0 * st.frames;
    const double arm = st.arm_mid_sum / n, leg = st.leg_mid_sum / n;
    const double arm_before = st.perturbed_arm_mid_sum / n, leg_before = st.perturbed_leg_mid_sum / n;
    std::printf(
        "[ limb IK ] %s: %d frames; end effectors worst %.3g cm / %.3g rad; other joints worst %.3g cm\n"
        "[ limb IK ]   mid-joint error after IK: elbows mean %.3f cm, knees mean %.3f cm, worst %.3f cm "
        "(perturbed input: elbows %.3f cm, knees %.3f cm)\n"
        "[ limb IK ]   default softness: %d of %d solves in the soft zone, end short by at most %.3g cm\n",
        rel.c_str(), st.frames, st.worst_end_cm, st.worst_end_rad, st.worst_other_cm, arm, leg, st.worst_mid_cm,
        arm_before, leg_before, st.soft_zone_solves, 4 * st.frames, st.worst_soft_end_cm);
    RecordProperty(rel + ":elbow_mean_cm", testing::PrintToString(arm));
    RecordProperty(rel + ":knee_mean_cm", testing::PrintToString(leg));
    // The swivel plane of the perturbed input is kept, so the elbows and
    // knees need not return, but they must come much closer than the
    // perturbed pose (a bound, not the measured figure).
    EXPECT_LT(arm, arm_before);
    EXPECT_LT(leg, leg_before);
  }
}
