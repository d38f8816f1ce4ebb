// Timing of k-NN queries: the median and mean time of one query over many,
// for the database-length experiment and benchmarks.
#pragma once

#include <vector>

#include "perf/knn_index.h"

namespace troupe::perf {

struct QueryTiming {
  double median = 0, mean = 0;  // ms per query
};

// The median and mean of per-query times (ms); zeros for none.
QueryTiming timing_of(std::vector<double> ms);

// Times `index` on every query (#Q × D floats, Q = queries.size() / D), k
// neighbours each, after a warm-up on the first 20; the found neighbours
// (#Q × k) into `found` when given.
QueryTiming time_queries(const KnnIndex& index, const std::vector<float>& queries, int D, int k,
                         std::vector<Neighbor>* found);

}  // namespace troupe::perf
