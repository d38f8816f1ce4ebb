// The PNG charts of an experiment (perf/experiments/chart.h), drawn from its
// typed tables with the chart library (src/viz).
#pragma once

#include <string>

#include "perf/experiments/spec.h"

namespace troupe::perf_viz {

// Draws every chart of the outcome into dir (which exists), atomically.
void write_experiment_charts(const perf::experiments::Outcome& o, const std::string& dir);

}  // namespace troupe::perf_viz
