// Loading motion databases (motion_database.h; the format's constants are
// in database_file.h, the writer in database_build.cpp).
#include "perf/motion_database.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include "base/binary_io.h"
#include "base/checksum.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/json_read.h"
#include "base/text.h"
#include "motion/bvh.h"
#include "perf/database_file.h"

namespace troupe::perf {

namespace {
constexpr std::int64_t kMaxDatabaseFrames = 100'000'000;  // over 900 hours at 30 fps
}  // namespace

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
      case detail::kMeta:
        meta = body;
        break;
      case detail::kSkeleton:
        skel = body;
        break;
      case detail::kQueries:
        queries = body;
        break;
      case detail::kInputs:
        inputs = body;
        break;
      case detail::kOutputs:
        outputs = body;
        break;
      case detail::kIndex:
        index = body;
        have_index = true;
        break;
      default:
        break;  // unknown sections of later minor versions are skipped
    }
  }
  if (meta.empty() || skel.empty() || !have_index) throw fail("missing sections (expected META, SKEL, KNNI)");

  MotionDatabase db;
  nlohmann::json j;
  std::string pelvis_name, knn_backend;
  int output_dim = 0;
  // Every field is read by name, so a damaged one is named: "damaged
  // metadata: frames: expected a whole number from 0 to 100000000".
  std::string field;
  auto bad = [&](const std::string& what) { return fail("damaged metadata: " + field + ": " + what); };
  auto member = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    field = key;
    if (!o.is_object()) throw fail("damaged metadata: expected a JSON object");
    const auto it = o.find(key);
    if (it == o.end()) throw bad("missing");
    return *it;
  };
  auto shortest = [](double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
  };
  auto number = [&](const nlohmann::json& v, double lo, double hi) {
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo || v.get<double>() > hi)
      throw bad("expected a number from " + shortest(lo) + " to " + shortest(hi) + ", got " +
                base::escape_control(v.dump(-1, ' ', true).substr(0, 40)));
    return v.get<double>();
  };
  auto whole = [&](const nlohmann::json& v, std::int64_t lo, std::int64_t hi) {
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi ||
        (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)))
      throw bad("expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                base::escape_control(v.dump(-1, ' ', true).substr(0, 40)));
    return v.get<std::int64_t>();
  };
  auto text = [&](const nlohmann::json& v) {
    if (!v.is_string()) throw bad("expected a string");
    return v.get<std::string>();
  };
  auto numbers = [&](const nlohmann::json& v, std::size_t n, double lo, double hi) {
    if (!v.is_array() || v.size() != n) throw bad("expected an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& x : v) out.push_back(number(x, lo, hi));
    return out;
  };
  {
    j = base::parse_json_strict(meta, path + " (metadata)");
    db.layout = parse_layout_json(member(j, "layout").dump(-1, ' ', true), path + " (layout)");
    db.space.sites = db.layout.size();
    const auto w = numbers(member(j, "weights"), kFeatureTypes, 0, 1e6);
    const auto sg = numbers(member(j, "sigma"), kFeatureTypes, 0, 1e12);
    for (int t = 0; t < kFeatureTypes; ++t) db.space.weights.c[t] = w[t], db.space.sigma[t] = sg[t];
    const auto& refs = member(j, "reference");
    if (!refs.is_array()) throw bad("expected an array of quaternions");
    for (const auto& r : refs) {
      const auto q = numbers(r, 4, -1, 1);
      db.space.reference.push_back({q[0], q[1], q[2], q[3]});
    }
    db.space.input_position_scale = number(member(j, "input_position_scale"), 1e-9, 1e9);
    db.frame_time = number(member(j, "frame_time"), motion::kMinBvhFrameTime, motion::kMaxBvhFrameTime);
    db.frames = whole(member(j, "frames"), 0, kMaxDatabaseFrames);
    knn_backend = text(member(j, "knn_backend"));
    pelvis_name = text(member(j, "pelvis_joint"));
    output_dim = static_cast<int>(whole(member(j, "output_dim"), 0, 1'000'000));
    const auto& clips = member(j, "clips");
    if (!clips.is_array()) throw bad("expected an array of clips");
    for (std::size_t k = 0; k < clips.size(); ++k) {
      const auto& c = clips[k];
      DatabaseClip clip;
      clip.name = text(member(c, "name"));
      clip.first = whole(member(c, "first"), 0, db.frames);
      clip.count = whole(member(c, "count"), 0, db.frames - clip.first);
      const auto& m = member(c, "mirrored");
      if (!m.is_boolean()) throw bad("expected true or false");
      clip.mirrored = m.get<bool>();
      db.clips.push_back(std::move(clip));
    }
    field = "query_dim";
    if (whole(member(j, "query_dim"), 0, 1'000'000) != db.space.query_dim())
      throw fail("query dimension does not match the weights");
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
    // Far beyond any feature, model input or quaternion; near enough that distances between them stay finite.
    constexpr float kMaxValue = 1e9f;
    for (std::size_t k = 0; k < out.size(); ++k)
      if (!(std::fabs(out[k]) <= kMaxValue))
        throw fail(std::string(what) + " section: value " + std::to_string(k) + " of frame " +
                   std::to_string(k / static_cast<std::size_t>(std::max<std::int64_t>(width, 1))) +
                   (std::isfinite(out[k]) ? " is beyond ±1e9" : " is not finite"));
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
  } catch (const std::runtime_error& e) {  // from a k-NN library
    throw fail(std::string("k-NN index: ") + e.what());
  }
  return db;
}

}  // namespace troupe::perf
