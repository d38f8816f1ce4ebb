// Evaluation of reconstructions against ground truth (docs/perf.md, "The evaluation protocol").
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "motion/clip.h"
#include "perf/motion_database.h"
#include "perf/pipeline.h"
#include "perf/sensor_stream.h"
#include "perf/synthesis.h"

namespace troupe::perf {

struct Metrics {
  int frames = 0;
  double mjae_deg = 0;      // mean joint angle error: geodesic angle of each joint's local rotation, degrees
  double mpjpe_cm = 0;      // mean per-joint position error with the pelvis (pelvis_joint()) of both aligned, cm
  double mpjve_cm_s = 0;    // mean per-joint velocity error (world), cm/s
  double jitter = 0;        // mean jerk magnitude of the reconstructed joints, cm/s³
  double jitter_truth = 0;  // the same of the ground truth
  double ee_cm = 0;         // mean distance of the sensor joints but the pelvis (hands, ankles) to their true place, cm
  double lag_ms = 0;        // how far those joints trail their true place in time (evaluate()), ms
  // jitter ÷ jitter_truth of a clip; of accumulated clips, the median over
  // them (the ratio of the means above is dominated by fast clips).
  double jitter_ratio_clip_median = 0;
  double ms_median = 0;  // per-frame pipeline time, milliseconds
  double ms_p99 = 0;
  int held_frames = 0;  // frames where the pipeline held its pose (sensor missing too long)
  // Per joint (#J, skeleton order): mean angle error (degrees), mean jerk of
  // the result and of the truth (cm/s³).
  std::vector<double> joint_angle_deg, joint_jitter, joint_jitter_truth;
};

struct Reconstruction {
  motion::Clip clip;                // one pose per stream frame after the calibration hold
  std::vector<double> frame_ms;     // per-frame pipeline time
  std::vector<double> frame_error;  // per-frame mean joint angle error, degrees (filled by evaluate)
  int held_frames = 0;
  Calibration calibration;
};

// The calibration (eq. 3.1) of a stream whose frames [0, calibration_frames)
// hold the database's calibration pose and, when mounting_frames > 0, the
// next mounting_frames its mounting pose (t_pose.h: calibrate_with_mounting).
// Throws base::Error when the stream's sensors are not the layout's (count,
// names, order), the stream is too short for the holds, or the mounting hold
// does not fit the mounting pose.
Calibration calibrate_stream(const MotionDatabase& db, const SensorStream& stream, int calibration_frames,
                             int mounting_frames = 0);

// Calibrates on the holds (calibrate_stream), then runs the pipeline on
// every later frame.
Reconstruction reconstruct(const MotionDatabase& db, const SensorStream& stream, int calibration_frames,
                           const PipelineOptions& options, int mounting_frames = 0);

// Compares result and truth frame by frame (same skeleton and frame count;
// throws base::Error otherwise). `sites`: the sensor joints; all but the
// pelvis count as end effectors. Positions are compared with the pelvis
// joint of the skeleton (pelvis_joint()) of both aligned. Timing fields come
// from `frame_ms` when given. The clips' lengths are in units of which
// units_per_metre make a metre (the database's units_per_metre()); the
// metrics are in centimetres whatever they are. lag_ms: the shift (0 to
// 0.5 s, to 0.01 frame) that brings the end effectors of the
// result closest to the truth's earlier positions.
Metrics evaluate(const motion::Clip& truth, const motion::Clip& result, const std::vector<int>& sites,
                 const std::vector<double>& frame_ms, double units_per_metre,
                 std::vector<double>* frame_error = nullptr);

// Accumulates metrics of several clips, weighted by frames (timings: median
// and p99 over all frames).
class MetricsAccumulator {
 public:
  void add(const Metrics& m, const std::vector<double>& frame_ms);
  Metrics result() const;

 private:
  Metrics sum_;
  std::vector<double> ms_;
  std::vector<double> clip_jitter_ratio_;
};

// One configuration under evaluation: a label (a method name, "gaussian",
// "5 bases", ...) and the pipeline options it runs with.
struct EvalVariant {
  std::string label;
  PipelineOptions pipeline;
};

// The methods given (each with `base` options and its name as label).
std::vector<EvalVariant> method_variants(const std::vector<Method>& methods, const PipelineOptions& base);

// The evaluation protocol (docs/perf.md) over a set of held-out clips: for each
// clip a synthetic performer (seed = performer.seed + clip index) acts it
// out, and every variant reconstructs it from the same sensor stream.
struct EvalSetup {
  std::vector<std::string> test_clips;  // BVH paths
  std::vector<EvalVariant> variants;
  PerformerOptions performer;
  int max_frames = 0;  // frames of each clip used (0: all; counted at the clip's own rate)
  // The tracker rate: each clip resampled to it (slerp, motion/resample.h),
  // the calibration hold kept as long in seconds; 0: the clip's own rate.
  double rate_hz = 0;
  bool keep_clips = false;  // keep the truth and every result clip (for pictures)
  // Called before each (clip, variant): clip index, clip count, clip file name, variant label.
  std::function<void(int, int, const std::string&, const std::string&)> progress;
};

struct ClipEvaluation {
  std::string name;                              // file name of the clip
  int frames = 0;                                // evaluated frames (after the calibration hold)
  std::vector<Metrics> metrics;                  // per variant
  std::vector<std::vector<double>> frame_error;  // per variant: per-frame mean joint angle error, degrees
  motion::Clip truth;                            // when keep_clips
  std::vector<motion::Clip> results;             // per variant, when keep_clips
};

struct EvalResult {
  long long test_frames = 0;
  std::vector<Metrics> overall;       // per variant, frame-weighted over the clips
  double truth_jitter = 0;            // jitter of the ground truth over the same frames, cm/s³
  std::vector<ClipEvaluation> clips;  // in test_clips order
};

// Throws base::Error when a test clip is in the database (by file name,
// mirrored copies included), when there is no test clip or no variant.
EvalResult evaluate_variants(const MotionDatabase& db, const EvalSetup& setup);

// Reads a split file: one path per line relative to the data folder, '#'
// comments. Throws base::ParseError for a listed file that does not exist.
std::vector<std::string> read_split_file(const std::string& path, const std::string& data_folder);

// All BVH files under data_folder/mocap that are not in `held_out`, sorted.
std::vector<std::string> database_files(const std::string& data_folder, const std::vector<std::string>& held_out);

}  // namespace troupe::perf
