// The live viewer's logic without a window: tracker bundles of a held-out
// performance fed as they would arrive; the session calibrates on the hold,
// then the figure moves, in centimetres whatever the database's units, and
// the camera follows it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gui/live_viewer.h"
#include "motion/units.h"
#include "perf/database_build.h"
#include "perf/synthesis.h"
#include "perf_live/tracker_send.h"
#include "test_support.h"
#include "test_support_perf.h"

using namespace troupe;

namespace {

struct Fed {
  int poses = 0;
  double height = 0, pelvis_travel_cm = 0;
  std::string status;
  bool finite = true;
  motion::Vec3 camera_target;
};

// Builds a database of the small set scaled by `scale` (1: centimetres), and
// feeds the held-out walk's trackers at 60 Hz.
Fed feed_walk(const test::ScratchDir& dir, double scale) {
  std::vector<motion::Clip> clips;
  std::vector<std::string> names;
  for (const std::string& f : test::small_perf_db_files()) {
    clips.push_back(motion::scaled(motion::read_bvh_file(f), scale));
    names.push_back(f);
  }
  perf::DatabaseBuildOptions bo;
  bo.knn_backend = perf::KnnBackend::scan;
  const perf::MotionDatabase db = perf::build_database(clips, names, perf::default_layout(), bo);
  const std::string path = dir.file("live-" + std::to_string(scale) + ".db");
  perf::save_database(db, path);

  gui::LiveViewerOptions o;
  o.db = path;
  o.listen = "";  // fed directly
  o.live.calibrate_after_s = 0;
  gui::LiveViewer v(o);
  perf::PerformerOptions po;
  po.calibration_frames = 45;
  const auto synth = perf::synthesize_performance(motion::scaled(test::held_out_walk(), scale), db.layout,
                                                  db.calibration_pose, po, db.units_per_metre());
  std::vector<perf::SensorSample> samples(static_cast<std::size_t>(synth.stream.sensor_count()));
  Fed out;
  out.height = v.figure_height();
  const auto pelvis = static_cast<std::size_t>(db.pelvis);
  motion::Vec3 first;
  for (int k = 0; k < 360; ++k) {  // 6 s at 60 Hz
    const double t = k / 60.0;
    perf::sample_stream_at(synth.stream, synth.stream.times.front() + t, samples);
    const auto bundle = perf_live::tracker_bundle(synth.stream.names, samples, t, db.units_per_metre(),
                                                  perf_live::TrackerAddress::vmc_tracker);
    if (v.feed(bundle, t)) {
      if (out.poses++ == 0) first = v.joints()[pelvis];
      for (const auto& p : v.joints()) out.finite = out.finite && motion::is_finite(p);
    }
    v.update_camera();
  }
  out.pelvis_travel_cm = std::hypot(v.joints()[pelvis].x - first.x, v.joints()[pelvis].z - first.z);
  out.status = v.status(6.0);
  out.camera_target = v.camera.target;
  EXPECT_NEAR(out.camera_target.x, v.joints()[pelvis].x, 1e-9);
  return out;
}

}  // namespace

TEST(LiveViewer, TrackersMoveTheFigureInCentimetresWhateverTheUnits) {
  TROUPE_REQUIRE_DATA();
  test::ScratchDir dir("live-viewer");
  const Fed cm = feed_walk(dir, 1.0), m = feed_walk(dir, 0.01);
  EXPECT_GT(cm.poses, 250);  // every bundle after the 0.75 s hold
  EXPECT_TRUE(cm.finite);
  EXPECT_GT(cm.height, 120);  // the shared skeleton's T-pose, about 1.4 m
  EXPECT_LT(cm.height, 200);
  EXPECT_GT(cm.pelvis_travel_cm, 100);  // the walk walks
  EXPECT_EQ(cm.status.rfind("live (T-pose) | ", 0), 0u) << cm.status;
  // The same in metres: drawn the same size, moving the same way.
  EXPECT_EQ(m.poses, cm.poses);
  EXPECT_NEAR(m.height, cm.height, 1e-6 * cm.height);
  EXPECT_NEAR(m.pelvis_travel_cm, cm.pelvis_travel_cm, 0.01 * cm.pelvis_travel_cm);
}
