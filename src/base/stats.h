// Summary statistics of a sample, one definition for every figure troupe
// prints (eval, bench, run, the studio): "p99" means the same everywhere.
#pragma once

#include <span>
#include <vector>

namespace troupe::base {

// The q-quantile (q in [0, 1], clamped) of `v` by linear interpolation
// between the two nearest order statistics (Hyndman & Fan type 7, numpy's
// default): position q·(n−1) in the sorted sample. 0 for an empty sample.
// Non-finite values sort as std::sort leaves them; callers pass finite data.
double percentile(std::vector<double> v, double q);
inline double median(std::vector<double> v) { return percentile(std::move(v), 0.5); }

// Arithmetic mean; 0 for an empty sample.
double mean(std::span<const double> v);

}  // namespace troupe::base
