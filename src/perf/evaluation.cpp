#include "perf/evaluation.h"
#include "base/clock.h"
#include "base/math.h"
#include "base/stats.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "base/error.h"
#include "base/file_io.h"
#include "motion/bvh.h"
#include "motion/fk.h"
#include "motion/quat.h"
#include "motion/resample.h"
#include "perf/database_build.h"
#include "perf/t_pose.h"

namespace troupe::perf {

namespace fs = std::filesystem;
using motion::Vec3;

Calibration calibrate_stream(const MotionDatabase& db, const SensorStream& stream, int calibration_frames,
                             int mounting_frames) {
  const int n = db.layout.size();
  if (stream.sensor_count() != n)
    throw base::Error("reconstruct: the stream has " + std::to_string(stream.sensor_count()) +
                      " sensors, the database layout " + std::to_string(n));
  for (int i = 0; i < n; ++i)
    if (stream.names[static_cast<std::size_t>(i)] != db.layout.sites[static_cast<std::size_t>(i)].name)
      throw base::Error("reconstruct: sensor " + std::to_string(i + 1) + " of the stream is '" +
                        stream.names[static_cast<std::size_t>(i)] + "', the database layout expects '" +
                        db.layout.sites[static_cast<std::size_t>(i)].name + "'");
  if (mounting_frames < 0) throw base::Error("reconstruct: a mounting hold of a negative length");
  if (calibration_frames < 1 || calibration_frames + mounting_frames >= stream.frame_count())
    throw base::Error("reconstruct: the stream has " + std::to_string(stream.frame_count()) +
                      " frames, too few for a calibration hold of " +
                      std::to_string(calibration_frames + mounting_frames));
  // Calibration targets: the sensor joints in the calibration pose.
  const CalibrationHold t_pose{0, calibration_frames, hold_targets(db.skeleton, db.calibration_pose, db.site_joints)};
  if (mounting_frames == 0) return calibrate(stream, t_pose.first, t_pose.count, t_pose.targets, db.units_per_metre());
  const CalibrationHold mounting{
      calibration_frames, mounting_frames,
      hold_targets(db.skeleton, make_mounting_pose(db.skeleton, db.calibration_pose, db.site_joints), db.site_joints)};
  return calibrate_with_mounting(stream, t_pose, mounting, db.units_per_metre());
}

Reconstruction reconstruct(const MotionDatabase& db, const SensorStream& stream, int calibration_frames,
                           const PipelineOptions& options, int mounting_frames) {
  Reconstruction out;
  out.calibration = calibrate_stream(db, stream, calibration_frames, mounting_frames);
  PerformancePipeline pipeline(db, out.calibration, options);
  out.clip.skeleton = db.skeleton;
  out.clip.frame_time = stream.frame_count() > 1
                            ? (stream.times.back() - stream.times.front()) / (stream.frame_count() - 1)
                            : db.frame_time;
  const int start = calibration_frames + mounting_frames;
  out.frame_ms.reserve(static_cast<std::size_t>(stream.frame_count() - start));
  for (int f = start; f < stream.frame_count(); ++f) {
    const double dt = stream.times[static_cast<std::size_t>(f)] - stream.times[static_cast<std::size_t>(f - 1)];
    const auto t0 = std::chrono::steady_clock::now();
    const FrameReport r = pipeline.run(stream.frame(f), dt);
    const auto t1 = std::chrono::steady_clock::now();
    out.frame_ms.push_back(base::ms_between(t0, t1));
    if (!r.posed) ++out.held_frames;
    out.clip.append(pipeline.pose().ref());
  }
  return out;
}

namespace {

using base::percentile;

// Mean jerk magnitude (cm/s³) of #J joint positions over F frames: over all
// joints, and per joint into `per_joint` (#J).
double mean_jerk(const std::vector<Vec3>& p, std::size_t J, std::size_t F, double dt, std::vector<double>& per_joint) {
  per_joint.assign(J, 0);
  if (F < 4) return 0;
  for (std::size_t f = 3; f < F; ++f)
    for (std::size_t j = 0; j < J; ++j) {
      const Vec3 d = p[f * J + j] - p[(f - 1) * J + j] * 3.0 + p[(f - 2) * J + j] * 3.0 - p[(f - 3) * J + j];
      per_joint[j] += motion::norm(d);
    }
  const double scale = 1.0 / (static_cast<double>(F - 3) * dt * dt * dt);
  double sum = 0;
  for (double& v : per_joint) {
    v *= scale;
    sum += v;
  }
  return sum / static_cast<double>(J);
}

// How far the end effectors (the sites but the pelvis) trail their true
// place: the shift s ≥ 0 (frames, up to 0.5 s) that minimises the mean
// distance between the result at frame f and the truth at time f − s (the
// truth linear between its frames), to 0.01 frame: the whole frames first,
// then every 0.01 frame within one of the best; milliseconds. 0 without end
// effectors or with fewer than 4 frames. (A parabola through the whole
// frames' errors, as before, read lags below a frame as 0 or too short: the
// error is V-shaped about its minimum.)
double end_effector_lag_ms(const std::vector<Vec3>& pt, const std::vector<Vec3>& pr, const std::vector<int>& sites,
                           std::size_t pelvis, std::size_t J, std::size_t F, double dt) {
  std::vector<std::size_t> ee;
  for (const int s : sites)
    if (static_cast<std::size_t>(s) != pelvis) ee.push_back(static_cast<std::size_t>(s));
  if (ee.empty() || F < 4 || !(dt > 0)) return 0;
  const auto S = std::min<std::size_t>(F / 2, static_cast<std::size_t>(std::ceil(0.5 / dt)));
  // The error at a shift of s frames, over the same frames for every shift.
  const auto error = [&](double s) {
    const auto whole = static_cast<std::size_t>(std::floor(s));
    const double a = s - static_cast<double>(whole);
    double e = 0;
    for (std::size_t f = S + 1; f < F; ++f)
      for (const std::size_t j : ee) {
        const Vec3& t0 = pt[(f - whole) * J + j];
        const Vec3& t1 = pt[(f - whole - 1) * J + j];
        e += motion::distance(pr[f * J + j], t0 + (t1 - t0) * a);
      }
    return e;
  };
  std::size_t best = 0;
  double best_error = error(0);
  for (std::size_t s = 1; s <= S; ++s)
    if (const double e = error(static_cast<double>(s)); e < best_error) best = s, best_error = e;
  double shift = static_cast<double>(best);
  const int from = best > 0 ? -100 : 1, to = best < S ? 100 : -1;
  for (int k = from; k <= to; ++k) {
    const double s = static_cast<double>(best) + 0.01 * k;
    if (const double e = error(s); e < best_error) shift = s, best_error = e;
  }
  return shift * dt * 1000;
}

}  // namespace

Metrics evaluate(const motion::Clip& truth, const motion::Clip& result, const std::vector<int>& sites,
                 const std::vector<double>& frame_ms, double units_per_metre, std::vector<double>* frame_error) {
  if (!(units_per_metre > 0) || !std::isfinite(units_per_metre))
    throw base::Error("evaluate: units per metre must be a positive number");
  if (truth.joint_count() != result.joint_count() || truth.frame_count() != result.frame_count())
    throw base::Error("evaluate: truth has " + std::to_string(truth.frame_count()) + " frames of " +
                      std::to_string(truth.joint_count()) + " joints, the result " +
                      std::to_string(result.frame_count()) + " of " + std::to_string(result.joint_count()));
  Metrics m;
  const auto J = static_cast<std::size_t>(truth.joint_count());
  const auto F = static_cast<std::size_t>(truth.frame_count());
  m.frames = static_cast<int>(F);
  if (F == 0) return m;
  const double dt = truth.frame_time;
  const auto pt = motion::joint_positions(truth), pr = motion::joint_positions(result);
  // Root alignment on the skeleton's pelvis (whichever sensors there are).
  const auto pelvis = static_cast<std::size_t>(std::max(0, pelvis_joint(truth.skeleton)));
  std::size_t effectors = 0;  // sites that are not the pelvis
  for (const int s : sites) effectors += s == static_cast<int>(pelvis) ? 0 : 1;
  double angle = 0, pos = 0, vel = 0, ee = 0;
  std::size_t vel_count = 0;
  if (frame_error) frame_error->assign(F, 0);
  m.joint_angle_deg.assign(J, 0);
  for (std::size_t f = 0; f < F; ++f) {
    double frame_angle = 0;
    for (std::size_t j = 0; j < J; ++j) {
      const double angle_j = motion::geodesic_angle(truth.rotations[f * J + j], result.rotations[f * J + j]);
      frame_angle += angle_j;
      m.joint_angle_deg[j] += angle_j;
      const Vec3 a = pt[f * J + j] - pt[f * J + pelvis], b = pr[f * J + j] - pr[f * J + pelvis];
      pos += motion::distance(a, b);
      if (f > 0) {
        const Vec3 va = (pt[f * J + j] - pt[(f - 1) * J + j]) / dt, vb = (pr[f * J + j] - pr[(f - 1) * J + j]) / dt;
        vel += motion::distance(va, vb);
        ++vel_count;
      }
    }
    angle += frame_angle;
    if (frame_error) (*frame_error)[f] = frame_angle / static_cast<double>(J) * 180.0 / base::kPi;
    for (const int s : sites) {
      const auto j = static_cast<std::size_t>(s);
      if (j != pelvis) ee += motion::distance(pt[f * J + j], pr[f * J + j]);
    }
  }
  const double cm = 100 / units_per_metre;  // centimetres in one of the data's units
  m.mjae_deg = angle / static_cast<double>(F * J) * 180.0 / base::kPi;
  m.mpjpe_cm = pos / static_cast<double>(F * J) * cm;
  m.mpjve_cm_s = (vel_count ? vel / static_cast<double>(vel_count) : 0) * cm;
  m.ee_cm = (effectors > 0 ? ee / static_cast<double>(F * effectors) : 0) * cm;
  for (double& a : m.joint_angle_deg) a *= 180.0 / base::kPi / static_cast<double>(F);
  m.jitter = mean_jerk(pr, J, F, dt, m.joint_jitter) * cm;
  m.jitter_truth = mean_jerk(pt, J, F, dt, m.joint_jitter_truth) * cm;
  for (double& v : m.joint_jitter) v *= cm;
  for (double& v : m.joint_jitter_truth) v *= cm;
  m.lag_ms = end_effector_lag_ms(pt, pr, sites, pelvis, J, F, dt);
  m.jitter_ratio_clip_median = m.jitter_truth > 0 ? m.jitter / m.jitter_truth : 0;
  m.ms_median = percentile(frame_ms, 0.5);
  m.ms_p99 = percentile(frame_ms, 0.99);
  return m;
}

namespace {

// sum += w·v elementwise (sum sized to v on first use).
void add_weighted(std::vector<double>& sum, const std::vector<double>& v, double w) {
  if (sum.size() < v.size()) sum.resize(v.size(), 0);
  for (std::size_t i = 0; i < v.size(); ++i) sum[i] += w * v[i];
}

}  // namespace

void MetricsAccumulator::add(const Metrics& m, const std::vector<double>& frame_ms) {
  const double w = m.frames;
  sum_.frames += m.frames;
  sum_.mjae_deg += m.mjae_deg * w;
  sum_.mpjpe_cm += m.mpjpe_cm * w;
  sum_.mpjve_cm_s += m.mpjve_cm_s * w;
  sum_.jitter += m.jitter * w;
  sum_.jitter_truth += m.jitter_truth * w;
  sum_.ee_cm += m.ee_cm * w;
  sum_.lag_ms += m.lag_ms * w;
  if (m.jitter_truth > 0) clip_jitter_ratio_.push_back(m.jitter / m.jitter_truth);
  sum_.held_frames += m.held_frames;
  add_weighted(sum_.joint_angle_deg, m.joint_angle_deg, w);
  add_weighted(sum_.joint_jitter, m.joint_jitter, w);
  add_weighted(sum_.joint_jitter_truth, m.joint_jitter_truth, w);
  ms_.insert(ms_.end(), frame_ms.begin(), frame_ms.end());
}

Metrics MetricsAccumulator::result() const {
  Metrics m = sum_;
  if (m.frames > 0) {
    const double w = m.frames;
    m.mjae_deg /= w;
    m.mpjpe_cm /= w;
    m.mpjve_cm_s /= w;
    m.jitter /= w;
    m.jitter_truth /= w;
    m.ee_cm /= w;
    m.lag_ms /= w;
    for (auto* v : {&m.joint_angle_deg, &m.joint_jitter, &m.joint_jitter_truth})
      for (double& x : *v) x /= w;
  }
  m.ms_median = percentile(ms_, 0.5);
  m.ms_p99 = percentile(ms_, 0.99);
  m.jitter_ratio_clip_median = percentile(clip_jitter_ratio_, 0.5);
  return m;
}

std::vector<EvalVariant> method_variants(const std::vector<Method>& methods, const PipelineOptions& base) {
  std::vector<EvalVariant> out;
  for (const Method m : methods) {
    EvalVariant v{std::string(to_string(m)), base};
    v.pipeline.method = m;
    out.push_back(std::move(v));
  }
  return out;
}

EvalResult evaluate_variants(const MotionDatabase& db, const EvalSetup& setup) {
  if (setup.test_clips.empty()) throw base::Error("evaluate: no test clip");
  if (setup.variants.empty()) throw base::Error("evaluate: nothing to evaluate (no method)");
  for (const auto& t : setup.test_clips) {
    const std::string name = fs::path(t).filename().string();
    for (const auto& c : db.clips)
      if (c.name == name || c.name == name + " (mirrored)")
        throw base::Error("the database contains the test clip " + name + ": build it without the split's clips");
  }
  const std::size_t V = setup.variants.size();
  std::vector<MetricsAccumulator> acc(V);
  EvalResult out;
  for (std::size_t c = 0; c < setup.test_clips.size(); ++c) {
    motion::Clip clip = motion::read_bvh_file(setup.test_clips[c]);
    if (setup.max_frames > 0 && clip.frame_count() > setup.max_frames) clip = motion::slice(clip, 0, setup.max_frames);
    PerformerOptions po = setup.performer;
    po.seed = setup.performer.seed + c;
    if (setup.rate_hz > 0) {
      const double hold_s = po.calibration_frames * clip.frame_time;
      const double mounting_s = po.mounting_frames * clip.frame_time;
      clip = motion::resample(clip, setup.rate_hz);
      po.calibration_frames = std::max(1, static_cast<int>(std::lround(hold_s * setup.rate_hz)));
      po.mounting_frames =
          po.mounting_frames > 0 ? std::max(1, static_cast<int>(std::lround(mounting_s * setup.rate_hz))) : 0;
    }
    const auto synth = synthesize_performance(clip, db.layout, db.calibration_pose, po, db.units_per_metre());
    ClipEvaluation ce;
    ce.name = fs::path(setup.test_clips[c]).filename().string();
    ce.truth = motion::slice(synth.truth, po.calibration_frames + po.mounting_frames, synth.truth.frame_count());
    ce.frames = ce.truth.frame_count();
    out.test_frames += ce.frames;
    for (std::size_t v = 0; v < V; ++v) {
      if (setup.progress)
        setup.progress(static_cast<int>(c), static_cast<int>(setup.test_clips.size()), ce.name,
                       setup.variants[v].label);
      Reconstruction r =
          reconstruct(db, synth.stream, po.calibration_frames, setup.variants[v].pipeline, po.mounting_frames);
      std::vector<double> frame_error;
      Metrics met = evaluate(ce.truth, r.clip, db.site_joints, r.frame_ms, db.units_per_metre(), &frame_error);
      met.held_frames = r.held_frames;
      acc[v].add(met, r.frame_ms);
      ce.metrics.push_back(std::move(met));
      ce.frame_error.push_back(std::move(frame_error));
      if (setup.keep_clips) ce.results.push_back(std::move(r.clip));
    }
    if (!setup.keep_clips) ce.truth = {};
    out.clips.push_back(std::move(ce));
  }
  for (auto& a : acc) out.overall.push_back(a.result());
  out.truth_jitter = out.overall.front().jitter_truth;
  return out;
}

std::vector<std::string> read_split_file(const std::string& path, const std::string& data_folder) {
  const std::string text = base::read_file(path);
  std::vector<std::string> out;
  long line = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.pop_back();
    while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.erase(l.begin());
    if (l.empty() || l[0] == '#') {
      if (end == text.size()) break;
      continue;
    }
    const fs::path full = fs::path(data_folder) / l;
    std::error_code ec;
    if (!fs::is_regular_file(full, ec))
      throw base::ParseError(path, line, "expected a file under the data folder, " + full.string() + " does not exist");
    out.push_back(full.lexically_normal().string());
    if (end == text.size()) break;
  }
  if (out.empty()) throw base::ParseError(path, 0, "no files listed");
  return out;
}

std::vector<std::string> database_files(const std::string& data_folder, const std::vector<std::string>& held_out) {
  std::set<std::string> skip;
  for (const auto& h : held_out) skip.insert(fs::path(h).lexically_normal().string());
  std::vector<std::string> out;
  const fs::path root = fs::path(data_folder) / "mocap";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw base::Error("no mocap folder in the data folder: " + root.string());
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().extension() != ".bvh") continue;
    const std::string p = e.path().lexically_normal().string();
    if (!skip.count(p)) out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace troupe::perf
