// Evaluation of reconstructions against ground truth (DESIGN §4 protocol).
#pragma once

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
  double mpjpe_cm = 0;      // mean per-joint position error with the pelvis of both aligned, cm
  double mpjve_cm_s = 0;    // mean per-joint velocity error (world), cm/s
  double jitter = 0;        // mean jerk magnitude of the reconstructed joints, cm/s³
  double jitter_truth = 0;  // the same of the ground truth
  double ee_cm = 0;         // mean distance of the sensor joints (hands, ankles) to their true place, cm
  double ms_median = 0;     // per-frame pipeline time, milliseconds
  double ms_p99 = 0;
  int held_frames = 0;      // frames where the pipeline held its pose (sensor missing too long)
};

struct Reconstruction {
  motion::Clip clip;               // one pose per stream frame after the calibration hold
  std::vector<double> frame_ms;    // per-frame pipeline time
  std::vector<double> frame_error; // per-frame mean joint angle error, degrees (filled by evaluate)
  int held_frames = 0;
  Calibration calibration;
};

// Calibrates on frames [0, calibration_frames) of the stream, then runs the
// pipeline on every later frame.
Reconstruction reconstruct(const MotionDatabase& db, const SensorStream& stream, int calibration_frames,
                           const PipelineOptions& options);

// Compares result and truth frame by frame (same skeleton and frame count;
// throws motion::Error otherwise). `sites`: joints whose positions count as
// end effectors. Timing fields come from `frame_ms` when given.
Metrics evaluate(const motion::Clip& truth, const motion::Clip& result, const std::vector<int>& sites,
                 const std::vector<double>& frame_ms, std::vector<double>* frame_error = nullptr);

// Accumulates metrics of several clips, weighted by frames (timings: median
// and p99 over all frames).
class MetricsAccumulator {
 public:
  void add(const Metrics& m, const std::vector<double>& frame_ms);
  Metrics result() const;

 private:
  Metrics sum_;
  std::vector<double> ms_;
};

// Reads a split file: one path per line relative to the data folder, '#'
// comments. Throws motion::ParseError for a listed file that does not exist.
std::vector<std::string> read_split_file(const std::string& path, const std::string& data_folder);

// All BVH files under data_folder/mocap that are not in `held_out`, sorted.
std::vector<std::string> database_files(const std::string& data_folder, const std::vector<std::string>& held_out);

}  // namespace troupe::perf
