// Building, saving and loading the motion database; damaged files are
// refused with a clear reason.
#include <gtest/gtest.h>

#include <fstream>

#include "base/error.h"
#include "base/file_io.h"
#include "perf/database_build.h"
#include "perf/motion_database.h"
#include "test_support.h"

using namespace troupe;

namespace {

std::vector<std::string> three_clips() {
  const std::string d = test::data_dir() + "/mocap/bandai1/";
  return {d + "dataset-1_walk_normal_001.bvh", d + "dataset-1_run_normal_001.bvh", d + "dataset-1_bow_normal_001.bvh"};
}

void expect_refused(const std::string& path, const std::string& reason) {
  try {
    perf::load_database(path);
    FAIL() << "expected the damaged database to be refused (" << reason << ")";
  } catch (const troupe::base::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(MotionDatabase, BuildSaveLoadRoundTrip) {
  TROUPE_REQUIRE_DATA();
  perf::DatabaseBuildOptions o;
  o.knn_backend = perf::KnnBackend::scan;
  const perf::MotionDatabase db = perf::build_database(three_clips(), perf::default_layout(), o);
  ASSERT_EQ(db.clips.size(), 3u);
  EXPECT_EQ(db.space.query_dim(), 5 * (3 + 4));  // default weights: position and orientation
  EXPECT_EQ(db.space.input_dim(), 35);
  EXPECT_EQ(db.output_dim(), 88);
  // Every frame of every clip is in the database.
  std::int64_t frames = 0;
  for (const auto& c : db.clips) frames += c.count;
  EXPECT_EQ(frames, db.frames);
  EXPECT_EQ(db.frames, 195 + 24 + 138) << "walk, run and bow clips";
  // Every stored quaternion is unit and in the w ≥ 0 hemisphere.
  for (std::int64_t i = 0; i < db.frames; i += 17)
    for (int j = 0; j < 22; ++j) {
      const float* q = db.output(i) + 4 * j;
      EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-5);
      EXPECT_GE(q[0], 0.0f);
    }
  // A database frame's own query finds itself first.
  perf::Neighbor nb[8];
  ASSERT_EQ(db.index->query(db.query(100), 8, nb), 8);
  EXPECT_EQ(nb[0].index, 100);
  EXPECT_FLOAT_EQ(nb[0].distance2, 0.0f);

  test::ScratchDir dir("db");
  const std::string path = dir.file("three.db");
  perf::save_database(db, path);
  const perf::MotionDatabase back = perf::load_database(path);
  EXPECT_EQ(back.frames, db.frames);
  EXPECT_EQ(back.queries, db.queries);
  EXPECT_EQ(back.inputs, db.inputs);
  EXPECT_EQ(back.outputs, db.outputs);
  EXPECT_EQ(back.layout.names(), db.layout.names());
  EXPECT_EQ(back.site_joints, db.site_joints);
  EXPECT_EQ(back.space.sigma, db.space.sigma);
  EXPECT_EQ(back.clips.size(), 3u);
  EXPECT_EQ(back.clips[1].name, "dataset-1_run_normal_001.bvh");
  EXPECT_EQ(back.skeleton.joint_count(), 22);
  ASSERT_EQ(back.index->query(back.query(100), 8, nb), 8);
  EXPECT_EQ(nb[0].index, 100);
}

TEST(MotionDatabase, DamagedFilesAreRefused) {
  TROUPE_REQUIRE_DATA();
  perf::DatabaseBuildOptions o;
  o.knn_backend = perf::KnnBackend::scan;
  const perf::MotionDatabase db =
      perf::build_database(std::vector<std::string>{three_clips()[0]}, perf::default_layout(), o);
  test::ScratchDir dir("dbbad");
  const std::string good = dir.file("good.db");
  perf::save_database(db, good);
  const std::string bytes = troupe::base::read_file(good);

  auto write = [&](const std::string& name, const std::string& content) {
    const std::string p = dir.file(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  expect_refused(write("flipped.db", flipped), "checksum mismatch");
  expect_refused(write("truncated.db", bytes.substr(0, bytes.size() - 100)), "truncated");
  expect_refused(write("empty.db", ""), "not a troupe motion database");
  std::string wrong_magic = bytes;
  wrong_magic[0] = 'X';
  expect_refused(write("magic.db", wrong_magic), "not a troupe motion database");
  std::string wrong_version = bytes;
  wrong_version[8] = 99;
  expect_refused(write("version.db", wrong_version), "format version 99");
  expect_refused(dir.file("missing.db"), "cannot open");
}

TEST(MotionDatabase, RefusesClipsOfAnotherSkeletonOrMissingJoints) {
  TROUPE_REQUIRE_DATA();
  perf::SensorLayout layout = perf::default_layout();
  layout.sites[1].joint = "Wing_L";
  try {
    perf::build_database(std::vector<std::string>{three_clips()[0]}, layout, {});
    FAIL();
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("Wing_L"), std::string::npos) << e.what();
  }
}

TEST(MotionDatabase, MissingJointErrorNamesTheJointTheSensorAndTheClip) {
  TROUPE_REQUIRE_DATA();
  perf::SensorLayout layout = perf::default_layout().subset({"hand_l", "ankle_r"});
  layout.sites[0].joint = "Wing_L";
  try {
    perf::build_database(std::vector<std::string>{three_clips()[0]}, layout, {});
    FAIL();
  } catch (const troupe::base::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no joint Wing_L (sensor hand_l)"), std::string::npos) << what;
    EXPECT_NE(what.find("dataset-1_walk_normal_001.bvh"), std::string::npos) << what;
  }
}
