// Per-frame cost of the online local models (perf/local_model.h): one fit()
// on m = 16 training pairs of the pipeline's shape (dx = 35: 5 sensors × 7,
// dy = 88: 22 joints × 4) followed by one predict(), on a rotating set of
// pre-generated training sets so no run sees warm identical data.
//
//   bench_local_models [benchmark flags]
//
// Benchmarks: <model>/fit_predict for each model (kcca also with the
// polynomial kernel), and <model>/predict alone (model fitted once).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "perf/local_model.h"

namespace {

using troupe::perf::KernelType;
using troupe::perf::LocalModelOptions;
using troupe::perf::TrainingSet;

constexpr int kM = 16, kDx = 35, kDy = 88, kSets = 64;

struct Sets {
  std::vector<double> x, y, q;
  Sets() {
    std::mt19937 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    x.resize(static_cast<std::size_t>(kSets) * kM * kDx);
    y.resize(static_cast<std::size_t>(kSets) * kM * kDy);
    q.resize(static_cast<std::size_t>(kSets) * kDx);
    for (double& v : x) v = 0.3 * n01(rng);
    for (double& v : q) v = 0.3 * n01(rng);
    for (std::size_t i = 0; i < static_cast<std::size_t>(kSets) * kM; ++i)
      for (int j = 0; j < kDy; ++j) y[i * kDy + j] = std::sin(x[i * kDx + static_cast<std::size_t>(j % kDx)] + 0.1 * j);
  }
  TrainingSet set(int s) const {
    return {kM, kDx, kDy, x.data() + static_cast<std::size_t>(s) * kM * kDx,
            y.data() + static_cast<std::size_t>(s) * kM * kDy};
  }
  const double* query(int s) const { return q.data() + static_cast<std::size_t>(s) * kDx; }
};

const Sets& sets() {
  static const Sets s;
  return s;
}

void fit_predict(benchmark::State& state, const std::string& name, KernelType kernel) {
  LocalModelOptions o;
  o.kernel = kernel;
  const auto model = troupe::perf::make_local_model(name, o);
  std::vector<double> y(kDy);
  int s = 0;
  for (auto _ : state) {
    model->fit(sets().set(s));
    model->predict(sets().query(s), y.data());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    s = (s + 1) % kSets;
  }
}

void predict_only(benchmark::State& state, const std::string& name, KernelType kernel) {
  LocalModelOptions o;
  o.kernel = kernel;
  const auto model = troupe::perf::make_local_model(name, o);
  model->fit(sets().set(0));
  std::vector<double> y(kDy);
  int s = 0;
  for (auto _ : state) {
    model->predict(sets().query(s), y.data());
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    s = (s + 1) % kSets;
  }
}

}  // namespace

BENCHMARK_CAPTURE(fit_predict, kcca, std::string("kcca"), KernelType::gaussian)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fit_predict, kcca_polynomial, std::string("kcca"), KernelType::polynomial)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fit_predict, local_pca, std::string("local_pca"), KernelType::gaussian)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fit_predict, local_linear, std::string("local_linear"), KernelType::gaussian)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fit_predict, knn_blend, std::string("knn_blend"), KernelType::gaussian)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(predict_only, kcca, std::string("kcca"), KernelType::gaussian)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(predict_only, local_pca, std::string("local_pca"), KernelType::gaussian)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(predict_only, local_linear, std::string("local_linear"), KernelType::gaussian)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(predict_only, knn_blend, std::string("knn_blend"), KernelType::gaussian)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
