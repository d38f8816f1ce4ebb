#include "perf/motion_database.h"
#include "base/json_read.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "base/checksum.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"
#include "motion/fk.h"
#include "motion/mirror.h"
#include "motion/quat.h"
#include "perf/body_frame.h"
#include "perf/t_pose.h"

namespace troupe::perf {

using motion::Quat;
using motion::Vec3;

void pose_to_output(const motion::Skeleton& skeleton, int pelvis_joint, int anchor_joint, bool pelvis_position,
                    double position_scale, const motion::PoseRef& pose, const std::vector<motion::Transform>& globals,
                    float* y) {
  const motion::Transform& pelvis = globals[static_cast<std::size_t>(pelvis_joint)];
  const motion::Transform& anchor = globals[static_cast<std::size_t>(anchor_joint)];
  const BodyFrame body = body_frame(anchor.translation, anchor.rotation);
  const int J = skeleton.joint_count();
  if (pelvis_position) {
    const Vec3 p = body.to_body(pelvis.translation) * position_scale;
    y[4 * J + 0] = static_cast<float>(p.x);
    y[4 * J + 1] = static_cast<float>(p.y);
    y[4 * J + 2] = static_cast<float>(p.z);
  }
  for (int j = 0; j < J; ++j) {
    Quat q = j == pelvis_joint ? body.to_body(pelvis.rotation) : pose.rotations[j];
    if (q.w < 0) q = -q;
    y[4 * j + 0] = static_cast<float>(q.w);
    y[4 * j + 1] = static_cast<float>(q.x);
    y[4 * j + 2] = static_cast<float>(q.y);
    y[4 * j + 3] = static_cast<float>(q.z);
  }
}

void site_transforms(const std::vector<int>& site_joints, const std::vector<motion::Transform>& globals,
                     motion::Transform* out) {
  for (std::size_t i = 0; i < site_joints.size(); ++i) out[i] = globals[static_cast<std::size_t>(site_joints[i])];
}

namespace {

constexpr int kSkipFrames = 2;  // leading frames of a clip without complete derivatives

// Kinematics of every frame of one clip (#F·#n).
std::vector<SiteKinematics> clip_kinematics(const motion::Clip& clip, const std::vector<int>& site_joints,
                                            std::vector<std::vector<motion::Transform>>* globals_out) {
  const int n = static_cast<int>(site_joints.size());
  KinematicsTracker tracker;
  tracker.reset(n);
  std::vector<SiteKinematics> out(static_cast<std::size_t>(clip.frame_count()) * static_cast<std::size_t>(n));
  std::vector<motion::Transform> sites(static_cast<std::size_t>(n));
  globals_out->resize(static_cast<std::size_t>(clip.frame_count()));
  for (int f = 0; f < clip.frame_count(); ++f) {
    auto& g = (*globals_out)[static_cast<std::size_t>(f)];
    g = motion::forward_kinematics(clip.skeleton, clip.pose(f));
    site_transforms(site_joints, g, sites.data());
    tracker.update(sites.data(), clip.frame_time, out.data() + static_cast<std::size_t>(f) * static_cast<std::size_t>(n));
  }
  // The first two frames lack complete backward differences: they take the
  // derivatives of the first frame that has them (their own p and q).
  if (clip.frame_count() > kSkipFrames)
    for (int f = 0; f < kSkipFrames; ++f)
      for (int i = 0; i < n; ++i) {
        SiteKinematics& k = out[static_cast<std::size_t>(f * n + i)];
        const SiteKinematics& full = out[static_cast<std::size_t>(kSkipFrames * n + i)];
        k.v = full.v;
        k.w = full.w;
        k.a = full.a;
        k.e = full.e;
      }
  return out;
}

bool same_skeleton(const motion::Skeleton& a, const motion::Skeleton& b) {
  if (a.joint_count() != b.joint_count()) return false;
  for (int j = 0; j < a.joint_count(); ++j)
    if (a.joint(j).name != b.joint(j).name || a.joint(j).parent != b.joint(j).parent) return false;
  return true;
}

}  // namespace

MotionDatabase build_database(const std::vector<std::string>& files, const SensorLayout& layout,
                              const DatabaseBuildOptions& options) {
  if (files.empty()) throw base::Error("build database: no BVH files given");
  std::vector<motion::Clip> clips;
  std::vector<std::string> names;
  clips.reserve(files.size());
  for (const auto& f : files) {
    clips.push_back(motion::read_bvh_file(f));
    const auto slash = f.find_last_of('/');
    names.push_back(slash == std::string::npos ? f : f.substr(slash + 1));
  }
  return build_database(clips, names, layout, options);
}

MotionDatabase build_database(const std::vector<motion::Clip>& input_clips, const std::vector<std::string>& names,
                              const SensorLayout& layout, const DatabaseBuildOptions& options) {
  if (input_clips.empty()) throw base::Error("build database: no clips given");
  MotionDatabase db;
  db.skeleton = input_clips.front().skeleton;
  db.frame_time = input_clips.front().frame_time;
  db.layout = layout;
  try {
    db.site_joints = layout.joint_indices(db.skeleton);
  } catch (const base::Error& e) {
    throw base::Error("build database: " + std::string(e.what()) + " (skeleton of " + names.front() + ")");
  }
  const int n = layout.size();
  const int J = db.skeleton.joint_count();
  db.pelvis = pelvis_joint(db.skeleton);
  db.pelvis_site = site_on_joint(db.site_joints, db.pelvis);
  const int pelvis = db.pelvis;
  for (std::size_t c = 0; c < input_clips.size(); ++c)
    if (!same_skeleton(input_clips[c].skeleton, db.skeleton))
      throw base::Error("build database: clip " + names[c] + " has another skeleton than " + names[0]);
  const std::size_t cal = static_cast<std::size_t>(options.calibration_clip);
  if (cal >= input_clips.size() || input_clips[cal].frame_count() == 0)
    throw base::Error("build database: calibration clip " + std::to_string(options.calibration_clip) + " does not exist");
  {
    motion::Pose standing;
    standing.rotations.assign(input_clips[cal].pose(0).rotations, input_clips[cal].pose(0).rotations + J);
    standing.translations.assign(input_clips[cal].pose(0).translations, input_clips[cal].pose(0).translations + J);
    // Arms: sensor sites (not the pelvis) whose limb chain starts above the pelvis.
    const auto g = motion::forward_kinematics(db.skeleton, standing.ref());
    std::vector<int> hands;
    for (std::size_t i = 0; i < db.site_joints.size(); ++i) {
      if (db.site_joints[i] == pelvis) continue;
      const int mid = db.skeleton.joint(db.site_joints[i]).parent;
      const int upper = mid >= 0 ? db.skeleton.joint(mid).parent : -1;
      if (upper >= 0 && g[static_cast<std::size_t>(upper)].translation.y > g[static_cast<std::size_t>(pelvis)].translation.y)
        hands.push_back(db.site_joints[i]);
    }
    db.calibration_pose = make_t_pose(db.skeleton, standing, hands);
  }

  // Pass 1: kinematics and outputs of every usable frame.
  std::vector<SiteKinematics> kin;
  std::vector<float> outputs;
  const int total = static_cast<int>(input_clips.size()) * (options.mirror ? 2 : 1);
  int done = 0;
  motion::MirrorMap mirror_map;
  if (options.mirror) mirror_map = motion::mirror_map(db.skeleton, &input_clips.front());
  for (std::size_t c = 0; c < input_clips.size(); ++c) {
    for (int m = 0; m < (options.mirror ? 2 : 1); ++m) {
      const motion::Clip clip = m == 0 ? input_clips[c] : motion::mirror(input_clips[c], mirror_map);
      ++done;
      if (options.progress) options.progress(done, total);
      if (clip.frame_count() == 0) continue;
      std::vector<std::vector<motion::Transform>> globals;
      const auto k = clip_kinematics(clip, db.site_joints, &globals);
      DatabaseClip entry{names[c] + (m ? " (mirrored)" : ""), db.frames, clip.frame_count(), m == 1};
      std::vector<float> y(static_cast<std::size_t>(db.output_dim()));
      for (int f = 0; f < clip.frame_count(); ++f) {
        kin.insert(kin.end(), k.begin() + static_cast<long>(f) * n, k.begin() + static_cast<long>(f + 1) * n);
        pose_to_output(db.skeleton, pelvis, db.site_joints[0], !db.has_pelvis_sensor(), db.space.input_position_scale,
                       clip.pose(f), globals[static_cast<std::size_t>(f)], y.data());
        outputs.insert(outputs.end(), y.begin(), y.end());
      }
      db.frames += entry.count;
      db.clips.push_back(std::move(entry));
    }
  }
  if (db.frames == 0) throw base::Error("build database: the clips have no frames");

  // Feature space: per-site hemisphere references (normalised mean
  // orientation) and per-type RMS spread about the mean.
  FeatureSpace& space = db.space;
  space.sites = n;
  space.weights = options.weights;
  space.reference.assign(static_cast<std::size_t>(n), Quat{0, 0, 0, 0});
  for (std::int64_t i = 0; i < db.frames; ++i)
    for (int s = 0; s < n; ++s) {
      const Quat& q = kin[static_cast<std::size_t>(i * n + s)].q;
      Quat& r = space.reference[static_cast<std::size_t>(s)];
      r = r + (motion::dot(q, r) < 0 ? -q : q);
    }
  for (auto& r : space.reference) r = motion::normalized(r);
  {
    std::array<double, kFeatureTypes> sum{}, sum2{};
    std::array<double, kFeatureTypes> count{};
    for (std::int64_t i = 0; i < db.frames; ++i)
      for (int s = 0; s < n; ++s) {
        const SiteKinematics& k = kin[static_cast<std::size_t>(i * n + s)];
        const Quat q = motion::align_hemisphere(k.q, space.reference[static_cast<std::size_t>(s)]);
        const double qv[4] = {q.w, q.x, q.y, q.z};
        const Vec3* vecs[5] = {&k.p, &k.v, &k.w, &k.a, &k.e};
        const int types[5] = {kPosition, kVelocity, kAngularVelocity, kAcceleration, kAngularAcceleration};
        for (int t = 0; t < 5; ++t)
          for (int c = 0; c < 3; ++c) {
            const double v = (*vecs[t])[c];
            sum[static_cast<std::size_t>(types[t])] += v;
            sum2[static_cast<std::size_t>(types[t])] += v * v;
            count[static_cast<std::size_t>(types[t])] += 1;
          }
        for (double v : qv) {
          sum[kOrientation] += v;
          sum2[kOrientation] += v * v;
          count[kOrientation] += 1;
        }
      }
    // Spread about the per-type mean (positions: about the body-frame mean).
    for (int t = 0; t < kFeatureTypes; ++t) {
      const auto u = static_cast<std::size_t>(t);
      const double mean = sum[u] / count[u];
      const double var = sum2[u] / count[u] - mean * mean;
      space.sigma[u] = var > 1e-12 ? std::sqrt(var) : 1.0;
    }
  }

  // Pass 2: query and input vectors.
  const int D = space.query_dim();
  const int dx = space.input_dim();
  db.queries.resize(static_cast<std::size_t>(db.frames) * static_cast<std::size_t>(D));
  db.inputs.resize(static_cast<std::size_t>(db.frames) * static_cast<std::size_t>(dx));
  std::vector<double> x(static_cast<std::size_t>(dx));
  for (std::int64_t i = 0; i < db.frames; ++i) {
    const SiteKinematics* k = kin.data() + i * n;
    space.query(k, db.queries.data() + i * D);
    space.input(k, x.data());
    for (int d = 0; d < dx; ++d) db.inputs[static_cast<std::size_t>(i * dx + d)] = static_cast<float>(x[static_cast<std::size_t>(d)]);
  }
  db.outputs = std::move(outputs);

  db.knn_backend = options.knn_backend.empty() ? std::string(default_knn_index()) : options.knn_backend;
  db.index = make_knn_index(db.knn_backend);
  db.index->build(db.queries.data(), db.frames, D, {});
  return db;
}

// ---------------------------------------------------------------------------
// File format.

namespace {

constexpr char kMagic[8] = {'T', 'R', 'O', 'U', 'P', 'E', 'D', 'B'};
constexpr std::uint32_t kByteOrderMark = 0x01020304;
constexpr std::int64_t kMaxDatabaseFrames = 100'000'000;  // over 900 hours at 30 fps

enum Section : std::uint32_t {
  kMeta = 0x4154454d,      // "META"
  kSkeleton = 0x4c454b53,  // "SKEL"
  kQueries = 0x59525551,   // "QURY"
  kInputs = 0x54504e49,    // "INPT"
  kOutputs = 0x5054554f,   // "OUTP"
  kIndex = 0x494e4e4b,     // "KNNI"
};

template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void put_section(std::string& out, std::uint32_t tag, const void* data, std::size_t size) {
  put(out, tag);
  put(out, static_cast<std::uint64_t>(size));
  out.append(static_cast<const char*>(data), size);
}

nlohmann::json meta_json(const MotionDatabase& db) {
  nlohmann::json j;
  j["layout"] = nlohmann::json::parse(layout_to_json(db.layout));
  j["weights"] = db.space.weights.c;
  j["sigma"] = db.space.sigma;
  nlohmann::json refs = nlohmann::json::array();
  for (const auto& q : db.space.reference) refs.push_back({q.w, q.x, q.y, q.z});
  j["reference"] = refs;
  j["input_position_scale"] = db.space.input_position_scale;
  j["frame_time"] = db.frame_time;
  j["frames"] = db.frames;
  j["query_dim"] = db.space.query_dim();
  j["knn_backend"] = db.knn_backend;
  j["pelvis_joint"] = db.skeleton.joint(db.pelvis).name;
  j["output_dim"] = db.output_dim();
  nlohmann::json clips = nlohmann::json::array();
  for (const auto& c : db.clips) clips.push_back({{"name", c.name}, {"first", c.first}, {"count", c.count}, {"mirrored", c.mirrored}});
  j["clips"] = clips;
  return j;
}

}  // namespace

void save_database(const MotionDatabase& db, const std::string& path) {
  std::string payload;
  const std::string meta = meta_json(db).dump();
  put_section(payload, kMeta, meta.data(), meta.size());
  motion::Clip cal;
  cal.skeleton = db.skeleton;
  cal.frame_time = db.frame_time;
  cal.append(db.calibration_pose.ref());
  const std::string skel = motion::write_bvh(cal);
  put_section(payload, kSkeleton, skel.data(), skel.size());
  put_section(payload, kQueries, db.queries.data(), db.queries.size() * sizeof(float));
  put_section(payload, kInputs, db.inputs.data(), db.inputs.size() * sizeof(float));
  put_section(payload, kOutputs, db.outputs.data(), db.outputs.size() * sizeof(float));
  const std::string index = db.index ? db.index->serialize() : std::string();
  put_section(payload, kIndex, index.data(), index.size());

  std::string file(kMagic, sizeof kMagic);
  put(file, kDatabaseVersion);
  put(file, kByteOrderMark);
  put(file, static_cast<std::uint64_t>(payload.size()));
  put(file, base::checksum64(payload.data(), payload.size()));
  file += payload;
  base::write_file_atomic(path, file);
}

MotionDatabase load_database(const std::string& path) {
  const std::string file = base::read_file(path);
  auto fail = [&](const std::string& what) -> base::ParseError { return base::ParseError(path, 0, what); };
  constexpr std::size_t kHeader = 8 + 4 + 4 + 8 + 8;
  if (file.size() < kHeader || std::memcmp(file.data(), kMagic, 8) != 0)
    throw fail("not a troupe motion database (expected the TROUPEDB header; build one with 'troupe perf build-db')");
  std::uint32_t version, bom;
  std::uint64_t size, sum;
  std::memcpy(&version, file.data() + 8, 4);
  std::memcpy(&bom, file.data() + 12, 4);
  std::memcpy(&size, file.data() + 16, 8);
  std::memcpy(&sum, file.data() + 24, 8);
  if (bom != kByteOrderMark) throw fail("written on a machine of the other byte order");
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
  for (std::size_t o = 0; o < size;) {
    if (size - o < 12) throw fail("damaged section table");
    std::uint32_t tag;
    std::uint64_t len;
    std::memcpy(&tag, payload + o, 4);
    std::memcpy(&len, payload + o + 4, 8);
    o += 12;
    if (len > size - o) throw fail("a section runs past the end of the file");
    const std::string_view body(payload + o, len);
    o += len;
    switch (tag) {
      case kMeta: meta = body; break;
      case kSkeleton: skel = body; break;
      case kQueries: queries = body; break;
      case kInputs: inputs = body; break;
      case kOutputs: outputs = body; break;
      case kIndex: index = body; have_index = true; break;
      default: break;  // unknown sections of later minor versions are skipped
    }
  }
  if (meta.empty() || skel.empty() || !have_index) throw fail("missing sections (expected META, SKEL, KNNI)");

  MotionDatabase db;
  nlohmann::json j;
  std::string pelvis_name;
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
    db.knn_backend = text(member(j, "knn_backend"));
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
  db.calibration_pose.rotations.assign(cal.pose(0).rotations, cal.pose(0).rotations + cal.joint_count());
  db.calibration_pose.translations.assign(cal.pose(0).translations, cal.pose(0).translations + cal.joint_count());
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
