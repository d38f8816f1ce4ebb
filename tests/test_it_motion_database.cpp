// Building, saving and loading the motion database; damaged files are
// refused with a clear reason.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "base/checksum.h"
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

namespace {

// The sections of a database file by tag ("META", "QURY", …), and the file
// put back together with a valid header, so a test can damage one section
// and reach the checks behind the checksum.
struct Sections {
  std::string head;  // magic, version, byte-order mark
  std::vector<std::pair<std::string, std::string>> list;

  explicit Sections(const std::string& file) : head(file.substr(0, 16)) {
    for (std::size_t o = 32; o + 12 <= file.size();) {
      std::uint64_t len;
      std::memcpy(&len, file.data() + o + 4, 8);
      list.emplace_back(file.substr(o, 4), file.substr(o + 12, len));
      o += 12 + len;
    }
  }
  std::string& operator[](const std::string& tag) {
    for (auto& [t, body] : list)
      if (t == tag) return body;
    throw std::runtime_error("no section " + tag);
  }
  std::string file() const {
    std::string payload;
    for (const auto& [t, body] : list) {
      const std::uint64_t len = body.size();
      payload += t + std::string(reinterpret_cast<const char*>(&len), 8) + body;
    }
    const std::uint64_t size = payload.size(), sum = troupe::base::checksum64(payload.data(), payload.size());
    return head + std::string(reinterpret_cast<const char*>(&size), 8) +
           std::string(reinterpret_cast<const char*>(&sum), 8) + payload;
  }
};

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

TEST(MotionDatabase, DamageBehindTheChecksumIsRefusedNamingTheFieldOrSection) {
  TROUPE_REQUIRE_DATA();
  perf::DatabaseBuildOptions o;
  o.knn_backend = perf::KnnBackend::hnsw;
  const perf::MotionDatabase db =
      perf::build_database(std::vector<std::string>{three_clips()[1]}, perf::default_layout(), o);
  test::ScratchDir dir("dbsections");
  const std::string good = dir.file("good.db");
  perf::save_database(db, good);
  const Sections sections(troupe::base::read_file(good));
  const std::string meta = Sections(sections)["META"];
  const std::string frames = "\"frames\":" + std::to_string(db.frames);
  auto with_meta = [&](const std::string& name, const std::string& m) {
    Sections s = sections;
    s["META"] = m;
    const std::string p = dir.file(name);
    std::ofstream(p, std::ios::binary) << s.file();
    return p;
  };
  expect_refused(with_meta("frames.db", replaced(meta, frames, "\"frames\":4611686018427387904")),
                 "damaged metadata: frames: expected a whole number from 0 to 100000000");
  expect_refused(with_meta("frame_time.db", replaced(meta, "\"frame_time\":", "\"frame_time\":-1,\"x\":")),
                 "frame_time: expected a number");
  expect_refused(with_meta("reference.db", replaced(meta, "\"reference\":[[", "\"reference\":[[7,")),
                 "damaged metadata: reference: expected an array of 4 numbers");
  expect_refused(with_meta("clips.db", replaced(meta, "\"first\":0", "\"first\":-5")), "damaged metadata: first");
  expect_refused(with_meta("layout.db", replaced(meta, "\"layout\":", "\"layout\":[],\"y\":")), "(layout)");
  for (const std::string& m : {replaced(meta, "\"layout\":", "\"layout\":[],\"y\":"), std::string("[1, 2]")}) {
    try {
      perf::load_database(with_meta("typed.db", m));
    } catch (const troupe::base::Error& e) {
      EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
    }
  }

  Sections nan_floats = sections;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_floats["OUTP"].data() + 4 * 10, &nan, 4);
  std::ofstream(dir.file("nan.db"), std::ios::binary) << nan_floats.file();
  expect_refused(dir.file("nan.db"), "output section: value 10 of frame 0 is not finite");

  Sections bad_index = sections;
  std::string& knn = bad_index["KNNI"];
  for (std::size_t k = knn.size() / 2; k < knn.size(); k += 7) knn[k] = static_cast<char>(knn[k] ^ 0x5a);
  std::ofstream(dir.file("knn.db"), std::ios::binary) << bad_index.file();
  expect_refused(dir.file("knn.db"), "k-NN index: knn hnsw");
}

TEST(MotionDatabase, HugeFloatsBehindTheChecksumAreRefused) {
  TROUPE_REQUIRE_DATA();
  perf::DatabaseBuildOptions o;
  o.knn_backend = perf::KnnBackend::scan;
  const perf::MotionDatabase db =
      perf::build_database(std::vector<std::string>{three_clips()[1]}, perf::default_layout(), o);
  test::ScratchDir dir("dbhuge");
  perf::save_database(db, dir.file("good.db"));
  Sections s(troupe::base::read_file(dir.file("good.db")));
  const float huge = 3e38f;
  std::memcpy(s["INPT"].data() + 4 * 36, &huge, 4);
  std::ofstream(dir.file("huge.db"), std::ios::binary) << s.file();
  expect_refused(dir.file("huge.db"), "input section: value 36 of frame 1 is beyond ±1e9");
}

TEST(MotionDatabase, MetadataNestedDeepIsRefused) {
  TROUPE_REQUIRE_DATA();
  perf::DatabaseBuildOptions o;
  o.knn_backend = perf::KnnBackend::scan;
  const perf::MotionDatabase db =
      perf::build_database(std::vector<std::string>{three_clips()[1]}, perf::default_layout(), o);
  test::ScratchDir dir("dbdeep");
  perf::save_database(db, dir.file("good.db"));
  Sections s(troupe::base::read_file(dir.file("good.db")));
  s["META"] = std::string(100000, '[') + std::string(100000, ']');
  std::ofstream(dir.file("deep.db"), std::ios::binary) << s.file();
  expect_refused(dir.file("deep.db"), "nested deeper than 256");
}
