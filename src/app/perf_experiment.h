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

}  // namespace troupe::app
