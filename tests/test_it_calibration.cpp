// T-pose calibration recovers a mis-mounted, displaced, differently-sized
// synthetic performer (within 2° and 3 cm, the thesis's measured accuracy).
//
// Positions are compared in the body frame (relative to the pelvis, heading
// removed), which is what the reconstruction uses. Absolute positions carry
// an extra error that grows with the distance walked from the calibration
// spot: sensors strapped a few cm off their joints are, from one pose,
// indistinguishable from a slightly larger or smaller, slightly turned
// performer (here ~2% and ~1°). The test prints it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "base/error.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "perf/body_frame.h"
#include "perf/calibration.h"
#include "perf/database_build.h"
#include "perf/motion_database.h"
#include "perf/synthesis.h"
#include "perf/t_pose.h"
#include "test_support.h"

using namespace troupe;

namespace {

struct CalibrationErrors {
  double mean_deg = 0, max_deg = 0, mean_cm = 0, max_cm = 0;  // orientation; body-frame position
  double hold_cm = 0;                                         // absolute position, during the hold
  double absolute_mean_cm = 0;                                // absolute position, whole clip
};

// With po.mounting_frames > 0 the performer holds the mounting pose after
// the T-pose, and the calibration uses both holds.
CalibrationErrors calibrate_and_measure(const perf::PerformerOptions& po) {
  const motion::Clip clip = motion::read_bvh_file(test::data_dir() + "/mocap/bandai1/dataset-1_walk_normal_001.bvh");
  const motion::Clip cal_clip = motion::read_bvh_file(test::data_dir() + "/mocap/bandai1/dataset-1_bow_normal_001.bvh");
  motion::Pose standing;
  standing.rotations.assign(cal_clip.pose(0).rotations.begin(), cal_clip.pose(0).rotations.end());
  standing.translations.assign(cal_clip.pose(0).translations.begin(), cal_clip.pose(0).translations.end());
  const perf::SensorLayout layout = perf::default_layout();
  const auto joints = layout.joint_indices(clip.skeleton);
  const motion::Pose cal_pose = perf::make_t_pose(clip.skeleton, standing, {joints[1], joints[2]});
  const auto synth = perf::synthesize_performance(clip, layout, cal_pose, po, 100);

  const auto cal_globals = motion::forward_kinematics(clip.skeleton, cal_pose.ref());
  std::vector<motion::Transform> targets(joints.size());
  perf::site_transforms(joints, cal_globals, targets.data());
  perf::Calibration cal;
  if (po.mounting_frames > 0) {
    const motion::Pose mounting = perf::make_mounting_pose(clip.skeleton, cal_pose, joints);
    std::vector<motion::Transform> mounting_targets(joints.size());
    perf::site_transforms(joints, motion::forward_kinematics(clip.skeleton, mounting.ref()), mounting_targets.data());
    cal = perf::calibrate_with_mounting(synth.stream, {0, po.calibration_frames, targets},
                                        {po.calibration_frames, po.mounting_frames, mounting_targets}, 100);
    EXPECT_TRUE(cal.mounting);
    if (po.position_noise_cm == 0 && po.orientation_noise_deg == 0) {
      // Exact holds: the fit and every offset are the truth's.
      EXPECT_NEAR(cal.scale, po.scale, 1e-9);
      EXPECT_NEAR(motion::distance(cal.translation, po.room_offset), 0, 1e-7);
      for (std::size_t i = 0; i < joints.size(); ++i)
        EXPECT_NEAR(motion::distance(cal.mount_offset[i], synth.mount_offset[i]), 0, 1e-7) << i;
    }
  } else {
    cal = perf::calibrate(synth.stream, 0, po.calibration_frames, targets, 100);
  }
  EXPECT_NEAR(cal.scale, po.scale, 0.05);

  CalibrationErrors e;
  int count = 0;
  std::vector<perf::SensorSample> out(joints.size());
  for (int f = 0; f < po.calibration_frames; ++f) {
    EXPECT_TRUE(perf::apply_calibration(cal, synth.stream.frame(f), out));
    const auto g = motion::forward_kinematics(synth.truth.skeleton, synth.truth.pose(f));
    for (std::size_t i = 0; i < joints.size(); ++i)
      e.hold_cm =
          std::max(e.hold_cm, motion::distance(out[i].position, g[static_cast<std::size_t>(joints[i])].translation));
  }
  for (int f = po.calibration_frames + po.mounting_frames; f < synth.stream.frame_count(); ++f) {
    EXPECT_TRUE(perf::apply_calibration(cal, synth.stream.frame(f), out));
    const auto g = motion::forward_kinematics(synth.truth.skeleton, synth.truth.pose(f));
    const auto& tp = g[static_cast<std::size_t>(joints[0])];
    const perf::BodyFrame body_true = perf::body_frame(tp.translation, tp.rotation);
    const perf::BodyFrame body_cal = perf::body_frame(out[0].position, out[0].orientation);
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const auto& t = g[static_cast<std::size_t>(joints[i])];
      const double deg = motion::geodesic_angle(out[i].orientation, t.rotation) * 180 / 3.14159265358979323846;
      const double cm = motion::distance(body_cal.to_body(out[i].position), body_true.to_body(t.translation));
      e.absolute_mean_cm += motion::distance(out[i].position, t.translation);
      e.mean_deg += deg;
      e.mean_cm += cm;
      e.max_deg = std::max(e.max_deg, deg);
      e.max_cm = std::max(e.max_cm, cm);
      ++count;
    }
  }
  e.mean_deg /= count;
  e.mean_cm /= count;
  e.absolute_mean_cm /= count;
  std::cout << "scale " << cal.scale << " (true " << po.scale << "), absolute position error: during the hold max "
            << e.hold_cm << " cm, over the clip mean " << e.absolute_mean_cm << " cm\n";
  return e;
}

perf::PerformerOptions awkward_performer() {
  perf::PerformerOptions po;
  po.scale = 1.15;
  po.heading_deg = 73;
  po.room_offset = {250, 0, -140};
  po.mount_rotation_deg = 30;
  po.mount_offset_cm = 3;
  po.position_noise_cm = 0;
  po.orientation_noise_deg = 0;
  po.seed = 7;
  return po;
}

}  // namespace

TEST(Calibration, RecoversMisMountedDisplacedResizedPerformerExactlyWithoutNoise) {
  TROUPE_REQUIRE_DATA();
  const auto e = calibrate_and_measure(awkward_performer());
  std::cout << "no noise: orientation mean " << e.mean_deg << "° max " << e.max_deg << "°, position mean " << e.mean_cm
            << " cm max " << e.max_cm << " cm\n";
  EXPECT_LE(e.max_deg, 2.0);
  EXPECT_LE(e.max_cm, 3.0);
  EXPECT_LE(e.hold_cm, 3.0);
}

TEST(Calibration, WithinTwoDegreesAndThreeCentimetresUnderSensorNoise) {
  TROUPE_REQUIRE_DATA();
  auto po = awkward_performer();
  po.position_noise_cm = 0.5;
  po.orientation_noise_deg = 1.0;
  const auto e = calibrate_and_measure(po);
  std::cout << "noise 0.5 cm / 1°: orientation mean " << e.mean_deg << "° max " << e.max_deg << "°, position mean "
            << e.mean_cm << " cm max " << e.max_cm << " cm\n";
  EXPECT_LE(e.mean_deg, 2.0);
  EXPECT_LE(e.mean_cm, 3.0);
}

TEST(Calibration, AMountingHoldTellsTheOffsetsFromTheBodysFit) {
  TROUPE_REQUIRE_DATA();
  auto po = awkward_performer();
  const auto t_pose_only = calibrate_and_measure(po);
  po.mounting_frames = po.calibration_frames;
  const auto both = calibrate_and_measure(po);
  std::cout << "absolute position error over the clip: T-pose " << t_pose_only.absolute_mean_cm
            << " cm, T-pose and mounting pose " << both.absolute_mean_cm << " cm\n";
  // From one pose the 3 cm offsets leave the body's fit off by centimetres;
  // with the mounting pose nothing is left without noise.
  EXPECT_GT(t_pose_only.absolute_mean_cm, 0.5);
  EXPECT_LT(both.absolute_mean_cm, 1e-6);
  EXPECT_LT(both.max_deg, 1e-6);
}

TEST(Calibration, AMountingHoldStaysCloserUnderSensorNoise) {
  TROUPE_REQUIRE_DATA();
  // Over eight performers (seeds): the noise moves the two-hold fit too
  // (its size most), but less on average than the offsets move the
  // T-pose's.
  double t_pose_only = 0, both = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    auto po = awkward_performer();
    po.seed = seed;
    po.position_noise_cm = 0.5;
    po.orientation_noise_deg = 1.0;
    t_pose_only += calibrate_and_measure(po).absolute_mean_cm / 8;
    po.mounting_frames = po.calibration_frames;
    both += calibrate_and_measure(po).absolute_mean_cm / 8;
  }
  std::cout << "noise 0.5 cm / 1°, mean absolute position error over 8 performers: T-pose " << t_pose_only
            << " cm, with the mounting pose " << both << " cm\n";
  EXPECT_LT(both, 0.8 * t_pose_only);
}

TEST(Calibration, AHoldThatIsNotTheMountingPoseIsRefused) {
  TROUPE_REQUIRE_DATA();
  // The performer walks off after the T-pose instead of holding the
  // mounting pose: the walk's first frames do not fit it.
  const motion::Clip clip = motion::read_bvh_file(test::data_dir() + "/mocap/bandai1/dataset-1_walk_normal_001.bvh");
  const perf::SensorLayout layout = perf::default_layout();
  const auto joints = layout.joint_indices(clip.skeleton);
  motion::Pose standing;
  standing.rotations.assign(clip.pose(0).rotations.begin(), clip.pose(0).rotations.end());
  standing.translations.assign(clip.pose(0).translations.begin(), clip.pose(0).translations.end());
  const motion::Pose cal_pose = perf::make_t_pose(clip.skeleton, standing, {joints[1], joints[2]});
  perf::PerformerOptions po = awkward_performer();
  const auto synth = perf::synthesize_performance(clip, layout, cal_pose, po, 100);
  std::vector<motion::Transform> t_pose(joints.size()), mounting(joints.size());
  perf::site_transforms(joints, motion::forward_kinematics(clip.skeleton, cal_pose.ref()), t_pose.data());
  perf::site_transforms(
      joints,
      motion::forward_kinematics(clip.skeleton, perf::make_mounting_pose(clip.skeleton, cal_pose, joints).ref()),
      mounting.data());
  try {
    (void)perf::calibrate_with_mounting(synth.stream, {0, po.calibration_frames, t_pose},
                                        {po.calibration_frames, 10, mounting}, 100);
    ADD_FAILURE() << "a walk was taken for the mounting pose";
  } catch (const base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("was the mounting pose held?"), std::string::npos) << e.what();
  }
  // A performer who holds the mounting pose with the toes turned out 30°,
  // taken for one whose feet are not turned: the ankles' readings are 30°
  // off what that pose and the T-pose's mounting give.
  {
    auto po_m = awkward_performer();
    po_m.mounting_frames = 10;
    const auto held = perf::synthesize_performance(clip, layout, cal_pose, po_m, 100);
    motion::Pose feet_ahead = perf::make_mounting_pose(clip.skeleton, cal_pose, joints);
    for (const char* leg : {"UpperLeg_L", "UpperLeg_R"}) {
      const int j = clip.skeleton.find(leg);
      ASSERT_GE(j, 0) << leg;
      feet_ahead.rotations[static_cast<std::size_t>(j)] = cal_pose.rotations[static_cast<std::size_t>(j)];
    }
    std::vector<motion::Transform> other(joints.size());
    perf::site_transforms(joints, motion::forward_kinematics(clip.skeleton, feet_ahead.ref()), other.data());
    try {
      (void)perf::calibrate_with_mounting(held.stream, {0, po_m.calibration_frames, t_pose},
                                          {po_m.calibration_frames, 10, other}, 100);
      ADD_FAILURE() << "toes turned out 30° were taken for feet ahead";
    } catch (const base::Error& e) {
      EXPECT_NE(std::string(e.what()).find("is turned 30° from the mounting pose"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("ankle"), std::string::npos) << e.what();
    }
    // The same hold against the pose it is: accepted.
    EXPECT_TRUE(perf::calibrate_with_mounting(held.stream, {0, po_m.calibration_frames, t_pose},
                                              {po_m.calibration_frames, 10, mounting}, 100)
                    .mounting);
  }
  // Two holds of the same pose cannot tell the offsets apart.
  try {
    (void)perf::calibrate_with_mounting(synth.stream, {0, 15, t_pose}, {15, 15, t_pose}, 100);
    ADD_FAILURE() << "two T-poses were taken for a mounting calibration";
  } catch (const base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no sensor turns"), std::string::npos) << e.what();
  }
}
