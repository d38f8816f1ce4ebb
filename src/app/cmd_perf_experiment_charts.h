// The PNG charts of an experiment (perf/experiments/chart.h), drawn from its
// typed tables with the chart library (app/plot.h).
#pragma once

#include <string>

#include "perf/experiments/spec.h"

namespace troupe::app {

// Draws every chart of the outcome into dir (which exists), atomically.
void write_experiment_charts(const perf::experiments::Outcome& o, const std::string& dir);

}  // namespace troupe::app
