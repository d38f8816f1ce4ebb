// The per-frame pipeline on real clips: invariance to where the performer
// stands, dropout handling, error cases, and no allocation per frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "base/error.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "perf/database_build.h"
#include "perf/evaluation.h"
#include "perf/features.h"
#include "perf/motion_database.h"
#include "perf/pipeline.h"
#include "perf/sensor_layout.h"
#include "perf/synthesis.h"
#include "perf/tracker_noise.h"
#include "test_support.h"
#include "test_support_perf.h"

// Counting allocator: the pipeline must not allocate per frame.
namespace {
std::atomic<long> g_allocations{0};
}
[[gnu::noinline]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Not inlined, so that GCC does not see new-expressions paired with free().
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace troupe;

namespace {

const perf::MotionDatabase& small_db() { return test::small_perf_db(); }

motion::Clip test_clip() { return test::held_out_walk(); }

perf::PerformerOptions clean_performer() {
  perf::PerformerOptions po;
  po.position_noise_cm = 0;
  po.orientation_noise_deg = 0;
  return po;
}

// The held-out walk by the clean performer, and its calibration.
struct CleanRun {
  perf::SynthesizedPerformance synth;
  perf::Calibration cal;
};
CleanRun clean_run(const perf::MotionDatabase& db) {
  const auto po = clean_performer();
  CleanRun r{perf::synthesize_performance(test_clip(), db.layout, db.calibration_pose, po, db.units_per_metre()), {}};
  r.cal = perf::calibrate_stream(db, r.synth.stream, po.calibration_frames);
  return r;
}

// The largest change (radians) of a local joint rotation below the pelvis,
// over every frame, when the same performance is given by a performer
// standing elsewhere in the room and facing another way.
double rotation_change_when_moved_in_the_room(const perf::MotionDatabase& db, const motion::Clip& clip) {
  perf::PerformerOptions a = clean_performer(), b = clean_performer();
  b.heading_deg = 125;
  b.room_offset = {-300, 0, 420};
  const auto ra = perf::reconstruct(
      db, perf::synthesize_performance(clip, db.layout, db.calibration_pose, a, db.units_per_metre()).stream,
      a.calibration_frames, {});
  const auto rb = perf::reconstruct(
      db, perf::synthesize_performance(clip, db.layout, db.calibration_pose, b, db.units_per_metre()).stream,
      b.calibration_frames, {});
  EXPECT_EQ(ra.clip.frame_count(), rb.clip.frame_count());
  double worst = 0;
  for (int f = 0; f < std::min(ra.clip.frame_count(), rb.clip.frame_count()); ++f)
    for (int j = 2; j < ra.clip.joint_count(); ++j)
      worst = std::max(worst, motion::geodesic_angle(ra.clip.rotation(f, j), rb.clip.rotation(f, j)));
  return worst;
}

// Every method runs the clean performance of `clip` without allocating,
// after 10 frames of warm-up.
void expect_no_allocation_per_frame(const perf::MotionDatabase& db, const motion::Clip& clip) {
  const auto po = clean_performer();
  const auto synth = perf::synthesize_performance(clip, db.layout, db.calibration_pose, po, db.units_per_metre());
  const perf::Calibration cal = perf::calibrate_stream(db, synth.stream, po.calibration_frames);
  for (const std::string method : {"kcca", "knn_blend", "local_pca", "local_linear", "global_linear", "ik"}) {
    perf::PipelineOptions o;
    o.method = perf::parse_method(method);
    perf::PerformancePipeline pipeline(db, cal, o);
    const double dt = synth.stream.times[1] - synth.stream.times[0];
    for (int f = po.calibration_frames; f < po.calibration_frames + 10; ++f) pipeline.run(synth.stream.frame(f), dt);
    const long before = g_allocations.load();
    for (int f = po.calibration_frames + 10; f < synth.stream.frame_count(); ++f)
      pipeline.run(synth.stream.frame(f), dt);
    EXPECT_EQ(g_allocations.load() - before, 0) << method;
  }
}

}  // namespace

TEST(Pipeline, FeaturesDoNotDependOnWhereThePerformerStandsOrFaces) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const motion::Clip clip = test_clip();
  EXPECT_LT(rotation_change_when_moved_in_the_room(db, clip), 1e-3) << "radians";
}

TEST(Pipeline, ReconstructsAHeldOutWalkBetterThanIkAlone) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const motion::Clip clip = test_clip();
  const auto po = clean_performer();
  const auto synth = perf::synthesize_performance(clip, db.layout, db.calibration_pose, po, db.units_per_metre());
  const motion::Clip truth = motion::slice(synth.truth, po.calibration_frames, synth.truth.frame_count());
  perf::PipelineOptions kcca, ik;
  ik.method = perf::Method::ik;
  const auto rk = perf::reconstruct(db, synth.stream, po.calibration_frames, kcca);
  const auto ri = perf::reconstruct(db, synth.stream, po.calibration_frames, ik);
  const auto mk = perf::evaluate(truth, rk.clip, db.site_joints, rk.frame_ms, db.units_per_metre());
  const auto mi = perf::evaluate(truth, ri.clip, db.site_joints, ri.frame_ms, db.units_per_metre());
  EXPECT_LT(mk.mjae_deg, mi.mjae_deg);
  EXPECT_LT(mk.mpjpe_cm, mi.mpjpe_cm);
  for (const auto& q : rk.clip.rotations) ASSERT_TRUE(motion::is_finite(q));
  // The limbs reach their sensors: exactly what IK pins them to. These
  // sensors are clean, the hold measures no noise, and the smoothing all but
  // opens (sensor_smoother.h, adapted_to_noise): the hands and ankles stay
  // within the calibration errors, as unsmoothed. With the settings for
  // noisy trackers kept (no adaptation) they lag in fast motion.
  const auto raw_options = [&] {
    perf::PipelineOptions o;
    o.smoothing.enabled = false;
    return o;
  }();
  perf::PipelineOptions fixed;
  fixed.smoothing.adapt_to_noise = false;
  const auto raw = perf::reconstruct(db, synth.stream, po.calibration_frames, raw_options);
  const auto fx = perf::reconstruct(db, synth.stream, po.calibration_frames, fixed);
  const auto mr = perf::evaluate(truth, raw.clip, db.site_joints, raw.frame_ms, db.units_per_metre());
  const auto mf = perf::evaluate(truth, fx.clip, db.site_joints, fx.frame_ms, db.units_per_metre());
  EXPECT_LT(mr.ee_cm, 3.0);
  EXPECT_LT(mk.ee_cm, 3.0);
  EXPECT_LT(mr.ee_cm, mf.ee_cm);
  EXPECT_LT(mk.ee_cm, mf.ee_cm);
  EXPECT_LT(mk.lag_ms, mf.lag_ms);
  EXPECT_LT(mf.ee_cm, 10.0);
}

TEST(Pipeline, QuietTrackersAreSmoothedLessAndNoisyOnesAsTuned) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const motion::Clip clip = test_clip();
  const auto run = [&](perf::TrackerNoise noise, bool adapt) {
    perf::PerformerOptions po;
    perf::apply_tracker_noise(noise, po);
    const auto synth = perf::synthesize_performance(clip, db.layout, db.calibration_pose, po, db.units_per_metre());
    perf::PipelineOptions o;
    o.smoothing.adapt_to_noise = adapt;
    const auto r = perf::reconstruct(db, synth.stream, po.calibration_frames, o);
    const motion::Clip truth = motion::slice(synth.truth, po.calibration_frames, synth.truth.frame_count());
    return perf::evaluate(truth, r.clip, db.site_joints, r.frame_ms, db.units_per_metre());
  };
  // Lighthouse-grade trackers: the hold measures ~0.03 cm, the smoothing opens.
  const auto quiet = run(perf::TrackerNoise::lighthouse, true),
             quiet_fixed = run(perf::TrackerNoise::lighthouse, false);
  EXPECT_LT(quiet.ee_cm, quiet_fixed.ee_cm - 1.0);
  EXPECT_LT(quiet.lag_ms, quiet_fixed.lag_ms / 3);
  EXPECT_LT(quiet.jitter / quiet.jitter_truth, 3.0);
  // The protocol's own 0.5 cm, 1°: within the dead band, exactly as tuned.
  const auto noisy = run(perf::TrackerNoise::noisy, true), noisy_fixed = run(perf::TrackerNoise::noisy, false);
  EXPECT_EQ(noisy.ee_cm, noisy_fixed.ee_cm);
  EXPECT_EQ(noisy.jitter, noisy_fixed.jitter);
}

TEST(Pipeline, LimbsEndAtTheirSensorsWhateverTheFilterDidToThePelvis) {
  TROUPE_REQUIRE_DATA();
  // The temporal filter and the pose smoothing move the pelvis off its
  // sensor before IK; the pelvis is put back first, so the hands and ankles
  // the IK puts on their sensors stay there (exact sensors, no smoothing of
  // them, so the targets are the truth's joints).
  const auto& db = small_db();
  const auto po = clean_performer();
  const auto [synth, cal] = clean_run(db);
  perf::PipelineOptions o;
  o.smoothing.enabled = false;
  ASSERT_TRUE(o.filter);
  ASSERT_TRUE(o.pose_smoothing.enabled);
  perf::PerformancePipeline pipeline(db, cal, o);
  const int pelvis = perf::pelvis_joint(db.skeleton);
  std::vector<double> misses;
  double pelvis_miss = 0;
  for (int f = po.calibration_frames; f < synth.stream.frame_count(); ++f) {
    ASSERT_TRUE(pipeline.run(synth.stream.frame(f), synth.stream.times[1] - synth.stream.times[0]).posed);
    const auto g = motion::forward_kinematics(db.skeleton, pipeline.pose().ref());
    for (std::size_t i = 0; i < db.site_joints.size(); ++i) {
      const double miss = motion::distance(g[static_cast<std::size_t>(db.site_joints[i])].translation,
                                           pipeline.sensor_targets()[i].translation);
      if (db.site_joints[i] == pelvis)
        pelvis_miss = std::max(pelvis_miss, miss);
      else
        misses.push_back(miss);
    }
  }
  std::sort(misses.begin(), misses.end());
  const double median = misses[misses.size() / 2];
  EXPECT_LT(pelvis_miss, 1e-9);
  // Reached exactly but where a target lies beyond the limb's soft reach.
  EXPECT_LT(median, 1e-6) << "the median hand or ankle is " << median << " cm off its sensor";
}

TEST(Pipeline, ShortDropoutsAreBridgedLongOnesHeldAndNaNNeverReachesThePose) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  auto po = clean_performer();
  auto synth = perf::synthesize_performance(test_clip(), db.layout, db.calibration_pose, po, db.units_per_metre());
  auto& s = synth.stream;
  const int n = s.sensor_count();
  // Frames 60-64: the left hand lost (bridged). Frames 100-139: the right
  // ankle lost (held after bridge_s, 0.5 s). Frame 150: NaN in the pelvis.
  for (int f = 60; f < 65; ++f) s.frame(f)[1].valid = false;
  for (int f = 100; f < 140; ++f) s.frame(f)[4].valid = false;
  s.frame(150)[0].position.x = NAN;
  const auto globals = motion::forward_kinematics(db.skeleton, db.calibration_pose.ref());
  std::vector<motion::Transform> targets(static_cast<std::size_t>(n));
  perf::site_transforms(db.site_joints, globals, targets.data());
  const perf::Calibration cal = perf::calibrate(s, 0, po.calibration_frames, targets, db.units_per_metre());
  perf::PerformancePipeline pipeline(db, cal, {});
  int bridged = 0, held = 0;
  for (int f = po.calibration_frames; f < s.frame_count(); ++f) {
    const perf::FrameReport r =
        pipeline.run(s.frame(f), s.times[static_cast<std::size_t>(f)] - s.times[static_cast<std::size_t>(f - 1)]);
    bridged += r.bridged;
    held += r.holding ? 1 : 0;
    for (const auto& q : pipeline.pose().rotations) ASSERT_TRUE(motion::is_finite(q)) << "frame " << f;
    for (const auto& t : pipeline.pose().translations) ASSERT_TRUE(motion::is_finite(t)) << "frame " << f;
    if (f >= 60 && f < 65) {
      EXPECT_TRUE(r.posed) << "short gap bridged at frame " << f;
    }
  }
  EXPECT_EQ(held, 40 - 15) << "a 40-frame loss: 15 frames bridged, then held";
  EXPECT_EQ(bridged, 5 + 15 + 1);
}

TEST(Pipeline, RefusesMismatchedInput) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  perf::Calibration three;
  three.mount_rotation.resize(3);
  three.mount_offset.resize(3);
  EXPECT_THROW(perf::PerformancePipeline(db, three, {}), troupe::base::Error);
  // Methods are resolved by name before a pipeline exists.
  try {
    (void)perf::parse_method("magic");
    FAIL();
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("kcca"), std::string::npos) << e.what();
  }
  // A stream whose sensors are not the layout's.
  perf::SensorStream s;
  s.names = {"pelvis", "hand_l"};
  s.times = {0, 0.1, 0.2};
  s.samples.resize(6);
  EXPECT_THROW(perf::reconstruct(db, s, 1, {}), troupe::base::Error);
}

TEST(Pipeline, AFrameOfAnotherSensorCountIsRefusedAndChangesNothing) {
  TROUPE_REQUIRE_DATA();
  const auto& db = small_db();
  const auto po = clean_performer();
  const auto [synth, cal] = clean_run(db);
  perf::PerformancePipeline pipeline(db, cal, {});
  const double dt = synth.stream.times[1] - synth.stream.times[0];
  const int f = po.calibration_frames;
  ASSERT_TRUE(pipeline.run(synth.stream.frame(f), dt).posed);
  const std::vector<motion::Quat> before = pipeline.pose().rotations;
  const auto frame = synth.stream.frame(f + 1);
  const perf::FrameReport shorter = pipeline.run(frame.first(frame.size() - 1), dt);
  EXPECT_TRUE(shorter.refused);
  EXPECT_FALSE(shorter.posed);
  std::vector<perf::SensorSample> longer(frame.begin(), frame.end());
  longer.push_back(longer.back());
  EXPECT_TRUE(pipeline.run(longer, dt).refused);
  ASSERT_EQ(pipeline.pose().rotations.size(), before.size());
  for (std::size_t j = 0; j < before.size(); ++j) {
    const motion::Quat& q = pipeline.pose().rotations[j];
    EXPECT_TRUE(q.w == before[j].w && q.x == before[j].x && q.y == before[j].y && q.z == before[j].z) << "joint " << j;
  }
  const perf::FrameReport next = pipeline.run(frame, dt);
  EXPECT_FALSE(next.refused);
  EXPECT_TRUE(next.posed);
}

TEST(Pipeline, NoAllocationPerFrameAfterWarmUp) {
  TROUPE_REQUIRE_DATA();
  expect_no_allocation_per_frame(small_db(), test_clip());
}

// Layouts without the pelvis sensor (only the hands): the same invariance,
// and no allocation per frame either.
TEST(Pipeline, WithoutAPelvisSensorInvariantToPlacementAndNoAllocationPerFrame) {
  TROUPE_REQUIRE_DATA();
  const std::string d = test::data_dir() + "/mocap/bandai1/";
  perf::DatabaseBuildOptions bo;
  bo.knn_backend = perf::KnnBackend::scan;
  const perf::MotionDatabase db = perf::build_database(
      std::vector<std::string>{d + "dataset-1_walk_normal_001.bvh", d + "dataset-1_walk_normal_002.bvh",
                               d + "dataset-1_run_normal_001.bvh", d + "dataset-1_bow_normal_001.bvh"},
      perf::default_layout().subset({"hand_l", "hand_r"}), bo);
  ASSERT_FALSE(db.has_pelvis_sensor());
  const motion::Clip clip = test_clip();
  EXPECT_LT(rotation_change_when_moved_in_the_room(db, clip), 1e-3) << "radians";
  expect_no_allocation_per_frame(db, clip);
}
