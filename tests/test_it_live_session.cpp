// A live session fed VMC datagrams of a held-out clip's synthetic trackers,
// in process, on the session's own clock: calibration from the T-pose hold,
// the map assigned from it, and the faults of a real network (loss,
// jitter and reordering, a tracker silent for 2 s, 1,000 malformed
// datagrams, a sender that restarts) never stopping it or making a pose
// that is not finite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "live/faulty_link.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "perf/body_frame.h"
#include "perf/database_build.h"
#include "perf/synthesis.h"
#include "perf_live/live_session.h"
#include "perf_live/tracker_send.h"
#include "test_support.h"
#include "test_support_perf.h"

using namespace troupe;

namespace {

const perf::MotionDatabase& small_db() { return test::small_perf_db(); }

// The held-out walk acted by a performer who faces +Z of the room during
// the T-pose (as VR play spaces assume), 1.5 s of hold first (`po`'s
// heading, place and hold are set here; the rest is the caller's).
// With mounting_frames the performer then holds the mounting pose that long.
perf::SynthesizedPerformance performance(const perf::MotionDatabase& db, perf::PerformerOptions po = {}) {
  const motion::Clip clip = test::held_out_walk();
  po.calibration_frames = 45;
  const auto g = motion::forward_kinematics(db.skeleton, db.calibration_pose.ref());
  const motion::Quat h = perf::heading_of(g[static_cast<std::size_t>(perf::pelvis_joint(db.skeleton))].rotation);
  const motion::Vec3 fwd = motion::rotate(h, {0, 0, 1});
  po.heading_deg = -std::atan2(fwd.x, fwd.z) * 180 / 3.14159265358979;
  po.room_offset = {40, 0, 120};
  return perf::synthesize_performance(clip, db.layout, db.calibration_pose, po, db.units_per_metre());
}

struct Faults {
  double loss = 0, jitter_s = 0;
  double silent_from_s = -1, silent_to_s = -1;  // hand_r sends nothing
  int malformed = 0;                            // garbage datagrams spread over the run
  double restart_at_s = -1;                     // the sender's clock starts again from 0
};

struct Played {
  long steps = 0, posed = 0, not_finite = 0;
  double hand_error_cm = 0;  // mean, pelvis-relative, running frames outside the silence
  long compared = 0;
};

// Sends the performance at 120 Hz through the faults into `session`.
Played play(perf_live::LiveSession& session, const perf::SynthesizedPerformance& perf, const Faults& f) {
  const auto& db = small_db();
  std::vector<std::string> serials;
  for (const auto& n : perf.stream.names) serials.push_back("LHR-" + n);
  live::FaultyLink link(f.loss, f.jitter_s, 11);
  std::mt19937 rng(5);
  std::vector<perf::SensorSample> samples(serials.size());
  std::vector<std::byte> datagram;
  const int hand_r = perf.stream.find("hand_r");
  const int hand_l_joint = db.skeleton.find("Hand_L"), pelvis = perf::pelvis_joint(db.skeleton);
  const double end = perf.stream.times.back();
  const long ticks = static_cast<long>(end * 120);
  const long garbage_every = f.malformed > 0 ? std::max(1L, ticks / f.malformed) : 0;
  Played run;
  for (long k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) / 120;
    perf::sample_stream_at(perf.stream, t, samples);
    if (t >= f.silent_from_s && t < f.silent_to_s) samples[static_cast<std::size_t>(hand_r)].valid = false;
    const double sender_t = f.restart_at_s >= 0 && t >= f.restart_at_s ? t - f.restart_at_s : t;
    link.push(perf_live::tracker_bundle(serials, samples, sender_t, 100, perf_live::TrackerAddress::vmc_tracker), t);
    if (garbage_every > 0 && k % garbage_every == 0) {
      std::vector<std::byte> junk(4 * (1 + rng() % 64));
      for (auto& b : junk) b = static_cast<std::byte>(rng() & 0xff);
      session.receive(junk, t);
    }
    bool due = false;
    while (link.pop_due(t, datagram)) due = session.receive(datagram, t) || due;
    if (!due) continue;
    ++run.steps;
    if (session.step(t)) ++run.posed;
    const motion::Pose& p = session.pose();
    bool finite = true;
    for (const auto& q : p.rotations) finite = finite && motion::is_finite(q);
    for (const auto& v : p.translations) finite = finite && std::isfinite(v.x + v.y + v.z);
    run.not_finite += !finite;
    if (session.state() == perf_live::LiveState::running && session.posed() && t > 2.0 &&
        !(t >= f.silent_from_s - 0.1 && t < f.silent_to_s + 1.0)) {
      const int frame = std::min(perf.truth.frame_count() - 1, static_cast<int>(std::lround(t * 30)));
      const auto g = motion::forward_kinematics(db.skeleton, p.ref());
      const auto gt = motion::forward_kinematics(perf.truth.skeleton, perf.truth.pose(frame));
      const auto rel = [&](const std::vector<motion::Transform>& x) {
        return x[static_cast<std::size_t>(hand_l_joint)].translation - x[static_cast<std::size_t>(pelvis)].translation;
      };
      run.hand_error_cm += motion::distance(rel(g), rel(gt));
      ++run.compared;
    }
  }
  if (run.compared > 0) run.hand_error_cm /= static_cast<double>(run.compared);
  return run;
}

perf_live::TrackerMap serial_map(const perf::MotionDatabase& db) {
  perf_live::TrackerMap m;
  for (int k = 0; k < db.layout.size(); ++k)
    m.sensor_of["LHR-" + db.layout.sites[static_cast<std::size_t>(k)].name] = k;
  return m;
}

}  // namespace

TEST(LiveSession, CalibratesFromTheHoldAndFollowsTheTrackers) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const auto perf = performance(db);
  perf_live::LiveSession session(db, {}, {}, serial_map(db));
  EXPECT_EQ(session.state(), perf_live::LiveState::waiting);
  const Played run = play(session, perf, {});
  EXPECT_EQ(session.counts().calibrations, 1);
  EXPECT_EQ(session.state(), perf_live::LiveState::running);
  EXPECT_EQ(run.not_finite, 0);
  EXPECT_GT(run.posed, 100);
  EXPECT_EQ(session.counts().malformed_packets, 0);
  EXPECT_EQ(session.counts().held_frames, 0);
  ASSERT_GT(run.compared, 100);
  EXPECT_LT(run.hand_error_cm, 12.0) << "mean hand error relative to the pelvis";
}

TEST(LiveSession, WithoutAMapTheTPoseAssignsTheTrackers) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const auto perf = performance(db);
  perf_live::LiveSession session(db, {}, {}, std::nullopt);
  const Played run = play(session, perf, {});
  ASSERT_TRUE(session.map_assigned());
  EXPECT_EQ(session.map().sensor_of, serial_map(db).sensor_of);
  EXPECT_EQ(session.counts().calibrations, 1);
  EXPECT_GT(run.posed, 100);
  EXPECT_EQ(run.not_finite, 0);
}

TEST(LiveSession, NetworkFaultsNeverStopTheSession) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const auto perf = performance(db);
  perf_live::LiveSession session(db, {}, {}, serial_map(db));
  Faults f;
  f.loss = 0.1;
  f.jitter_s = 0.02;
  f.silent_from_s = 3.0;
  f.silent_to_s = 5.0;
  f.malformed = 1000;
  f.restart_at_s = 6.0;
  ASSERT_GT(perf.stream.times.back(), 7.0);
  const Played run = play(session, perf, f);
  EXPECT_EQ(run.not_finite, 0);
  EXPECT_EQ(session.counts().calibrations, 1);
  EXPECT_EQ(session.state(), perf_live::LiveState::running);
  EXPECT_GE(session.counts().malformed_packets, 950);  // a few random datagrams may happen to be OSC
  EXPECT_GT(session.counts().held_frames, 0);          // the silent hand: bridged, then held
  EXPECT_GT(session.trackers().counts().stale, 0);     // the jitter reordered some
  EXPECT_GT(run.posed, run.steps / 2);
  ASSERT_GT(run.compared, 100);
  EXPECT_LT(run.hand_error_cm, 15.0) << "mean hand error relative to the pelvis, outside the silence";
}

TEST(LiveSession, CalibratesAgainWhenAsked) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const auto perf = performance(db);
  perf_live::LiveOptions o;
  o.calibrate_after_s = 0.5;  // before the hold ends, still or not
  perf_live::LiveSession session(db, {}, o, serial_map(db));
  play(session, perf, {});
  EXPECT_EQ(session.counts().calibrations, 1);
  session.request_calibration();
  const Played again = play(session, perf, {});  // the sender starts over (a restart): the hold comes first
  EXPECT_EQ(session.counts().calibrations, 2);
  EXPECT_EQ(again.not_finite, 0);
}

// The performer of the mounting tests: quiet trackers (lighthouse-like),
// strapped 3 cm off their joints, 1.5 s of T-pose then 1.5 s of the
// mounting pose.
perf::PerformerOptions strapped_performer() {
  perf::PerformerOptions po;
  po.position_noise_cm = 0.03;
  po.orientation_noise_deg = 0.05;
  po.mount_offset_cm = 3;
  po.mount_rotation_deg = 10;
  po.mounting_frames = 45;
  return po;
}

double worst_offset_error_cm(const perf::Calibration& cal, const perf::SynthesizedPerformance& perf) {
  double worst = 0;
  for (std::size_t i = 0; i < cal.mount_offset.size(); ++i)
    worst = std::max(worst, motion::distance(cal.mount_offset[i], perf.mount_offset[i]));
  return worst;
}

TEST(LiveSession, AStillMountingPoseAfterTheTPoseRefinesTheSensorsOffsets) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const auto perf = performance(db, strapped_performer());
  perf_live::LiveSession session(db, {}, {}, serial_map(db));
  const Played run = play(session, perf, {});
  EXPECT_EQ(session.counts().calibrations, 2) << session.last_problem();
  EXPECT_EQ(session.counts().mounting_calibrations, 1) << session.last_problem();
  ASSERT_NE(session.calibration(), nullptr);
  EXPECT_TRUE(session.calibration()->mounting);
  EXPECT_EQ(run.not_finite, 0);
  EXPECT_NE(perf_live::status_line(session, 20, 120, 0.1).find("live (T-pose + mounting)"), std::string::npos);
  // The same performance with the refinement off: the T-pose's offsets.
  perf_live::LiveOptions off;
  off.mounting = false;
  perf_live::LiveSession t_pose_only(db, {}, off, serial_map(db));
  play(t_pose_only, perf, {});
  EXPECT_EQ(t_pose_only.counts().calibrations, 1);
  ASSERT_NE(t_pose_only.calibration(), nullptr);
  const double refined = worst_offset_error_cm(*session.calibration(), perf);
  const double from_t_pose = worst_offset_error_cm(*t_pose_only.calibration(), perf);
  std::cout << "worst sensor offset error: T-pose " << from_t_pose << " cm, with the mounting pose " << refined
            << " cm\n";
  EXPECT_LT(refined, 0.3);
  EXPECT_GT(from_t_pose, 2 * refined);
}

TEST(LiveSession, AWalkAfterTheTPoseIsNotTakenForTheMountingPose) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  auto po = strapped_performer();
  po.mounting_frames = 0;
  const auto perf = performance(db, po);
  perf_live::LiveSession session(db, {}, {}, serial_map(db));
  play(session, perf, {});
  EXPECT_EQ(session.counts().calibrations, 1);
  EXPECT_EQ(session.counts().mounting_calibrations, 0);
  EXPECT_NE(perf_live::status_line(session, 20, 120, 0.1).find("live (T-pose)"), std::string::npos);
}
