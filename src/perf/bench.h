// The speed table of the performance pipeline (`troupe perf bench`): a
// database built, saved and loaded; k-NN queries against an exact scan; the
// local model alone; the whole pipeline frame by frame on synthesised
// performances, with the recall of its own (live) k-NN queries. Runs on one
// core: the calling thread is pinned to the first CPU it may use. Times are
// wall-clock milliseconds unless the name says seconds; the caller prints.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "perf/names.h"
#include "perf/synthesis.h"

namespace troupe::perf {

struct PipelineBenchOptions {
  std::vector<std::string> database_clips;   // BVH paths the database is built of
  std::vector<std::string> performed_clips;  // BVH paths whose performances are timed (an even spread of `clips`)
  std::optional<KnnBackend> knn;             // the database's back-end; empty: the build's default
  int queries = 2000;                        // k-NN queries timed, and at most as many live queries checked
  int clips = 12;                            // performances timed
  std::string keep_db;                       // keep the database in this file; empty: a temporary file, removed
  PerformerOptions performer;                // the synthetic performer
  // Called with a line of progress, and done = true at the end of a stage.
  std::function<void(const std::string& message, bool done)> progress;
};

struct PipelineBenchResult {
  std::int64_t db_frames = 0;
  std::size_t db_clips = 0;
  std::uintmax_t db_bytes = 0;       // the saved database file
  double build_ms = 0, load_ms = 0;  // building it, loading it back
  KnnBackend knn{};                  // the loaded database's back-end
  double knn_ms = 0;                 // mean k=8 query of the index on noisy database rows
  double scan_ms = 0;                // the same queries by the exact scan
  double recall_at_8 = 0;            // of the index against the scan on those queries, 0..1
  double live_recall_at_8 = 0;       // of the pipeline's own queries (previous neighbours as hints), 0..1
  std::size_t live_queries_checked = 0;
  double fit_predict_ms = 0;         // kcca fit on 16 neighbour pairs + one predict, mean
  std::vector<double> frame_ms;      // #F: one pipeline frame each (calibration frames left out)
  double ms_median = 0, ms_p99 = 0;  // of frame_ms
  double fps = 0;                    // 1000 / mean of frame_ms
};

// Throws base::Error when a clip cannot be read or the database cannot be
// built, saved or loaded.
PipelineBenchResult bench_pipeline(const PipelineBenchOptions& options);

}  // namespace troupe::perf
