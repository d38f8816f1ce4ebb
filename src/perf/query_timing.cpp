#include "perf/query_timing.h"

#include <algorithm>

#include "base/clock.h"
#include "base/stats.h"

namespace troupe::perf {

QueryTiming timing_of(std::vector<double> ms) {
  QueryTiming t;
  if (ms.empty()) return t;
  t.mean = base::mean(ms);
  // The midpoint of the two middle times, 0.5 · (a + b), as the database-length
  // experiment has always computed it; base::median's a + (b − a) · 0.5 can
  // differ from it in the last bit.
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  t.median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  return t;
}

QueryTiming time_queries(const KnnIndex& index, const std::vector<float>& queries, int D, int k,
                         std::vector<Neighbor>* found) {
  const std::size_t Q = queries.size() / static_cast<std::size_t>(D);
  const auto uk = static_cast<std::size_t>(k);
  std::vector<Neighbor> out(uk);
  if (found) found->assign(Q * uk, {});
  for (std::size_t q = 0; q < std::min<std::size_t>(Q, 20); ++q)
    index.query(queries.data() + q * static_cast<std::size_t>(D), k, out.data());
  std::vector<double> ms;
  ms.reserve(Q);
  for (std::size_t q = 0; q < Q; ++q) {
    const auto t0 = base::Clock::now();
    index.query(queries.data() + q * static_cast<std::size_t>(D), k, out.data());
    ms.push_back(base::ms_since(t0));
    if (found) std::copy(out.begin(), out.end(), found->begin() + static_cast<long>(q * uk));
  }
  return timing_of(std::move(ms));
}

}  // namespace troupe::perf
