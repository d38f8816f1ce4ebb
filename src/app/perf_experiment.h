// The thesis's chapter-3 experiments as `troupe perf experiment NAME`
// (cmd_perf_experiment.cpp). Each experiment evaluates variants of the
// pipeline on held-out clips (perf::evaluate_variants), writes a CSV and a
// PNG chart into its output folder and states a one-paragraph finding,
// computed from the numbers it measured.
#pragma once

#include <string>
#include <vector>

#include "perf/pipeline.h"
#include "perf/synthesis.h"

namespace troupe::app {

struct ExperimentContext {
  std::string data;                      // data folder
  std::vector<std::string> test_clips;   // held-out BVH files (the split)
  std::vector<std::string> db_files;     // BVH files the databases may use (never a test clip)
  std::string out_dir;                   // where the CSV, PNG and finding go (created)
  bool quick = false;                    // fewer clips, frames and variants: for tests
  int max_frames = 0;                    // frames of each test clip used (0: all; --quick: 150 unless given)
  perf::PerformerOptions performer;      // the evaluation protocol's synthetic performer
  perf::PipelineOptions pipeline;        // base pipeline options the variants change
};

struct ExperimentResult {
  std::vector<std::string> files;        // written, relative to out_dir
  std::string finding;                   // one paragraph, with the measured numbers
};

// Every experiment: sensors, features, baselines, sparse-db, kernels, bases, db-size.
std::vector<std::string> experiment_names();

// `sensors` (thesis fig. 3.6): all 31 non-empty subsets of the five sensors.
ExperimentResult run_sensors_experiment(const ExperimentContext& ctx);

// The others (perf_experiments.cpp); each writes NAME.csv (one row per
// variant: label, the metrics, then its own columns), NAME.png and possibly
// more charts, and returns the finding (finding.md is written by the command).
ExperimentResult run_features_experiment(const ExperimentContext& ctx);   // fig. 3.7: query-metric features
ExperimentResult run_baselines_experiment(const ExperimentContext& ctx);  // fig. 3.8: every method
ExperimentResult run_sparse_db_experiment(const ExperimentContext& ctx);  // fig. 3.9/3.10: an 85-frame database
ExperimentResult run_kernels_experiment(const ExperimentContext& ctx);    // fig. 3.11: Gaussian vs polynomial
ExperimentResult run_bases_experiment(const ExperimentContext& ctx);      // fig. 3.12: kcca bases l = 1..10
ExperimentResult run_db_size_experiment(const ExperimentContext& ctx);    // table 3.1: database length vs query time

}  // namespace troupe::app
