// An experiment as a spec: its name, the thesis figure it redoes, a summary,
// the columns of its table, the trials (databases and variants) to evaluate,
// and the finding, a function of the measured table. run_experiment()
// (driver.h) runs any spec; the specs are listed in experiments.h.
//
// The table of an experiment (Outcome::tables[0], NAME.csv) has one row per
// variant of every trial: the label, the metrics over all test frames when
// Spec::metrics (metric_columns(): mjae_deg °, mpjpe_cm cm, mpjve_cm_s cm/s,
// jitter and jitter_truth cm/s³, jitter_ratio, ee_cm cm, ms_median and ms_p99
// ms per frame, held_frames, frames), then the experiment's own columns.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "motion/clip.h"
#include "perf/evaluation.h"
#include "perf/experiments/chart.h"
#include "perf/experiments/context.h"
#include "perf/experiments/table.h"
#include "perf/features.h"
#include "perf/motion_database.h"
#include "perf/names.h"

namespace troupe::perf::experiments {

// Clips in memory, so several databases can be built without reading the files again.
struct ClipSet {
  std::vector<motion::Clip> clips;
  std::vector<std::string> names;  // file names, for the database's clip table
  std::vector<int> strides;        // per clip, the frames of its file per frame kept (empty: 1, every frame)
  long long frames = 0;
};

// One database and the variants evaluated with it on the test clips: one row per variant.
struct Trial {
  std::string what;                      // progress text, e.g. "features 2/10 (ANG)"
  std::shared_ptr<const ClipSet> clips;  // the database's clips
  perf::FeatureWeights weights;          // the database's query metric
  std::optional<KnnBackend> knn;         // k-NN back-end (none: the default)
  std::vector<std::string> sensors;      // the layout: these sites of perf::default_layout() (empty: all)
  std::vector<std::string> tests;        // held-out BVH files
  std::vector<perf::EvalVariant> variants;
  bool keep_clips = false;                // keep truth and result clips (EvalSetup::keep_clips)
  std::shared_ptr<const ClipSet> probes;  // clips the spec's hooks measure with besides (may be null)
};

// A trial once evaluated, for the spec's hooks (valid only during the hook).
struct TrialRun {
  const Trial& trial;
  std::size_t first_row;  // the index of its first row in Outcome::tables[0]
  const perf::MotionDatabase& db;
  const perf::EvalResult& eval;
  double build_s;  // seconds building the database
};

// What an experiment made: its tables (tables[0] is NAME.csv, the JSON rows
// and the terminal table), its charts, every file in the order made, the
// finding, and what the finding needs beyond the table.
struct Outcome {
  std::vector<Table> tables;
  std::vector<Chart> charts;
  std::vector<std::string> files;  // tables' and charts' file names, as added (then finding.md)
  std::string finding;
  // From the last trial: its test clips and frames, its database.
  std::size_t test_clips = 0;
  long long test_frames = 0;
  long long db_frames = 0;
  std::size_t db_clips = 0;
  std::string db_weights;                 // perf::feature_weights_text of the database's
  std::map<std::string, double> numbers;  // the spec's own facts (e.g. "oracle_deg")
  std::map<std::string, std::string> texts;
};

void add_table(Outcome& o, Table t);  // appends t and its file
void add_chart(Outcome& o, Chart c);  // appends c and its file

struct Spec {
  std::string name;     // `troupe perf experiment NAME`
  std::string figure;   // the thesis's, e.g. "fig. 3.8"
  std::string summary;  // one line for --help, after the figure
  std::string label_column = "label";
  bool metrics = true;               // the metric columns after the label
  std::vector<Column> columns = {};  // the experiment's own (after the metrics)
  // The trials, in order.
  std::function<std::vector<Trial>(const Context&)> trials = {};
  // Trials that depend on the rows measured so far (run after `trials`); may be empty.
  std::function<std::vector<Trial>(const Context&, const std::vector<Trial>&, const Table&)> more_trials = {};
  // Completes the row of variant v: appends its own cells (columns.size(), after the metric cells) and
  // may change its label (the variant's); empty: no own columns.
  std::function<void(const Context&, const TrialRun&, std::size_t v, Row& row)> row = {};
  // After each trial's rows: further tables, charts and facts while its database and clips exist; may be empty.
  std::function<void(const Context&, const TrialRun&, Outcome&)> after_trial = {};
  // After every trial: the charts; may be empty.
  std::function<void(const Context&, Outcome&)> charts = {};
  // The paragraph of finding.md, with the measured numbers.
  std::function<std::string(const Context&, const Outcome&)> finding = {};
};

// The metric columns (perf::Metrics) and a row's cells of them.
std::vector<Column> metric_columns();
std::vector<Cell> metric_cells(const perf::Metrics& m);

}  // namespace troupe::perf::experiments
