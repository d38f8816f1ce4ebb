// Full-body re-synthesis of crowd characters (crowd/locomotion.h,
// crowd/full_body.h, crowd/foot_contacts.h) on a synthetic walk built in
// code: a pelvis travelling along +Z at 1 m/s with a 1 s gait cycle, each
// foot planted for 60 % of the cycle at a known place and swung forward
// for the rest, the legs solved to those feet with the two-bone IK.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "base/error.h"
#include "crowd/foot_contacts.h"
#include "crowd/full_body.h"
#include "crowd/locomotion.h"
#include "crowd/time_track.h"
#include "motion/clip.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"

using namespace troupe;
using crowd::Character;
using crowd::LocomotionClip;
using motion::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFps = 30;
constexpr double kSpeedCmS = 100;  // the synthetic walk's pelvis speed
constexpr double kCycleS = 1.0;    // its gait cycle
constexpr double kStance = 0.6;    // fraction of the cycle a foot is planted
constexpr double kHipHeight = 85;
constexpr double kAnkleHeight = 10;

enum : int { kRoot, kHips, kSpine, kUpL, kLowL, kFootL, kToeL, kUpR, kLowR, kFootR, kToeR };

motion::Skeleton walker_skeleton() {
  motion::Skeleton s;
  s.add_joint({"joint_Root", -1, {0, 0, 0}, {}});
  s.add_joint({"Hips", kRoot, {0, kHipHeight, 0}, {}});
  s.add_joint({"Spine", kHips, {0, 12, 0}, {}});
  s.add_joint({"UpperLeg_L", kHips, {10, 0, 0}, {}});
  s.add_joint({"LowerLeg_L", kUpL, {0, -42, 0}, {}});
  s.add_joint({"Foot_L", kLowL, {0, -42, 0}, {}});
  s.add_joint({"Toes_L", kFootL, {0, -8, 12}, {}});
  s.add_joint({"UpperLeg_R", kHips, {-10, 0, 0}, {}});
  s.add_joint({"LowerLeg_R", kUpR, {0, -42, 0}, {}});
  s.add_joint({"Foot_R", kLowR, {0, -42, 0}, {}});
  s.add_joint({"Toes_R", kFootR, {0, -8, 12}, {}});
  return s;
}

double smoothstep(double x) { return x * x * (3 - 2 * x); }

// World ankle position (cm) at time t of the foot at lateral position x
// whose gait cycle is shifted by `shift` cycles; the walk travels +Z.
Vec3 ankle_at(double t, double shift, double x) {
  const double L = kSpeedCmS * kCycleS;  // stride
  const double c = t / kCycleS + shift;
  const double n = std::floor(c), phase = c - n;
  const double plant = L * (n - shift + kStance / 2);  // where it stands during cycle n
  if (phase < kStance) return {x, kAnkleHeight, plant};
  const double s = (phase - kStance) / (1 - kStance);
  return {x, kAnkleHeight + 8 * std::sin(kPi * s), plant + L * smoothstep(s)};
}

// The synthetic walk: `seconds` long at kFps. With `backwards` the body
// faces −Z (hips turned half round) while it still travels +Z.
motion::Clip synthetic_walk(double seconds = 3.0, bool backwards = false) {
  motion::Clip clip;
  clip.skeleton = walker_skeleton();
  clip.frame_time = 1.0 / kFps;
  const int F = static_cast<int>(std::lround(seconds * kFps)) + 1;
  clip.resize(F);
  const int J = clip.joint_count();
  const motion::Quat hips_rotation =
      backwards ? motion::quat_from_axis_angle({0, 1, 0}, kPi) : motion::Quat::identity();
  const double side = backwards ? -1 : 1;  // world x of the left hip
  for (int f = 0; f < F; ++f) {
    const double t = f * clip.frame_time;
    clip.translation(f, kHips) = {0, kHipHeight, kSpeedCmS * t};
    clip.rotation(f, kHips) = hips_rotation;
    const struct {
      int up, low, foot;
      double shift, x;
    } legs[2] = {{kUpL, kLowL, kFootL, 0.0, 10 * side}, {kUpR, kLowR, kFootR, 0.5, -10 * side}};
    for (const auto& leg : legs) {
      motion::LimbIkJob job;
      job.skeleton = &clip.skeleton;
      job.translations = std::span<const Vec3>(clip.translations).subspan(static_cast<std::size_t>(f) * J, J);
      job.rotations = std::span<motion::Quat>(clip.rotations).subspan(static_cast<std::size_t>(f) * J, J);
      job.upper = leg.up;
      job.mid = leg.low;
      job.end = leg.foot;
      job.target_position = ankle_at(t, leg.shift, leg.x);
      job.use_target_orientation = true;
      job.target_orientation = hips_rotation;
      job.pole = {0, 0, backwards ? -1.0 : 1.0};
      job.softness = 0;
      EXPECT_TRUE(job.Run());
    }
  }
  return clip;
}

LocomotionClip walker(bool backwards = false) {
  return crowd::analyze_locomotion(synthetic_walk(3.0, backwards), "synthetic/walk.bvh", "walk");
}

// A character of F points from `start` in direction `heading_deg` at `speed` m/s, time track = its own time.
Character straight(int F, double speed, double heading_deg, crowd::Vec2 start = {0, 0}) {
  Character c;
  c.id = 5;
  const double a = heading_deg * kPi / 180;
  for (int k = 0; k < F; ++k) {
    c.path.push_back({start.x + std::cos(a) * speed * k / kFps, start.y + std::sin(a) * speed * k / kFps});
    c.time.push_back(k / kFps);
  }
  return c;
}

// Global transforms of every frame.
std::vector<motion::Transform> globals_at(const motion::Clip& clip, int frame) {
  return motion::forward_kinematics(clip.skeleton, clip.pose(frame));
}

// The horizontal facing of the hips (perpendicular to right hip → left hip), unit.
Vec3 hips_forward(const std::vector<motion::Transform>& g) {
  const Vec3 left = g[kUpL].translation - g[kUpR].translation;
  const Vec3 f{-left.z, 0, left.x};
  return f * (1.0 / motion::norm(f));
}

double max_rotation_difference(const motion::Clip& a, int fa, const motion::Clip& b, int fb) {
  double worst = 0;
  for (int j = 0; j < a.joint_count(); ++j)
    if (j != kRoot && j != kHips) worst = std::max(worst, motion::geodesic_angle(a.rotation(fa, j), b.rotation(fb, j)));
  return worst;
}

}  // namespace

TEST(Locomotion, FindsTheGaitCycleSpeedAndFacingOfASyntheticWalk) {
  const LocomotionClip w = walker();
  EXPECT_EQ(w.pelvis, kHips);
  const int n = w.loop_last - w.loop_first;
  EXPECT_EQ(n % 30, 0) << "loop [" << w.loop_first << ", " << w.loop_last << "] is not whole 1 s cycles";
  EXPECT_GE(n, 30);
  EXPECT_LT(w.loop_error_cm, 1e-6);
  EXPECT_NEAR(w.speed, 1.0, 1e-9);
  EXPECT_NEAR(w.travel_deg, 90.0, 1e-9);  // +Z is scene +y
  EXPECT_NEAR(w.facing_offset_deg, 0.0, 1e-9);

  const LocomotionClip back = walker(true);
  EXPECT_NEAR(back.speed, 1.0, 1e-9);
  EXPECT_NEAR(std::fabs(back.facing_offset_deg), 180.0, 1e-9);
}

TEST(Locomotion, RejectsClipsThatCannotLoop) {
  motion::Clip still = synthetic_walk(3.0);
  for (int f = 0; f < still.frame_count(); ++f) still.translation(f, kHips).z = 0;
  EXPECT_THROW(
      {
        try {
          crowd::analyze_locomotion(still, "still.bvh", "walk");
        } catch (const troupe::base::Error& e) {
          EXPECT_NE(std::string(e.what()).find("still.bvh: the pelvis does not travel"), std::string::npos) << e.what();
          throw;
        }
      },
      troupe::base::Error);
  EXPECT_THROW(crowd::analyze_locomotion(synthetic_walk(0.3), "short.bvh", "walk"), troupe::base::Error);
  EXPECT_THROW(crowd::analyze_locomotion(motion::slice(synthetic_walk(), 0, 2), "two.bvh", "walk"),
               troupe::base::Error);
  EXPECT_THROW(crowd::load_locomotion_library("/nonexistent-folder"), troupe::base::Error);
}

TEST(Locomotion, SpeedMatchingAndClipAssignment) {
  crowd::LocomotionLibrary lib;
  for (double s : {0.7, 1.3, 2.6}) {
    LocomotionClip c = walker();
    c.speed = s;
    c.path = "clip-" + std::to_string(s);
    c.facing_offset_deg = s;  // to see which one was copied
    lib.clips.push_back(c);
  }
  EXPECT_EQ(lib.closest(0.0).speed, 0.7);
  EXPECT_EQ(lib.closest(1.0).speed, 0.7);  // a tie goes to the slower
  EXPECT_EQ(lib.closest(1.1).speed, 1.3);
  EXPECT_EQ(lib.closest(9.0).speed, 2.6);
  EXPECT_EQ(lib.find(lib.clips[1].path), &lib.clips[1]);
  EXPECT_EQ(lib.find("nothing"), nullptr);

  crowd::Scene scene;
  scene.fps = kFps;
  scene.characters = {straight(40, 1.25, 0), straight(40, 2.4, 30), straight(40, 0.5, 90)};
  for (int i = 0; i < 3; ++i) scene.characters[i].id = i + 1;
  scene.characters[2].clip = "mine.bvh";
  EXPECT_NEAR(crowd::character_speed(scene.characters[1], kFps), 2.4, 1e-9);
  EXPECT_EQ(crowd::assign_clips(scene, lib), 2);
  EXPECT_EQ(scene.characters[0].clip, lib.clips[1].path);
  EXPECT_EQ(scene.characters[0].heading_offset_deg, 1.3);
  EXPECT_EQ(scene.characters[1].clip, lib.clips[2].path);
  EXPECT_EQ(scene.characters[2].clip, "mine.bvh");  // kept
  EXPECT_EQ(crowd::assign_clips(scene, lib, true), 3);
  EXPECT_EQ(scene.characters[2].clip, lib.clips[0].path);
  EXPECT_THROW(crowd::assign_clips(scene, crowd::LocomotionLibrary{}, true), troupe::base::Error);
}

TEST(FullBody, RootFollowsThePathAndTheBodyFacesAlongIt) {
  const LocomotionClip w = walker();
  for (double heading : {0.0, 90.0, -135.0, 200.0}) {
    const Character c = straight(60, 1.0, heading, {2.0, -3.0});
    crowd::FullBodyReport rep;
    const motion::Clip body = crowd::synthesize_full_body(c, kFps, w, {}, &rep);
    ASSERT_EQ(body.frame_count(), 60);
    EXPECT_DOUBLE_EQ(body.frame_time, 1 / kFps);
    const double a = heading * kPi / 180;
    for (int k = 0; k < 60; ++k) {
      EXPECT_DOUBLE_EQ(body.translation(k, kRoot).x, c.path[k].x * 100);
      EXPECT_DOUBLE_EQ(body.translation(k, kRoot).z, c.path[k].y * 100);
      const auto g = globals_at(body, k);
      EXPECT_NEAR(g[kHips].translation.x, c.path[k].x * 100, 1e-9);
      EXPECT_NEAR(g[kHips].translation.z, c.path[k].y * 100, 1e-9);
      EXPECT_NEAR(g[kHips].translation.y, kHipHeight, 1e-9);
      const Vec3 f = hips_forward(g);  // scene direction (x, y) = BVH (X, Z)
      EXPECT_NEAR(f.x, std::cos(a), 1e-9) << "heading " << heading << " frame " << k;
      EXPECT_NEAR(f.z, std::sin(a), 1e-9) << "heading " << heading << " frame " << k;
    }
  }
}

TEST(FullBody, StraightPathAlongXFacesX) {
  const motion::Clip body = crowd::synthesize_full_body(straight(10, 1.0, 0), kFps, walker());
  const Vec3 f = hips_forward(globals_at(body, 5));
  EXPECT_NEAR(f.x, 1, 1e-12);
  EXPECT_NEAR(f.z, 0, 1e-12);
  // The backwards walk travels +Z facing −Z: its travel follows the path, so it faces −x.
  const LocomotionClip back = walker(true);
  Character c = straight(10, 1.0, 0);
  c.heading_offset_deg = back.facing_offset_deg;
  const Vec3 b = hips_forward(globals_at(crowd::synthesize_full_body(c, kFps, back), 5));
  EXPECT_NEAR(b.x, -1, 1e-9);
  EXPECT_NEAR(b.z, 0, 1e-9);
  // A heading offset of 90° turns the body to face +y while it moves along +x.
  c = straight(10, 1.0, 0);
  c.heading_offset_deg = 90;
  const Vec3 s = hips_forward(globals_at(crowd::synthesize_full_body(c, kFps, walker()), 5));
  EXPECT_NEAR(s.x, 0, 1e-9);
  EXPECT_NEAR(s.z, 1, 1e-9);
}

TEST(FullBody, HeadingFollowsACurvedPathsTangent) {
  Character c;
  c.id = 9;
  const double r = 3.0, omega = 1.0 / 3.0;  // 1 m/s on a 3 m circle
  for (int k = 0; k < 120; ++k) {
    const double t = k / kFps;
    c.path.push_back({r * std::cos(omega * t), r * std::sin(omega * t)});
    c.time.push_back(t);
  }
  const motion::Clip body = crowd::synthesize_full_body(c, kFps, walker());
  for (int k = 0; k < 120; k += 7) {
    const crowd::Vec2 tg = crowd::path_tangent(c, k);
    const double n = std::hypot(tg.x, tg.y);
    const Vec3 f = hips_forward(globals_at(body, k));
    EXPECT_NEAR(f.x, tg.x / n, 1e-9) << k;
    EXPECT_NEAR(f.z, tg.y / n, 1e-9) << k;
  }
}

TEST(FullBody, LoopsTheCyclicSegmentForAnyLength) {
  const LocomotionClip w = walker();
  const int n = w.loop_last - w.loop_first;
  crowd::FullBodyOptions o;
  o.play_rate = crowd::PlayRate::time_track;  // τ_k = t_k = k / 30: one clip frame per scene frame
  o.clean_feet = false;
  const Character c = straight(10 * 30 + 1, 1.0, 0);  // 10 s, several times the clip
  const motion::Clip body = crowd::synthesize_full_body(c, kFps, w, o);
  for (int k = 0; k < body.frame_count(); k += 13)
    EXPECT_LT(max_rotation_difference(body, k, w.clip, w.loop_first + k % n), 1e-9) << k;
  const std::vector<double> tau = crowd::clip_times(c, kFps, w, o);
  for (int k = 0; k < body.frame_count(); ++k) EXPECT_DOUBLE_EQ(tau[k], c.time[k]);
}

TEST(FullBody, AHalfSpeedTimeTrackTakesTwiceAsLongAndPlaysTheClipAtHalfSpeed) {
  const LocomotionClip w = walker();
  const Character full = straight(121, 1.0, 0);
  Character half = full;  // the same path over twice the time
  for (std::size_t k = 0; k < half.time.size(); ++k) half.time[k] = full.time[k] * 2;
  crowd::FullBodyOptions o;
  o.clean_feet = false;
  const motion::Clip a = crowd::synthesize_full_body(full, kFps, w, o);
  crowd::FullBodyReport rep;
  const motion::Clip b = crowd::synthesize_full_body(half, kFps, w, o, &rep);
  ASSERT_EQ(a.frame_count(), 121);
  ASSERT_EQ(b.frame_count(), 241);  // scene frames 0 … 240
  EXPECT_EQ(rep.first_frame, 0);
  EXPECT_NEAR(rep.mean_play_rate, 0.5, 1e-9);
  // By the path's speed: at scene frame 2k it is where it was at k, in the same pose.
  for (int k = 0; k < a.frame_count(); k += 5) {
    EXPECT_LT(max_rotation_difference(b, 2 * k, a, k), 1e-9) << k;
    EXPECT_NEAR(b.translation(2 * k, kRoot).x, a.translation(k, kRoot).x, 1e-9) << k;
  }
  // Between the path points: halfway in place.
  EXPECT_NEAR(b.translation(21, kRoot).x, 0.5 * (a.translation(10, kRoot).x + a.translation(11, kRoot).x), 1e-9);
  // At the clip's own speed: the same clip time at the same scene time, elsewhere on the path.
  o.play_rate = crowd::PlayRate::time_track;
  const motion::Clip ta = crowd::synthesize_full_body(full, kFps, w, o);
  const motion::Clip tb = crowd::synthesize_full_body(half, kFps, w, o);
  for (int k = 0; k < ta.frame_count(); k += 5) {
    const auto ga = globals_at(ta, k), gb = globals_at(tb, k);
    EXPECT_NEAR(motion::geodesic_angle(ga[kSpine].rotation, gb[kSpine].rotation), 0, 1e-9) << k;
  }
  EXPECT_GT(max_rotation_difference(b, 20, a, 20), 0.05);  // not the same motion played at full speed
}

TEST(FullBody, ATimeShiftMovesTheMotionByExactlyThatTime) {
  const LocomotionClip w = walker();
  const Character c = straight(90, 1.2, 40, {1, 2});
  Character later = c;
  for (double& t : later.time) t += 3.0;  // a time cage moved by +3 s
  crowd::FullBodyReport rc, rl;
  const motion::Clip a = crowd::synthesize_full_body(c, kFps, w, {}, &rc);
  const motion::Clip b = crowd::synthesize_full_body(later, kFps, w, {}, &rl);
  EXPECT_EQ(rl.first_frame, rc.first_frame + 90);
  ASSERT_EQ(a.frame_count(), b.frame_count());
  for (int k = 0; k < a.frame_count(); ++k) {
    ASSERT_NEAR(a.translation(k, kRoot).x, b.translation(k, kRoot).x, 1e-9) << k;  // cm
    ASSERT_NEAR(a.translation(k, kRoot).z, b.translation(k, kRoot).z, 1e-9) << k;
    ASSERT_LT(max_rotation_difference(a, k, b, k), 1e-9) << k;
  }
}

TEST(FullBody, ATimeWarpChangesTheSpeedAndThePlayRateFollowsWithoutSliding) {
  const LocomotionClip w = walker();
  // The path of a walk at the clip's speed, its time track warped: the
  // local rate dt/dk runs from 0.5 to 2 frames per point and back.
  const Character c = straight(241, 1.0, 0);
  Character warped = c;
  double t = 0;
  for (std::size_t k = 0; k < warped.time.size(); ++k) {
    warped.time[k] = t;
    const double phase = static_cast<double>(k) / 240.0;
    const double rate = std::pow(2.0, std::sin(2 * kPi * phase));  // 0.5 … 2
    t += rate / kFps;
  }
  crowd::FullBodyReport rep;
  crowd::FullBodyOptions o;
  o.clean_feet = false;
  const motion::Clip body = crowd::synthesize_full_body(warped, kFps, w, o, &rep);
  EXPECT_EQ(body.frame_count(), crowd::scene_frames(warped, kFps).count());
  // The speed in scene time is the path's step over the warped step.
  double slowest = 1e9, fastest = 0;
  for (int f = 1; f < body.frame_count(); ++f) {
    const double v = std::abs(body.translation(f, kRoot).x - body.translation(f - 1, kRoot).x) * kFps / 100;
    slowest = std::min(slowest, v), fastest = std::max(fastest, v);
  }
  EXPECT_NEAR(slowest, 0.5, 0.02);
  EXPECT_NEAR(fastest, 2.0, 0.05);
  // The clip follows: its feet stay planted (the synthetic walk has no sway).
  ASSERT_GT(rep.feet.contacts, 4);
  std::cout << "time warp 0.5..2: foot sliding " << rep.feet.before.mean_speed_cm_s << " cm/s\n";
  EXPECT_LT(rep.feet.before.mean_speed_cm_s, 1.0);
  // Played at the clip's own speed instead, the feet slide.
  o.play_rate = crowd::PlayRate::time_track;
  crowd::FullBodyReport own;
  crowd::synthesize_full_body(warped, kFps, w, o, &own);
  EXPECT_GT(own.feet.before.mean_speed_cm_s, 10 * std::max(rep.feet.before.mean_speed_cm_s, 0.5));
}

TEST(FullBody, PlayRateFromSpeedKeepsFeetPlanted) {
  const LocomotionClip w = walker();
  const Character fast = straight(150, 1.5, 30);  // 1.5 × the clip's speed
  crowd::FullBodyOptions by_speed, by_track;
  by_speed.clean_feet = by_track.clean_feet = false;
  by_track.play_rate = crowd::PlayRate::time_track;
  crowd::FullBodyReport rs, rt;
  crowd::synthesize_full_body(fast, kFps, w, by_speed, &rs);
  crowd::synthesize_full_body(fast, kFps, w, by_track, &rt);
  EXPECT_NEAR(rs.mean_play_rate, 1.5, 1e-9);
  EXPECT_NEAR(rt.mean_play_rate, 1.0, 1e-12);
  ASSERT_GT(rs.feet.contacts, 4);
  ASSERT_GT(rt.feet.contacts, 4);
  // Played at the path's speed the planted feet stay put (the synthetic walk has no sway);
  // at the clip's own speed they slide by the difference, 50 cm/s.
  EXPECT_LT(rs.feet.before.mean_speed_cm_s, 1.0);
  EXPECT_GT(rt.feet.before.mean_speed_cm_s, 25.0);
}

TEST(FullBody, FootCleanupRemovesSlidingAndKeepsTheRootOnThePath) {
  const LocomotionClip w = walker();
  crowd::FullBodyOptions o;
  o.play_rate = crowd::PlayRate::time_track;  // the clip at 1 m/s on a 1.3 m/s path: the feet slide
  Character c = straight(150, 1.3, -60, {1, 1});
  crowd::FullBodyReport rep;
  const motion::Clip body = crowd::synthesize_full_body(c, kFps, w, o, &rep);
  ASSERT_TRUE(rep.feet.legs_found);
  ASSERT_GT(rep.feet.contacts, 4);
  EXPECT_GT(rep.feet.before.mean_speed_cm_s, 15.0);
  EXPECT_LT(rep.feet.after.mean_speed_cm_s, 0.1 * rep.feet.before.mean_speed_cm_s);
  EXPECT_LT(rep.feet.after.mean_speed_cm_s, 2.0);
  EXPECT_LT(rep.feet.max_pin_error_cm, 1.0);
  o.clean_feet = false;
  const motion::Clip raw = crowd::synthesize_full_body(c, kFps, w, o);
  for (int k = 0; k < body.frame_count(); ++k) {
    const auto g = globals_at(body, k);
    EXPECT_NEAR(g[kHips].translation.x, c.path[k].x * 100, 1e-9);
    EXPECT_NEAR(g[kHips].translation.z, c.path[k].y * 100, 1e-9);
    // only the legs change
    EXPECT_EQ(body.rotation(k, kSpine).w, raw.rotation(k, kSpine).w);
    for (const auto& q : body.rotations) ASSERT_TRUE(motion::is_finite(q));
  }
}

TEST(FootContacts, FindsThePlantedFeetOfTheSourceWalk) {
  const motion::Clip clip = synthetic_walk(3.0);
  const crowd::Legs legs = crowd::find_legs(clip.skeleton);
  ASSERT_TRUE(legs.found());
  EXPECT_EQ(legs.left.foot, kFootL);
  EXPECT_EQ(legs.left.mid, kLowL);
  EXPECT_EQ(legs.left.upper, kUpL);
  EXPECT_EQ(legs.right.toe, kToeR);
  const auto contacts = crowd::detect_foot_contacts(clip, legs);
  ASSERT_GE(contacts.size(), 5u);
  for (const auto& c : contacts) {
    // Each pin is where the synthetic walk planted that foot (z = stride · (n − shift + 0.3)).
    const double shift = c.side == 0 ? 0.0 : 0.5;
    const double n = std::round(c.pin.z / kSpeedCmS + shift - kStance / 2);
    EXPECT_NEAR(c.pin.z, kSpeedCmS * (n - shift + kStance / 2), 1.0) << "side " << c.side << " frames " << c.first;
    EXPECT_NEAR(c.pin.y, kAnkleHeight, 1e-6);
    if (c.first > 0 && c.last + 1 < clip.frame_count()) {
      EXPECT_GE(c.last - c.first + 1, 10);  // a whole stance is 18 frames (its ends may be cut where the foot lifts)
    }
  }
  const crowd::FootSliding s = crowd::foot_sliding(clip, legs, contacts);
  EXPECT_GT(s.steps, 40);
  EXPECT_LT(s.mean_speed_cm_s, 1e-6);
  // No legs: nothing found, nothing changed.
  motion::Clip legless;
  legless.skeleton.add_joint({"Hips", -1, {0, 90, 0}, {}});
  legless.resize(5);
  EXPECT_TRUE(crowd::detect_foot_contacts(legless, crowd::find_legs(legless.skeleton)).empty());
  EXPECT_FALSE(crowd::clean_foot_sliding(legless).legs_found);
}

TEST(FullBody, StandingStillAndBadInput) {
  const LocomotionClip w = walker();
  Character still;
  still.id = 12;
  for (int k = 0; k < 20; ++k) {
    still.path.push_back({1, 2});
    still.time.push_back(k / kFps);
  }
  crowd::FullBodyReport rep;
  const motion::Clip body = crowd::synthesize_full_body(still, kFps, w, {}, &rep);
  EXPECT_EQ(rep.mean_play_rate, 0);  // no distance to cover: the clip holds still
  for (const auto& q : body.rotations) ASSERT_TRUE(motion::is_finite(q));
  for (const auto& t : body.translations) ASSERT_TRUE(motion::is_finite(t));
  const Vec3 f = hips_forward(globals_at(body, 10));  // the clip's own facing, +Z
  EXPECT_NEAR(f.z, 1, 1e-9);

  Character bad = straight(10, 1, 0);
  bad.time.pop_back();
  try {
    crowd::synthesize_full_body(bad, kFps, w);
    ADD_FAILURE() << "no error";
  } catch (const troupe::base::Error& e) {
    EXPECT_STREQ(e.what(), "character id 5: time track has 9 points, the path 10");
  }
  EXPECT_THROW(crowd::synthesize_full_body(straight(10, 1, 0), 0.0, w), troupe::base::Error);
}

namespace {

constexpr double kTurnDegS = 30;  // the turning walk's turn rate, counter-clockwise (scene convention)

// The synthetic walk bent round a circle: every frame's body turned about
// the vertical through the pelvis by the angle it has turned so far and
// put on a circle of radius speed / turn rate, starting along +Z.
motion::Clip turning_walk(double seconds = 4.0) {
  motion::Clip clip = synthetic_walk(seconds);
  const double omega = kTurnDegS * kPi / 180, radius = kSpeedCmS / omega;
  for (int f = 0; f < clip.frame_count(); ++f) {
    const double theta = omega * f * clip.frame_time;
    clip.translation(f, kHips) = {-radius + radius * std::cos(theta), kHipHeight, radius * std::sin(theta)};
    clip.rotation(f, kHips) = motion::quat_from_axis_angle({0, 1, 0}, -theta) * clip.rotation(f, kHips);
  }
  return clip;
}

LocomotionClip turner() {
  crowd::LocomotionOptions o;
  o.turning = true;
  return crowd::analyze_locomotion(turning_walk(), "synthetic/walk-turn-left.bvh", "walk", o);
}

}  // namespace

TEST(Locomotion, ATurningClipLoopsInItsOwnHeadingAndMeasuresItsTurnRate) {
  const LocomotionClip t = turner();
  const int n = t.loop_last - t.loop_first;
  EXPECT_EQ(n % 30, 0) << "loop [" << t.loop_first << ", " << t.loop_last << "] is not whole 1 s cycles";
  EXPECT_LT(t.loop_error_cm, 1e-6);  // the ends match once turned into their own heading
  EXPECT_NEAR(t.turn_deg, kTurnDegS * n / 30.0, 1e-6);
  EXPECT_NEAR(t.turn_rate_deg_s(), kTurnDegS, 1e-6);
  EXPECT_NEAR(t.speed, 1.0, 1e-6);  // along the arc, not the chord
  EXPECT_NEAR(t.facing_offset_deg, 0.0, 1e-6);
  // Its own turn over the loop, relative to the middle: -half the loop's turn at its start.
  EXPECT_NEAR(t.turn_at(0.0), -0.5 * t.turn_deg, 1e-9);
  EXPECT_NEAR(t.turn_at(0.5 * t.loop_seconds()), 0.0, 1e-9);
  EXPECT_NEAR(t.turn_at(t.loop_seconds() + 0.25), t.turn_at(0.25), 1e-9);  // looped

  // Not told it turns: matched in the world's frame, no turn.
  const LocomotionClip plain = crowd::analyze_locomotion(turning_walk(), "synthetic/walk.bvh", "walk");
  EXPECT_EQ(plain.turn_deg, 0.0);
  EXPECT_EQ(plain.turn_at(0.3), 0.0);
  EXPECT_GT(plain.loop_error_cm, 1.0);
}

TEST(FullBody, ATurningClipOnAPathThatTurnsAlikeFacesAlongThePathAllTheWay) {
  const LocomotionClip t = turner();
  Character c;
  c.id = 21;
  c.heading_offset_deg = t.facing_offset_deg;
  const double omega = kTurnDegS * kPi / 180, r = 1.0 / omega;  // 1 m/s, turning as the clip does
  for (int k = 0; k < 240; ++k) {
    const double a = omega * k / kFps;
    c.path.push_back({-r + r * std::cos(a), r * std::sin(a)});
    c.time.push_back(k / kFps);
  }
  const auto worst_facing_error = [&](const LocomotionClip& clip) {
    crowd::FullBodyOptions o;
    o.clean_feet = false;
    const motion::Clip body = crowd::synthesize_full_body(c, kFps, clip, o);
    double worst = 0;
    for (int k = 0; k < body.frame_count(); ++k) {
      const crowd::Vec2 tg = crowd::path_tangent(c, k);
      const Vec3 f = hips_forward(globals_at(body, k));
      worst = std::max(worst, std::fabs(std::remainder(std::atan2(f.z, f.x) - std::atan2(tg.y, tg.x), 2 * kPi)));
    }
    return worst * 180 / kPi;
  };
  EXPECT_LT(worst_facing_error(t), 0.1);  // the clip's own turn is taken out: the tangent alone turns the body
  LocomotionClip kept = t;  // its own turn left in: the body turns twice, off by up to half the loop's turn
  kept.turn_deg = 0;
  EXPECT_GT(worst_facing_error(kept), 10.0);
}

TEST(FullBody, ClipPhaseShiftsTheClipTimeOfEveryPoint) {
  const LocomotionClip w = walker();
  Character c = straight(40, 1.0, 0);
  c.start_frame = 12;
  const std::vector<double> base = crowd::clip_times(c, kFps, w);
  c.clip_phase_s = 0.375;
  const std::vector<double> shifted = crowd::clip_times(c, kFps, w);
  ASSERT_EQ(base.size(), shifted.size());
  for (std::size_t k = 0; k < base.size(); ++k) EXPECT_NEAR(shifted[k], base[k] + 0.375, 1e-12) << k;
}

TEST(Locomotion, DatasetNamesGiveContentStyleGaitAndTurn) {
  const crowd::DatasetName n = crowd::parse_dataset_name("dataset-2_walk-turn-left_active_017.bvh");
  EXPECT_EQ(n.content, "walk-turn-left");
  EXPECT_EQ(n.style, "active");
  EXPECT_EQ(n.id, "017");
  EXPECT_TRUE(crowd::parse_dataset_name("walk.bvh").content.empty());
  EXPECT_TRUE(crowd::parse_dataset_name("dataset-1_walk_normal_001.txt").content.empty());
  EXPECT_EQ(crowd::locomotion_gait("walk"), "walk");
  EXPECT_EQ(crowd::locomotion_gait("walk-turn-left"), "walk");
  EXPECT_EQ(crowd::locomotion_gait("run"), "run");
  EXPECT_EQ(crowd::locomotion_gait("dash"), "dash");
  EXPECT_EQ(crowd::locomotion_gait("bow"), "");
  EXPECT_EQ(crowd::locomotion_gait("walkabout"), "");
  EXPECT_TRUE(crowd::content_turns("walk-turn-right"));
  EXPECT_FALSE(crowd::content_turns("walk-left"));
}

// A region's gait (the Racing Track's low ceiling): where the blend's
// weight is 1 the body is the other clip's, placed as that clip alone would
// be (its own play rate and facing offset); where it is 0, the character's
// own clip; in between, a blend of the two placed poses.
TEST(FullBody, AGaitBlendPlaysTheOtherClipWhereItsWeightIsOne) {
  const LocomotionClip a = walker(), b = walker(true);
  ASSERT_TRUE(crowd::same_joints(a.clip.skeleton, b.clip.skeleton));
  Character c = straight(90, 1.0, 30.0);
  c.heading_offset_deg = a.facing_offset_deg;
  crowd::GaitBlend blend{&b, std::vector<double>(90, 0.0)};
  for (int k = 45; k < 90; ++k) blend.weight[k] = 1;
  crowd::FullBodyOptions o;
  o.clean_feet = false;
  const motion::Clip mixed = crowd::synthesize_full_body(c, kFps, a, o, nullptr, &blend);
  const motion::Clip alone_a = crowd::synthesize_full_body(c, kFps, a, o);
  Character cb = c;
  cb.heading_offset_deg = b.facing_offset_deg;
  const motion::Clip alone_b = crowd::synthesize_full_body(cb, kFps, b, o);
  ASSERT_EQ(mixed.frame_count(), 90);
  for (int k = 0; k < 90; ++k) {
    const motion::Clip& want = k < 45 ? alone_a : alone_b;
    const auto g = globals_at(mixed, k), h = globals_at(want, k);
    for (int j = 0; j < mixed.joint_count(); ++j)
      EXPECT_NEAR(motion::norm(g[j].translation - h[j].translation), 0, 1e-6) << "frame " << k << " joint " << j;
  }
  // The backwards walk faces the other way: the blend turned the hips round.
  EXPECT_LT(motion::dot(hips_forward(globals_at(mixed, 80)), hips_forward(globals_at(alone_a, 80))), -0.9);

  crowd::GaitBlend short_blend{&b, std::vector<double>(10, 1.0)};
  EXPECT_THROW(crowd::synthesize_full_body(c, kFps, a, o, nullptr, &short_blend), troupe::base::Error);
}

TEST(FullBody, RegionWeightsAreOneInsideAndEaseOutOverTheRamp) {
  const Character c = straight(100, 3.0, 0.0);  // 0.1 m a frame along x
  crowd::Region r;
  r.polygon = {{4, -1}, {6, -1}, {6, 1}, {4, 1}};
  r.ramp = 1.0;
  const std::vector<double> w = crowd::region_weights(c, r);
  EXPECT_DOUBLE_EQ(w[50], 1.0);   // x = 5
  EXPECT_DOUBLE_EQ(w[20], 0.0);   // x = 2, 2 m out
  EXPECT_NEAR(w[35], 0.5, 1e-9);  // x = 3.5, half the ramp out: smoothstep(0.5)
  EXPECT_GT(w[38], w[36]);        // rising towards the region
}
