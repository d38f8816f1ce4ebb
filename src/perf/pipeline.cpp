#include "perf/pipeline.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "base/text.h"
#include "motion/fk.h"
#include "motion/limb_ik.h"
#include "motion/quat.h"
#include "perf/body_frame.h"
#include "perf/global_linear.h"

namespace troupe::perf {

using motion::global_transform;
using motion::LimbIkJob;
using motion::place_root;

using motion::Quat;
using motion::Vec3;

namespace {
constexpr double kMaxOffUnit =
    0.25;  // mean |‖q‖ − 1| of a local model's joint quaternions beyond which it extrapolated
}  // namespace

PerformancePipeline::PerformancePipeline(const MotionDatabase& db, const Calibration& calibration,
                                         const PipelineOptions& options)
    : db_(db), calibration_(calibration), options_(options) {
  options_.smoothing =
      adapted_to_noise(options.smoothing, calibration.position_noise_cm, calibration.orientation_noise_deg);
  n_ = db.layout.size();
  J_ = db.skeleton.joint_count();
  dx_ = db.space.input_dim();
  dy_ = db.output_dim();
  D_ = db.space.query_dim();
  pelvis_ = db.pelvis;
  pelvis_site_ = db.pelvis_site;
  if (pelvis_ < 0 || pelvis_ >= J_ || static_cast<int>(db.site_joints.size()) != n_ || n_ < 1)
    throw base::Error("pipeline: the database has no pelvis joint or no sensor sites (rebuild it)");
  if (static_cast<int>(calibration.mount_rotation.size()) != n_)
    throw base::Error("pipeline: the calibration is for " + std::to_string(calibration.mount_rotation.size()) +
                      " sensors, the database layout has " + std::to_string(n_));
  if (options.k < 1 || options.k > 8) throw base::Error("pipeline: k must be 1 to 8, got " + std::to_string(options.k));
  if (options.method == Method::global_linear) {
    global_model_ = std::make_unique<GlobalLinearModel>();
    global_model_->fit(db, options.model.ridge);
  } else if (is_local_model(options.method)) {
    model_ = make_local_model(to_string(options.method), options.model);
  }
  calibrated_.resize(static_cast<std::size_t>(n_));
  targets_.resize(static_cast<std::size_t>(n_));
  last_.resize(static_cast<std::size_t>(n_));
  before_last_.resize(static_cast<std::size_t>(n_));
  missing_s_.assign(static_cast<std::size_t>(n_), 0);
  history_.assign(static_cast<std::size_t>(n_), 0);
  kinematics_.resize(static_cast<std::size_t>(n_));
  query_.resize(static_cast<std::size_t>(D_));
  x_.resize(static_cast<std::size_t>(dx_));
  neighbors_.resize(static_cast<std::size_t>(options.k));
  previous_.resize(static_cast<std::size_t>(options.k));
  training_rows_.reserve(static_cast<std::size_t>(2 * options.k));
  train_x_.resize(static_cast<std::size_t>(2 * options.k * dx_));
  train_y_.resize(static_cast<std::size_t>(2 * options.k * dy_));
  y_.resize(static_cast<std::size_t>(dy_));
  pose_ = db.calibration_pose;
  {
    const auto g = motion::forward_kinematics(db.skeleton, db.calibration_pose.ref());
    const motion::Transform& anchor = g[static_cast<std::size_t>(db.site_joints[0])];
    const BodyFrame body = body_frame(anchor.translation, anchor.rotation);
    rest_pelvis_rotation_ = body.to_body(g[static_cast<std::size_t>(pelvis_)].rotation);
    rest_pelvis_position_ = body.to_body(g[static_cast<std::size_t>(pelvis_)].translation);
  }
  reset();
}

PerformancePipeline::~PerformancePipeline() = default;

void PerformancePipeline::reset() {
  tracker_.reset(n_);
  smoother_.reset(n_, db_.units_per_metre());
  pose_smoother_.reset(J_);
  filter_ = TemporalFilter(options_.filter_options);
  filter_.reset(J_, true);
  std::fill(missing_s_.begin(), missing_s_.end(), 0);
  std::fill(history_.begin(), history_.end(), 0);
  previous_count_ = 0;
  found_ = 0;
  have_pose_ = false;
  pose_ = db_.calibration_pose;
}

// Fills targets_ from the calibrated readings, predicting missing sensors
// from their last two valid transforms (a damped constant-velocity guess, the
// same β as the temporal filter). Returns false when some sensor cannot be
// bridged (missing too long, or never seen).
bool PerformancePipeline::bridge_sensors(const SensorSample* cal, double dt, FrameReport& report) {
  bool ok = true;
  const double beta = options_.filter_options.beta;
  for (int i = 0; i < n_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const SensorSample& s = cal[i];
    const bool finite = s.valid && motion::is_finite(s.position) && motion::is_finite(s.orientation);
    if (finite) {
      missing_s_[u] = 0;
      targets_[u] = {motion::normalized(s.orientation), s.position};
    } else {
      missing_s_[u] += dt;
      if (history_[u] == 0 || missing_s_[u] > options_.bridge_s + 1e-9) {
        ok = false;
        continue;
      }
      ++report.bridged;
      const motion::Transform& a = last_[u];
      const motion::Transform& b = history_[u] >= 2 ? before_last_[u] : last_[u];
      targets_[u] = {motion::normalized(motion::oplus(a.rotation, motion::ominus(a.rotation, b.rotation) * beta)),
                     a.translation + (a.translation - b.translation) * beta};
    }
    before_last_[u] = last_[u];
    last_[u] = targets_[u];
    history_[u] = std::min(history_[u] + 1, 2);
  }
  return ok;
}

void PerformancePipeline::predict_pose(FrameReport& report) {
  const BodyFrame body = body_frame(targets_[0].translation, targets_[0].rotation);
  if (options_.method == Method::ik) {
    // IK only: the calibration pose, re-placed and re-aimed below.
    std::copy(db_.calibration_pose.rotations.begin(), db_.calibration_pose.rotations.end(), pose_.rotations.begin());
  } else {
    if (model_) {
      // k nearest frames of the query, plus those of the previous frame.
      // The previous frame's neighbours are hints: the performer moved
      // little since, and a graph index starting from them misses less.
      const int found =
          db_.index->query_near(query_.data(), options_.k, neighbors_.data(), previous_.data(), previous_count_);
      found_ = found;
      report.nearest = found > 0 ? neighbors_[0].index : -1;
      training_rows_.clear();
      for (int i = 0; i < found; ++i) training_rows_.push_back(neighbors_[static_cast<std::size_t>(i)].index);
      if (options_.previous_neighbors)
        for (int i = 0; i < previous_count_; ++i) {
          const std::int64_t r = previous_[static_cast<std::size_t>(i)].index;
          if (std::find(training_rows_.begin(), training_rows_.end(), r) == training_rows_.end())
            training_rows_.push_back(r);
        }
      std::copy(neighbors_.begin(), neighbors_.begin() + found, previous_.begin());
      previous_count_ = found;
      const int m = static_cast<int>(training_rows_.size());
      report.neighbors = m;
      // Training pairs; each joint's quaternions aligned to the first pair's.
      const float* y0 = db_.output(training_rows_[0]);
      for (int r = 0; r < m; ++r) {
        const float* xi = db_.input(training_rows_[static_cast<std::size_t>(r)]);
        const float* yi = db_.output(training_rows_[static_cast<std::size_t>(r)]);
        double* tx = train_x_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(dx_);
        double* ty = train_y_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(dy_);
        for (int d = 0; d < dx_; ++d) tx[d] = xi[d];
        for (int j = 0; j < J_; ++j) {
          const float* a = yi + 4 * j;
          const float* b = y0 + 4 * j;
          const double sign = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1.0 : 1.0;
          for (int c = 0; c < 4; ++c) ty[4 * j + c] = sign * a[c];
        }
        for (int d = 4 * J_; d < dy_; ++d) ty[d] = yi[d];  // the pelvis position, if predicted
      }
      model_->fit({m, dx_, dy_, train_x_.data(), train_y_.data()});
      model_->predict(x_.data(), y_.data());
      // A prediction whose joint quaternions are on average more than 25%
      // off unit length is a wild extrapolation (the fit was ill-posed, e.g.
      // neighbours of a standing foot alone that nearly coincide): the mean
      // of the training outputs stands in. Sane fits stay within ~5%.
      double off_unit = 0;
      for (int j = 0; j < J_; ++j) {
        const double* q = y_.data() + 4 * j;
        off_unit += std::fabs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0);
      }
      if (!(off_unit <= kMaxOffUnit * J_)) {
        report.extrapolated = true;
        std::fill(y_.begin(), y_.end(), 0.0);
        for (int r = 0; r < m; ++r) {
          const double* ty = train_y_.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(dy_);
          for (int d = 0; d < dy_; ++d) y_[static_cast<std::size_t>(d)] += ty[d] / m;
        }
      }
    } else {
      global_model_->predict(x_.data(), y_.data());
    }
    for (int j = 0; j < J_; ++j) {
      const double* q = y_.data() + 4 * j;
      Quat r{q[0], q[1], q[2], q[3]};
      r = motion::is_finite(r) && motion::norm(r) > 1e-9 ? motion::normalized(r) : Quat::identity();
      pose_.rotations[static_cast<std::size_t>(j)] = r;
    }
  }
  for (int j = 0; j < J_; ++j) pose_.translations[static_cast<std::size_t>(j)] = db_.skeleton.joint(j).offset;
  // The pelvis. With a sensor on it: at the sensor, turned as the sensor says
  // when pinning to the sensors, else as the model says (its body-frame
  // rotation, turned back).
  if (pelvis_site_ >= 0) {
    const motion::Transform& s = targets_[static_cast<std::size_t>(pelvis_site_)];
    const Quat pelvis_rotation = options_.ik || options_.method == Method::ik
                                     ? s.rotation
                                     : body.to_world(pose_.rotations[static_cast<std::size_t>(pelvis_)]);
    place_root(db_.skeleton, pose_.rotations, pose_.translations, pelvis_, s.translation, pelvis_rotation);
    return;
  }
  // Without a pelvis sensor: turned as the model says, and placed at the mean
  // of two estimates, (a) the model's pelvis position in the body frame (y's
  // last 3 numbers, metres) and (b) the translation that puts the pose's
  // sensor joints best onto their sensors (least squares: the mean misfit).
  // Their errors are largely independent; the mean is steadier than either.
  // The ik method takes the calibration pose's pelvis relative to the first
  // sensor as its model.
  const bool ik_method = options_.method == Method::ik;
  Vec3 modelled = rest_pelvis_position_;  // cm, body frame
  if (!ik_method) {
    const double* p = y_.data() + 4 * J_;
    const Vec3 predicted = Vec3{p[0], p[1], p[2]} / db_.space.input_position_scale;
    if (motion::is_finite(predicted)) modelled = predicted;
  }
  const Quat pelvis_rotation =
      body.to_world(ik_method ? rest_pelvis_rotation_ : pose_.rotations[static_cast<std::size_t>(pelvis_)]);
  place_root(db_.skeleton, pose_.rotations, pose_.translations, pelvis_, Vec3{}, pelvis_rotation);
  Vec3 fit;  // cm
  for (int i = 0; i < n_; ++i)
    fit += targets_[static_cast<std::size_t>(i)].translation -
           global_transform(db_.skeleton, pose_.rotations, pose_.translations,
                            db_.site_joints[static_cast<std::size_t>(i)])
               .translation;
  const Vec3 pelvis_position = (body.to_world(modelled) + fit / n_) * 0.5;
  place_root(db_.skeleton, pose_.rotations, pose_.translations, pelvis_, pelvis_position, pelvis_rotation);
}

void PerformancePipeline::apply_ik() {
  // The pelvis first, at its sensor: the limbs hang from it, so solving them
  // against the filtered pelvis and moving it afterwards would carry every
  // hand and foot off its sensor by the filter's lag.
  if (pelvis_site_ >= 0)
    place_root(db_.skeleton, pose_.rotations, pose_.translations, pelvis_,
               targets_[static_cast<std::size_t>(pelvis_site_)].translation,
               targets_[static_cast<std::size_t>(pelvis_site_)].rotation);
  // Then every limb with a sensor at its end (the pelvis sensor is no limb).
  for (int i = 0; i < n_; ++i) {
    const int end = db_.site_joints[static_cast<std::size_t>(i)];
    if (end == pelvis_) continue;
    const int mid = db_.skeleton.joint(end).parent;
    const int upper = mid >= 0 ? db_.skeleton.joint(mid).parent : -1;
    if (upper < 0 || upper == pelvis_ || mid == pelvis_) continue;
    LimbIkJob job;
    job.skeleton = &db_.skeleton;
    job.translations = pose_.translations;
    job.upper = upper;
    job.mid = mid;
    job.end = end;
    job.target_position = targets_[static_cast<std::size_t>(i)].translation;
    job.use_target_orientation = true;
    job.target_orientation = targets_[static_cast<std::size_t>(i)].rotation;
    job.rotations = pose_.rotations;
    // A limb the job refuses (a bone shorter than 1e-9 cm, a pose that is not
    // finite) keeps the model's pose: a live session never dies on its input.
    if (!job.Run()) ++unsolved_limbs_;
  }
}

FrameReport PerformancePipeline::run(std::span<const SensorSample> raw, double dt) {
  FrameReport report;
  if (!apply_calibration(calibration_, raw, calibrated_)) {
    report.refused = true;
    return report;  // another sensor count than the layout's: pose_ keeps the last output
  }
  if (!(dt > 0) || !std::isfinite(dt)) dt = db_.frame_time;
  if (!bridge_sensors(calibrated_.data(), dt, report)) {
    report.holding = true;
    return report;  // pose_ keeps the last output
  }
  smoother_.apply(targets_, dt, options_.smoothing);
  tracker_.update(targets_.data(), dt, kinematics_.data());
  db_.space.query(kinematics_.data(), query_.data());
  db_.space.input(kinematics_.data(), x_.data());
  predict_pose(report);
  if (options_.filter) {
    Vec3& root = pose_.translations[static_cast<std::size_t>(pelvis_)];
    filter_.apply(pose_.rotations, &root);
  }
  {  // When pinned to its sensor the pelvis keeps its rotation (the sensor's,
     // smoothed already); else it is the model's and smoothed like the rest.
    const bool pinned = pelvis_site_ >= 0 && (options_.ik || options_.method == Method::ik);
    const Quat pelvis = pose_.rotations[static_cast<std::size_t>(pelvis_)];
    pose_smoother_.apply(pose_.rotations, dt, options_.pose_smoothing);
    if (pinned) pose_.rotations[static_cast<std::size_t>(pelvis_)] = pelvis;
  }
  if (options_.ik || options_.method == Method::ik) apply_ik();
  have_pose_ = true;
  report.posed = true;
  return report;
}

}  // namespace troupe::perf
