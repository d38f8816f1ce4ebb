// The thesis's chapter-3 experiments, each a spec (spec.h) run by
// run_experiment() (driver.h), in the order `troupe perf experiment --help`
// lists them:
//
//   sensors    fig. 3.6   every non-empty subset of the five sensors (spec_sensors.cpp)
//   features   fig. 3.7   query-metric feature combinations, one database each
//   baselines  fig. 3.8   every method, and the per-frame error of one clip
//   sparse-db  fig. 3.9/3.10  an 85-frame database, no IK, every method
//   kernels    fig. 3.11  kcca with Gaussian vs polynomial kernels
//   bases      fig. 3.12  kcca with l = 1..10 canonical bases
//   db-size    table 3.1  database length vs k-NN query time
#pragma once

#include <string>
#include <vector>

#include "perf/experiments/spec.h"

namespace troupe::perf::experiments {

Spec sensors_spec();
Spec features_spec();
Spec baselines_spec();
Spec sparse_db_spec();
Spec kernels_spec();
Spec bases_spec();
Spec db_size_spec();

// Every spec, in the order above.
const std::vector<Spec>& all_specs();

// The spec of that name, or nullptr.
const Spec* find_spec(const std::string& name);

// "sensors, features, ..." for messages.
std::string names_text();

}  // namespace troupe::perf::experiments
