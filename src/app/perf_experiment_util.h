// Private to the chapter-3 experiments (perf_experiments.cpp: features,
// baselines, sparse-db; perf_experiments_sweeps.cpp: kernels, bases,
// db-size): choosing and reading clips, building databases, evaluating,
// and writing the CSV tables, charts and the numbers of the findings.
// Angles in degrees, positions in cm, times in ms unless said otherwise.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "app/perf_experiment.h"
#include "base/math.h"
#include "motion/clip.h"
#include "perf/evaluation.h"
#include "perf/features.h"
#include "perf/motion_database.h"

namespace troupe::app::experiment {

using Clock = std::chrono::steady_clock;
using base::kPi;
inline constexpr std::size_t kQuickTestClips = 3;   // --quick: test clips spread over the split
inline constexpr std::size_t kQuickDbClips = 16;    // --quick: database clips spread over the others
std::string file_name(const std::string& path);
// The content type of a Bandai clip: "dataset-1_slash_normal_001.bvh" → "slash".
std::string content_type(const std::string& path);
// The test clips an experiment evaluates on: the split, or 3 spread over it with --quick.
std::vector<std::string> eval_clips(const ExperimentContext& ctx);
// The clips databases are built from: every non-test clip, or 16 spread over them with --quick.
std::vector<std::string> database_clip_files(const ExperimentContext& ctx);
// Clips in memory, so several databases can be built without reading the files again.
struct ClipSet {
  std::vector<motion::Clip> clips;
  std::vector<std::string> names;  // file names, for the database's clip table
  long long frames = 0;
};

ClipSet read_clips(const std::vector<std::string>& files, const std::string& what);
perf::MotionDatabase build_db(const ClipSet& set, const perf::FeatureWeights& weights, const std::string& what,
                              std::optional<perf::KnnBackend> knn = std::nullopt);
// A database of every database clip with the default feature weights.
perf::MotionDatabase default_database(const ExperimentContext& ctx, const std::string& what);
// The context's pipeline options with the kcca method (the kernel sweeps').
perf::PipelineOptions kcca_pipeline(const ExperimentContext& ctx);
perf::EvalResult evaluate(const ExperimentContext& ctx, const perf::MotionDatabase& db, const std::vector<std::string>& clips,
                          const std::vector<perf::EvalVariant>& variants, const std::string& what, bool keep_clips = false);
struct Row {
  std::string label;
  perf::Metrics m;                 // over all test frames of the experiment
  std::vector<std::string> extra;  // one formatted field per Table::extra_columns
};

struct Table {
  std::vector<std::string> extra_columns;
  std::vector<Row> rows;
};

// A CSV number; a value that is not finite is refused (no NaN in outputs).
std::string number(double v, int decimals, const std::string& what);
std::string out_path(const ExperimentContext& ctx, const std::string& file);
void write_text(const ExperimentContext& ctx, const std::string& file, const std::string& contents, ExperimentResult& res);
void write_table(const ExperimentContext& ctx, const std::string& file, const Table& t, ExperimentResult& res);
std::vector<Row> rows_of(const std::vector<perf::EvalVariant>& variants, const perf::EvalResult& r);
// A bar chart of each row's mean joint angle error (°).
void angle_bar_chart(const ExperimentContext& ctx, const std::string& file, const std::string& title,
                     const std::vector<Row>& rows, ExperimentResult& res);
std::string deg(double v);
std::string cm(double v);
std::size_t best_row(const std::vector<Row>& rows);
std::size_t worst_row(const std::vector<Row>& rows);
const Row* find_row(const std::vector<Row>& rows, const std::string& label);
// 1-based rank of a row by joint angle error (1: lowest).
int rank_of(const std::vector<Row>& rows, const Row& row);
std::string ordinal(int n);
// "a (x°), b (y°), ..." sorted by joint angle error.
std::string ranking(const std::vector<Row>& rows);
// "a x cm, b y cm, ..." sorted by joint position error.
std::string position_ranking(const std::vector<Row>& rows);
// How the evaluation was done, for the findings.
std::string protocol(const perf::EvalResult& r, const ExperimentContext& ctx);
std::string quick_note(const ExperimentContext& ctx);

}  // namespace troupe::app::experiment
