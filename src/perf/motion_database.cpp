// Loading motion databases (motion_database.h; the format's constants are
// in database_file.h, the writer in database_build.cpp).
#include "perf/motion_database.h"

#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include "base/binary_io.h"
#include "base/checksum.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"
#include "motion/bvh.h"
#include "perf/database_file.h"

namespace troupe::perf {

MotionDatabase load_database(const std::string& path) {
  const std::string file = base::read_file(path);
  auto fail = [&](const std::string& what) -> base::ParseError { return base::ParseError(path, 0, what); };
  constexpr std::size_t kHeader = detail::kDatabaseHeaderSize;
  if (file.size() < kHeader || std::memcmp(file.data(), detail::kDatabaseMagic, 8) != 0)
    throw fail("not a troupe motion database (expected the TROUPEDB header; build one with 'troupe perf build-db')");
  base::BinaryReader header(std::string_view(file).substr(8, kHeader - 8), path);
  const auto version = header.get<std::uint32_t>();
  const auto bom = header.get<std::uint32_t>();
  const auto size = header.get<std::uint64_t>();
  const auto sum = header.get<std::uint64_t>();
  if (bom != detail::kByteOrderMark) throw fail("written on a machine of the other byte order");
  if (version != kDatabaseVersion)
    throw fail("format version " + std::to_string(version) + ", expected " + std::to_string(kDatabaseVersion) +
               " (rebuild it with 'troupe perf build-db')");
  if (size != file.size() - kHeader)
    throw fail("truncated or padded: the header says " + std::to_string(size) + " payload bytes, the file has " +
               std::to_string(file.size() - kHeader));
  const char* payload = file.data() + kHeader;
  if (base::checksum64(payload, size) != sum) throw fail("checksum mismatch: the file is damaged");

  // Sections.
  std::string_view meta, skel, queries, inputs, outputs, index;
  bool have_index = false;
  base::BinaryReader sections(std::string_view(payload, size), path);
  while (sections.remaining() > 0) {
    if (sections.remaining() < 12) throw fail("damaged section table");
    const auto tag = sections.get<std::uint32_t>();
    const auto len = sections.get<std::uint64_t>();
    if (len > sections.remaining()) throw fail("a section runs past the end of the file");
    const std::string_view body = sections.get_bytes(len);
    switch (tag) {
      case detail::kMeta: meta = body; break;
      case detail::kSkeleton: skel = body; break;
      case detail::kQueries: queries = body; break;
      case detail::kInputs: inputs = body; break;
      case detail::kOutputs: outputs = body; break;
      case detail::kIndex: index = body; have_index = true; break;
      default: break;  // unknown sections of later minor versions are skipped
    }
  }
  if (meta.empty() || skel.empty() || !have_index) throw fail("missing sections (expected META, SKEL, KNNI)");

  MotionDatabase db;
  nlohmann::json j;
  std::string pelvis_name, knn_backend;
  int output_dim = 0;
  try {
    j = base::parse_json_strict(meta, path + " (metadata)");
    db.layout = parse_layout_json(j.at("layout").dump(), path + " (layout)");
    db.space.sites = db.layout.size();
    db.space.weights.c = j.at("weights").get<std::array<double, kFeatureTypes>>();
    db.space.sigma = j.at("sigma").get<std::array<double, kFeatureTypes>>();
    for (const auto& r : j.at("reference"))
      db.space.reference.push_back({r.at(0).get<double>(), r.at(1).get<double>(), r.at(2).get<double>(), r.at(3).get<double>()});
    db.space.input_position_scale = j.at("input_position_scale").get<double>();
    db.frame_time = j.at("frame_time").get<double>();
    db.frames = j.at("frames").get<std::int64_t>();
    knn_backend = j.at("knn_backend").get<std::string>();
    pelvis_name = j.at("pelvis_joint").get<std::string>();
    output_dim = j.at("output_dim").get<int>();
    for (const auto& c : j.at("clips"))
      db.clips.push_back({c.at("name").get<std::string>(), c.at("first").get<std::int64_t>(),
                          c.at("count").get<std::int64_t>(), c.at("mirrored").get<bool>()});
    if (j.at("query_dim").get<int>() != db.space.query_dim()) throw fail("query dimension does not match the weights");
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("damaged metadata: ") + e.what());
  }
  if (static_cast<int>(db.space.reference.size()) != db.space.sites) throw fail("damaged metadata: reference count");
  const motion::Clip cal = motion::parse_bvh(skel, path + " (skeleton)");
  if (cal.frame_count() != 1) throw fail("the skeleton section must hold one calibration frame");
  db.skeleton = cal.skeleton;
  db.calibration_pose.rotations.assign(cal.pose(0).rotations.begin(), cal.pose(0).rotations.end());
  db.calibration_pose.translations.assign(cal.pose(0).translations.begin(), cal.pose(0).translations.end());
  try {
    db.site_joints = db.layout.joint_indices(db.skeleton);
  } catch (const base::Error& e) {
    throw fail(std::string("damaged metadata: ") + e.what());
  }
  db.pelvis = pelvis_joint(db.skeleton);
  db.pelvis_site = site_on_joint(db.site_joints, db.pelvis);
  if (db.pelvis < 0 || db.skeleton.joint(db.pelvis).name != pelvis_name)
    throw fail("damaged metadata: the pelvis joint is '" + pelvis_name + "', the skeleton's is '" +
               (db.pelvis < 0 ? std::string("none") : db.skeleton.joint(db.pelvis).name) + "'");
  if (output_dim != db.output_dim())
    throw fail("damaged metadata: output width " + std::to_string(output_dim) + ", the layout and skeleton give " +
               std::to_string(db.output_dim()));

  auto load_floats = [&](std::string_view bytes, std::int64_t width, std::vector<float>& out, const char* what) {
    const auto expected = static_cast<std::uint64_t>(db.frames) * static_cast<std::uint64_t>(width) * sizeof(float);
    if (bytes.size() != expected)
      throw fail(std::string(what) + " section has " + std::to_string(bytes.size()) + " bytes, expected " +
                 std::to_string(expected));
    out.resize(bytes.size() / sizeof(float));
    std::memcpy(out.data(), bytes.data(), bytes.size());
  };
  load_floats(queries, db.space.query_dim(), db.queries, "query");
  load_floats(inputs, db.space.input_dim(), db.inputs, "input");
  load_floats(outputs, db.output_dim(), db.outputs, "output");
  try {
    db.knn_backend = parse_knn_backend(knn_backend);
    db.index = make_knn_index(db.knn_backend);
    db.index->restore(index, db.queries.data(), db.frames, db.space.query_dim());
  } catch (const base::Error& e) {
    throw fail(std::string("k-NN index: ") + e.what());
  }
  return db;
}

}  // namespace troupe::perf
