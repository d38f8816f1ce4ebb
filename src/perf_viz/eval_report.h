// The report folder of `troupe perf eval --report DIR`: what a reader opens
// to see how the methods compare, beyond the printed table.
//
//   report.md          the method table, per clip and per joint summaries,
//                      links to the pictures below
//   methods.csv        one row per method (the JSON keys)
//   clips.csv          one row per clip and method
//   joints.csv         one row per joint and method: angle error, jitter, truth jitter
//   frame_error.csv    per frame: clip, frame, one column per method (degrees)
//   methods.png        bar chart of joint angle and position error per method
//   clips.png          joint angle error per clip, one bar per method
//   frame_error_<clip>.png   per-frame joint angle error of every method,
//                      for the sampled clips
//   poses_<clip>.png   ground truth (grey) overlaid with the reconstruction
//                      of kcca (else the first method) at evenly sampled frames
//
// Every file is written atomically; the folder is created if needed.
#pragma once

#include <string>
#include <vector>

#include "perf/evaluation.h"
#include "perf/motion_database.h"

namespace troupe::perf_viz {

struct ReportInfo {
  std::string title = "troupe perf eval";
  std::string command;  // how the report was made, quoted in report.md
  long long db_frames = 0;
  int sampled_clips = 4;   // clips with per-frame plots and pose pictures
  int sampled_frames = 6;  // frames per pose picture
};

// `result` from evaluate_variants() with keep_clips set (the pose pictures
// need the clips; without them they are left out). Returns the files written.
std::vector<std::string> write_eval_report(const std::string& dir, const perf::MotionDatabase& db,
                                           const std::vector<perf::EvalVariant>& variants,
                                           const perf::EvalResult& result, const ReportInfo& info);

}  // namespace troupe::perf_viz
