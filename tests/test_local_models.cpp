// The online local models of perf/local_model.h: kcca and its baselines
// local_pca, local_linear, knn_blend.
#include <gtest/gtest.h>

#include "base/error.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "perf/local_model.h"
#include "perf/names.h"

// ---------------------------------------------------------------------------
// Counting allocator. Eigen allocates with std::malloc (not operator new), so
// counting operator new alone would miss it: on glibc the test executable
// interposes the malloc family itself (forwarding to glibc's __libc_*
// entry points); operator new, std::vector and Eigen all end up here. Not
// under AddressSanitizer, which owns malloc there.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define TROUPE_COUNT_ALLOCATIONS 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}
namespace {
std::atomic<long> g_allocations{0};
}
extern "C" {
void* malloc(std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif

namespace {

using troupe::perf::KernelType;
using troupe::perf::LocalModel;
using troupe::perf::LocalModelOptions;
using troupe::perf::make_local_model;
using troupe::perf::TrainingSet;

const std::vector<std::string> kAllModels = {"kcca", "local_pca", "local_linear", "knn_blend"};

// m training pairs, row-major, owned.
struct Data {
  int m = 0, dx = 0, dy = 0;
  std::vector<double> x, y;
  TrainingSet set() const { return {m, dx, dy, x.data(), y.data()}; }
  const double* xi(int i) const { return x.data() + static_cast<std::size_t>(i) * dx; }
  const double* yi(int i) const { return y.data() + static_cast<std::size_t>(i) * dy; }
};

std::vector<double> predict(const LocalModel& model, const double* x, int dy) {
  std::vector<double> y(static_cast<std::size_t>(dy));
  model.predict(x, y.data());
  return y;
}

double distance(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

std::vector<double> output_mean(const Data& d) {
  std::vector<double> mu(static_cast<std::size_t>(d.dy), 0.0);
  for (int i = 0; i < d.m; ++i)
    for (int j = 0; j < d.dy; ++j) mu[j] += d.yi(i)[j] / d.m;
  return mu;
}

// Random data of the pipeline's shape (dx = 35, dy = 88): inputs near a
// point, outputs a smooth function of them.
Data random_data(int m, int dx, int dy, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Data d{m, dx, dy, std::vector<double>(static_cast<std::size_t>(m) * dx),
         std::vector<double>(static_cast<std::size_t>(m) * dy)};
  for (double& v : d.x) v = 0.3 * n01(rng);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < dy; ++j) d.y[static_cast<std::size_t>(i) * dy + j] = std::sin(d.xi(i)[j % dx] + 0.1 * j);
  return d;
}

// ---------------------------------------------------------------------------
// A linear map y = W x + b with x ∈ [-1, 1]^dx.
struct LinearProblem {
  int dx, dy;
  std::vector<double> W, b;
  LinearProblem(int dx_, int dy_, unsigned seed) : dx(dx_), dy(dy_) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    W.resize(static_cast<std::size_t>(dx) * dy);
    b.resize(static_cast<std::size_t>(dy));
    for (double& v : W) v = n01(rng);
    for (double& v : b) v = n01(rng);
  }
  void eval(const double* x, double* y) const {
    for (int j = 0; j < dy; ++j) {
      y[j] = b[j];
      for (int k = 0; k < dx; ++k) y[j] += W[static_cast<std::size_t>(j) * dx + k] * x[k];
    }
  }
  Data sample(int m, std::mt19937& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Data d{m, dx, dy, std::vector<double>(static_cast<std::size_t>(m) * dx),
           std::vector<double>(static_cast<std::size_t>(m) * dy)};
    for (double& v : d.x) v = u(rng);
    for (int i = 0; i < m; ++i) eval(d.xi(i), d.y.data() + static_cast<std::size_t>(i) * dy);
    return d;
  }
};

// Mean prediction error on held-out points, relative to the spread of the
// held-out outputs (mean ‖y − ȳ‖): 0 exact, 1 no better than the mean.
double relative_error(const LocalModel& model, const Data& test) {
  const std::vector<double> mu = output_mean(test);
  double err = 0.0, spread = 0.0;
  for (int i = 0; i < test.m; ++i) {
    const std::vector<double> y = predict(model, test.xi(i), test.dy);
    err += distance(y.data(), test.yi(i), test.dy);
    spread += distance(mu.data(), test.yi(i), test.dy);
  }
  return err / spread;
}

// ---------------------------------------------------------------------------
// A non-linear map on a local neighbourhood of a low-dimensional manifold,
// the situation of the pipeline (the sensor features of nearby poses vary
// along a few directions): x = c + r·L·t ∈ R^7 with t ∈ [-1, 1]^3, and
//   y_j = sin(a_jᵀx + b_j) + ½ x_{j mod 7} x_{(j+3) mod 7}   (j < 12)
struct NonlinearProblem {
  static constexpr int kDx = 7, kDy = 12, kLatent = 3;
  std::vector<double> a, b, c, L;
  double radius = 1.0;
  explicit NonlinearProblem(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    a.resize(kDy * kDx);
    for (double& v : a) v = 0.5 * n01(rng);
    b.resize(kDy);
    for (double& v : b) v = 3.0 * u(rng);
    c.resize(kDx);
    for (double& v : c) v = u(rng);
    L.resize(kDx * kLatent);
    for (double& v : L) v = n01(rng);
  }
  void eval(const double* x, double* y) const {
    for (int j = 0; j < kDy; ++j) {
      double s = b[j];
      for (int k = 0; k < kDx; ++k) s += a[j * kDx + k] * x[k];
      y[j] = std::sin(s) + 0.5 * x[j % kDx] * x[(j + 3) % kDx];
    }
  }
  Data sample(int m, std::mt19937& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Data d{m, kDx, kDy, std::vector<double>(static_cast<std::size_t>(m) * kDx),
           std::vector<double>(static_cast<std::size_t>(m) * kDy)};
    for (int i = 0; i < m; ++i) {
      double t[kLatent];
      for (double& v : t) v = u(rng);
      double* x = d.x.data() + static_cast<std::size_t>(i) * kDx;
      for (int k = 0; k < kDx; ++k) {
        double s = 0.0;
        for (int l = 0; l < kLatent; ++l) s += L[k * kLatent + l] * t[l];
        x[k] = c[k] + radius * s / std::sqrt(double(kLatent));
      }
      eval(x, d.y.data() + static_cast<std::size_t>(i) * kDy);
    }
    return d;
  }
};

// ---------------------------------------------------------------------------

TEST(LocalModels, FactoryMakesEveryNamedModel) {
  EXPECT_EQ(troupe::perf::local_model_names(), kAllModels);
  for (const std::string& name : kAllModels) {
    const auto model = make_local_model(name);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(model->name(), name);
  }
}

// The pipeline's methods by name: each local model is one, under its own name.
TEST(LocalModels, MethodNamesRoundTripAndNameEveryLocalModel) {
  for (const troupe::perf::Method m : troupe::perf::all_methods()) {
    const std::string name(troupe::perf::to_string(m));
    EXPECT_EQ(troupe::perf::parse_method(name), m) << name;
    const bool local = std::find(kAllModels.begin(), kAllModels.end(), name) != kAllModels.end();
    EXPECT_EQ(troupe::perf::is_local_model(m), local) << name;
    if (local) {
      EXPECT_EQ(make_local_model(name)->name(), name);
    }
  }
  EXPECT_EQ(troupe::perf::method_names().size(), 6u);
  EXPECT_THROW((void)troupe::perf::parse_method("KCCA"), troupe::base::Error);
}

TEST(LocalModels, FactoryRejectsUnknownNamesListingTheValidOnes) {
  for (const char* bad : {"kernel_cca", "", "KCCA"}) {
    try {
      make_local_model(bad);
      FAIL() << "no exception for '" << bad << "'";
    } catch (const troupe::base::Error& e) {
      const std::string msg = e.what();
      for (const std::string& name : kAllModels) EXPECT_NE(msg.find(name), std::string::npos) << msg;
    }
  }
}

TEST(LocalModels, FactoryRejectsInvalidOptions) {
  auto with = [](auto change) {
    LocalModelOptions o;
    change(o);
    return o;
  };
  const LocalModelOptions bad[] = {
      with([](LocalModelOptions& o) { o.bases = 0; }),
      with([](LocalModelOptions& o) { o.sigma_scale = 0.0; }),
      with([](LocalModelOptions& o) { o.sigma_scale = std::numeric_limits<double>::quiet_NaN(); }),
      with([](LocalModelOptions& o) { o.kcca_regularization = -1.0; }),
      with([](LocalModelOptions& o) { o.ridge = -1e-3; }),
      with([](LocalModelOptions& o) {
        o.kernel = KernelType::polynomial;
        o.poly_degree = 0;
      }),
      with([](LocalModelOptions& o) {
        o.kernel = KernelType::polynomial;
        o.poly_c = -1.0;
      }),
  };
  for (const LocalModelOptions& o : bad)
    for (const std::string& name : kAllModels) EXPECT_THROW(make_local_model(name, o), troupe::base::Error) << name;
}

TEST(LocalModels, InvalidTrainingSetThrows) {
  const Data d = random_data(4, 3, 2, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x_nan = d.x, y_inf = d.y;
  x_nan[5] = nan;
  y_inf[3] = std::numeric_limits<double>::infinity();
  const TrainingSet bad[] = {
      {0, 3, 2, d.x.data(), d.y.data()},   {-1, 3, 2, d.x.data(), d.y.data()},  {4, 0, 2, d.x.data(), d.y.data()},
      {4, 3, 0, d.x.data(), d.y.data()},   {4, 3, 2, nullptr, d.y.data()},      {4, 3, 2, d.x.data(), nullptr},
      {4, 3, 2, x_nan.data(), d.y.data()}, {4, 3, 2, d.x.data(), y_inf.data()},
  };
  for (const std::string& name : kAllModels) {
    const auto model = make_local_model(name);
    for (const TrainingSet& s : bad) EXPECT_THROW(model->fit(s), troupe::base::Error) << name << " m=" << s.m;
    // Never fitted successfully: predict refuses instead of reading garbage.
    std::vector<double> y(2);
    EXPECT_THROW(model->predict(d.xi(0), y.data()), std::logic_error) << name;
  }
}

TEST(LocalModels, SinglePairPredictsItsOutput) {
  const Data d = random_data(1, 35, 88, 2);
  const Data other = random_data(1, 35, 88, 3);
  for (const std::string& name : kAllModels) {
    const auto model = make_local_model(name);
    model->fit(d.set());
    for (const double* x : {d.xi(0), other.xi(0)}) {
      const std::vector<double> y = predict(*model, x, d.dy);
      for (int j = 0; j < d.dy; ++j) ASSERT_DOUBLE_EQ(y[j], d.yi(0)[j]) << name << " j=" << j;
    }
  }
}

TEST(LocalModels, LinearRidgeReproducesALinearMap) {
  const LinearProblem p(5, 8, 11);
  std::mt19937 rng(12);
  const Data train = p.sample(16, rng), test = p.sample(50, rng);
  LocalModelOptions o;
  o.ridge = 1e-10;
  const auto exact = make_local_model("local_linear", o);
  exact->fit(train.set());
  EXPECT_LT(relative_error(*exact, test), 1e-7);
  // The default ridge (1e-3 of the mean input scatter) shrinks a little.
  const auto shrunk = make_local_model("local_linear");
  shrunk->fit(train.set());
  EXPECT_LT(relative_error(*shrunk, test), 1e-2);
}

TEST(LocalModels, LocalPcaWithEnoughBasesReproducesALinearMap) {
  const LinearProblem p(5, 8, 21);
  std::mt19937 rng(22);
  const Data train = p.sample(16, rng), test = p.sample(50, rng);
  LocalModelOptions o;
  o.bases = 5;  // = dx = rank of the inputs and of the outputs
  o.ridge = 1e-10;
  const auto model = make_local_model("local_pca", o);
  model->fit(train.set());
  EXPECT_LT(relative_error(*model, test), 1e-7);
  // Fewer bases than the rank lose information: clearly worse.
  o.bases = 2;
  const auto truncated = make_local_model("local_pca", o);
  truncated->fit(train.set());
  EXPECT_GT(relative_error(*truncated, test), 0.1);
}

TEST(LocalModels, KccaIsCloseOnALinearMap) {
  const LinearProblem p(5, 8, 31);
  std::mt19937 rng(32);
  const Data train = p.sample(16, rng), test = p.sample(50, rng);
  // Gaussian kernels: a non-linear model of a linear map from 16 samples in
  // 5-D, close but not exact. With the default width (σ = the RMS distance of
  // the inputs to their mean) the kernel is fairly local and 5 bases keep a
  // coarse picture; a wider kernel and more bases come close.
  const auto gaussian = make_local_model("kcca");
  gaussian->fit(train.set());
  const double e_default = relative_error(*gaussian, test);
  RecordProperty("kcca_gaussian_default_linear_relative_error", std::to_string(e_default));
  EXPECT_LT(e_default, 0.5);
  LocalModelOptions wide;
  wide.sigma_scale = 4.0;
  wide.bases = 10;
  const auto wide_model = make_local_model("kcca", wide);
  wide_model->fit(train.set());
  const double e_wide = relative_error(*wide_model, test);
  RecordProperty("kcca_gaussian_wide_linear_relative_error", std::to_string(e_wide));
  EXPECT_LT(e_wide, 0.06);
  // Polynomial kernel of degree 1 = regularised linear CCA regression: with
  // as many bases as the rank, exact up to the regularisation.
  LocalModelOptions o;
  o.kernel = KernelType::polynomial;
  o.poly_degree = 1;
  o.bases = 5;
  o.ridge = 1e-10;
  o.kcca_regularization = 1e-10;
  const auto linear = make_local_model("kcca", o);
  linear->fit(train.set());
  EXPECT_LT(relative_error(*linear, test), 1e-5);
}

TEST(LocalModels, RegressionModelsReproduceTheTrainingOutputMean) {
  const Data d = random_data(16, 35, 88, 41);
  const std::vector<double> mu = output_mean(d);
  for (const char* name : {"kcca", "local_pca", "local_linear"}) {
    const auto model = make_local_model(name);
    model->fit(d.set());
    std::vector<double> avg(88, 0.0);
    for (int i = 0; i < d.m; ++i) {
      const std::vector<double> y = predict(*model, d.xi(i), d.dy);
      for (int j = 0; j < d.dy; ++j) avg[j] += y[j] / d.m;
    }
    for (int j = 0; j < d.dy; ++j) EXPECT_NEAR(avg[j], mu[j], 1e-9) << name << " j=" << j;
  }
}

TEST(LocalModels, KccaBeatsLinearModelsOnANonlinearMap) {
  constexpr int kSeeds = 10;
  double kcca_sum = 0.0, linear_sum = 0.0, pca_sum = 0.0;
  int kcca_wins = 0;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const NonlinearProblem p(seed);
    std::mt19937 rng(1000 + seed);
    const Data train = p.sample(16, rng), test = p.sample(200, rng);
    double e[3];
    const char* names[3] = {"kcca", "local_linear", "local_pca"};
    for (int k = 0; k < 3; ++k) {
      const auto model = make_local_model(names[k]);
      model->fit(train.set());
      e[k] = relative_error(*model, test);
    }
    kcca_sum += e[0];
    linear_sum += e[1];
    pca_sum += e[2];
    kcca_wins += (e[0] < e[1] && e[0] < e[2]) ? 1 : 0;
  }
  RecordProperty("kcca_mean_relative_error", std::to_string(kcca_sum / kSeeds));
  RecordProperty("local_linear_mean_relative_error", std::to_string(linear_sum / kSeeds));
  RecordProperty("local_pca_mean_relative_error", std::to_string(pca_sum / kSeeds));
  EXPECT_LT(kcca_sum, 0.8 * linear_sum);
  EXPECT_LT(kcca_sum, 0.8 * pca_sum);
  EXPECT_EQ(kcca_wins, kSeeds);
  // And it has learnt something: well below predicting the mean.
  EXPECT_LT(kcca_sum / kSeeds, 0.5);
}

TEST(LocalModels, PolynomialKcca) {
  const NonlinearProblem p(7);
  std::mt19937 rng(77);
  const Data train = p.sample(16, rng), test = p.sample(200, rng);
  LocalModelOptions o;
  o.kernel = KernelType::polynomial;  // (ãᵀb̃ + 1)^5 on standardised points
  const auto model = make_local_model("kcca", o);
  model->fit(train.set());
  const double e = relative_error(*model, test);
  RecordProperty("kcca_polynomial_relative_error", std::to_string(e));
  EXPECT_LT(e, 0.8);
}

TEST(LocalModels, KnnBlendInterpolatesTheTrainingPairs) {
  const Data d = random_data(16, 35, 88, 51);
  const auto model = make_local_model("knn_blend");
  model->fit(d.set());
  for (int i = 0; i < d.m; ++i) {
    const std::vector<double> y = predict(*model, d.xi(i), d.dy);
    for (int j = 0; j < d.dy; ++j) ASSERT_EQ(y[j], d.yi(i)[j]) << "i=" << i << " j=" << j;
  }
  // Elsewhere a convex combination: every coordinate within the training range.
  const Data q = random_data(20, 35, 88, 52);
  for (int i = 0; i < q.m; ++i) {
    const std::vector<double> y = predict(*model, q.xi(i), q.dy);
    for (int j = 0; j < d.dy; ++j) {
      double lo = d.yi(0)[j], hi = lo;
      for (int k = 1; k < d.m; ++k) lo = std::min(lo, d.yi(k)[j]), hi = std::max(hi, d.yi(k)[j]);
      EXPECT_GE(y[j], lo - 1e-12);
      EXPECT_LE(y[j], hi + 1e-12);
    }
  }
}

TEST(LocalModels, KnnBlendWeightsAreInverseSquaredDistances) {
  // Two pairs in 1-D: x = 0 → y = 0, x = 1 → y = 10. At x = 0.25 the weights
  // are 1/0.0625 and 1/0.5625, i.e. 0.9 and 0.1 (ε = 1e-9·s² is negligible).
  const std::vector<double> x = {0.0, 1.0}, y = {0.0, 10.0};
  const auto model = make_local_model("knn_blend");
  model->fit({2, 1, 1, x.data(), y.data()});
  double q = 0.25, out = -1.0;
  model->predict(&q, &out);
  EXPECT_NEAR(out, 1.0, 1e-6);
  q = 0.5;
  model->predict(&q, &out);
  EXPECT_NEAR(out, 5.0, 1e-9);
  q = 1e6;  // far away: the nearer pair dominates, still a blend
  model->predict(&q, &out);
  EXPECT_GT(out, 5.0);
  EXPECT_LT(out, 10.0);
}

TEST(LocalModels, ConstantInputsPredictTheOutputMean) {
  Data d = random_data(12, 35, 88, 61);
  for (int i = 1; i < d.m; ++i) std::copy(d.xi(0), d.xi(0) + d.dx, d.x.begin() + static_cast<std::ptrdiff_t>(i) * d.dx);
  const std::vector<double> mu = output_mean(d);
  const Data q = random_data(1, 35, 88, 62);
  for (const std::string& name : kAllModels) {
    const auto model = make_local_model(name);
    model->fit(d.set());
    for (const double* x : {d.xi(0), q.xi(0)}) {
      const std::vector<double> y = predict(*model, x, d.dy);
      for (int j = 0; j < d.dy; ++j) ASSERT_NEAR(y[j], mu[j], 1e-12) << name << " j=" << j;
    }
  }
}

TEST(LocalModels, ConstantOutputsArePredictedExactly) {
  Data d = random_data(16, 35, 88, 63);
  for (int i = 1; i < d.m; ++i) std::copy(d.yi(0), d.yi(0) + d.dy, d.y.begin() + static_cast<std::ptrdiff_t>(i) * d.dy);
  const Data q = random_data(3, 35, 88, 64);
  for (const std::string& name : kAllModels) {
    const auto model = make_local_model(name);
    model->fit(d.set());
    for (int i = 0; i < q.m; ++i) {
      const std::vector<double> y = predict(*model, q.xi(i), d.dy);
      for (int j = 0; j < d.dy; ++j) ASSERT_NEAR(y[j], d.yi(0)[j], 1e-12) << name << " j=" << j;
    }
  }
}

TEST(LocalModels, DuplicatedPairsGiveFiniteOutputs) {
  // 8 distinct pairs, each twice (the current and the previous frame's
  // neighbours overlap), plus two near-duplicates.
  const Data base = random_data(8, 35, 88, 71);
  Data d{16, 35, 88, {}, {}};
  for (int r = 0; r < 2; ++r) {
    d.x.insert(d.x.end(), base.x.begin(), base.x.end());
    d.y.insert(d.y.end(), base.y.begin(), base.y.end());
  }
  d.x[8 * 35] += 1e-13;
  d.x[9 * 35 + 4] -= 1e-9;
  const Data q = random_data(10, 35, 88, 72);
  for (const std::string& name : kAllModels) {
    for (KernelType kernel : {KernelType::gaussian, KernelType::polynomial}) {
      LocalModelOptions o;
      o.kernel = kernel;
      const auto model = make_local_model(name, o);
      model->fit(d.set());
      for (int i = 0; i < q.m; ++i) EXPECT_TRUE(all_finite(predict(*model, q.xi(i), d.dy))) << name;
      for (int i = 0; i < d.m; ++i) EXPECT_TRUE(all_finite(predict(*model, d.xi(i), d.dy))) << name;
    }
  }
  // Duplicating every pair doubles the scatter and the scale-relative ridge
  // alike: the ridge solution does not change.
  Data exact_dup{16, 35, 88, {}, {}};
  for (int r = 0; r < 2; ++r) {
    exact_dup.x.insert(exact_dup.x.end(), base.x.begin(), base.x.end());
    exact_dup.y.insert(exact_dup.y.end(), base.y.begin(), base.y.end());
  }
  const auto once = make_local_model("local_linear"), twice = make_local_model("local_linear");
  once->fit(base.set());
  twice->fit(exact_dup.set());
  for (int i = 0; i < q.m; ++i) {
    const std::vector<double> a = predict(*once, q.xi(i), 88), b = predict(*twice, q.xi(i), 88);
    for (int j = 0; j < 88; ++j) EXPECT_NEAR(a[j], b[j], 1e-9);
  }
}

TEST(LocalModels, EverySizeFromOneToSixteenAndBeyondIsFinite) {
  // m up to 16 (the pipeline), and 40 (past the fixed-capacity workspaces).
  const Data q = random_data(5, 35, 88, 81);
  for (const std::string& name : kAllModels) {
    for (KernelType kernel : {KernelType::gaussian, KernelType::polynomial}) {
      LocalModelOptions o;
      o.kernel = kernel;
      const auto model = make_local_model(name, o);
      for (int m : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 40, 9}) {
        const Data d = random_data(m, 35, 88, 100 + static_cast<unsigned>(m));
        model->fit(d.set());
        for (int i = 0; i < q.m; ++i) ASSERT_TRUE(all_finite(predict(*model, q.xi(i), 88))) << name << " m=" << m;
      }
    }
  }
  // The large-m path computes the same thing: a linear map from 40 pairs.
  const LinearProblem p(5, 8, 82);
  std::mt19937 rng(83);
  const Data train = p.sample(40, rng), test = p.sample(20, rng);
  LocalModelOptions o;
  o.ridge = 1e-10;
  const auto model = make_local_model("local_linear", o);
  model->fit(train.set());
  EXPECT_LT(relative_error(*model, test), 1e-7);
}

TEST(LocalModels, ExtremeQueriesStayFinite) {
  const Data d = random_data(16, 35, 88, 91);
  const std::vector<double> mu = output_mean(d);
  std::vector<double> far(35, 1e150), nan_q(35, 0.0);
  nan_q[3] = std::numeric_limits<double>::quiet_NaN();
  for (const std::string& name : kAllModels) {
    const auto model = make_local_model(name);
    model->fit(d.set());
    EXPECT_TRUE(all_finite(predict(*model, far.data(), 88))) << name;
    // A NaN query falls back to the training-output mean.
    const std::vector<double> y = predict(*model, nan_q.data(), 88);
    for (int j = 0; j < 88; ++j) ASSERT_NEAR(y[j], mu[j], 1e-12) << name << " j=" << j;
  }
}

TEST(LocalModels, PredictionsDoNotDependOnTheInputUnits) {
  // σ, κ, λ and ε are all relative to the data's spread: metres or
  // millimetres give the same prediction.
  const Data d = random_data(16, 35, 88, 95);
  const Data q = random_data(4, 35, 88, 96);
  Data scaled = d, q_scaled = q;
  for (double& v : scaled.x) v *= 1000.0;
  for (double& v : q_scaled.x) v *= 1000.0;
  for (const std::string& name : kAllModels) {
    for (KernelType kernel : {KernelType::gaussian, KernelType::polynomial}) {
      LocalModelOptions o;
      o.kernel = kernel;
      const auto a = make_local_model(name, o), b = make_local_model(name, o);
      a->fit(d.set());
      b->fit(scaled.set());
      for (int i = 0; i < q.m; ++i) {
        const std::vector<double> ya = predict(*a, q.xi(i), 88), yb = predict(*b, q_scaled.xi(i), 88);
        for (int j = 0; j < 88; ++j) ASSERT_NEAR(ya[j], yb[j], 1e-7) << name << " j=" << j;
      }
    }
  }
}

TEST(LocalModels, RefitAndPredictDoNotAllocate) {
#ifndef TROUPE_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc and no AddressSanitizer";
#else
  // The counter works (a direct malloc, Eigen's path; operator new goes
  // through malloc too, checked by the first fit below).
  {
    const long before = g_allocations.load();
    // Through volatile pointers, so the compiler cannot elide the pair.
    void* (*volatile do_malloc)(std::size_t) = &std::malloc;
    void (*volatile do_free)(void*) = &std::free;
    do_free(do_malloc(64));
    ASSERT_EQ(g_allocations.load() - before, 1);
  }
  constexpr int kDx = 35, kDy = 88, kRounds = 100;
  const Data first = random_data(16, kDx, kDy, 200);
  std::vector<Data> sets;
  std::mt19937 rng(201);
  std::uniform_int_distribution<int> size(2, 16);
  for (int r = 0; r < kRounds; ++r) sets.push_back(random_data(size(rng), kDx, kDy, 300 + static_cast<unsigned>(r)));
  const Data q = random_data(kRounds, kDx, kDy, 202);
  std::vector<double> y(kDy);
  for (const std::string& name : kAllModels) {
    for (KernelType kernel : {KernelType::gaussian, KernelType::polynomial}) {
      LocalModelOptions o;
      o.kernel = kernel;
      const auto model = make_local_model(name, o);
      const long before_first = g_allocations.load();
      model->fit(first.set());
      model->predict(q.xi(0), y.data());
      const long first_fit = g_allocations.load() - before_first;
      EXPECT_GT(first_fit, 0) << name << ": the first fit sizes its workspaces";
      const long before = g_allocations.load();
      for (int r = 0; r < kRounds; ++r) {
        model->fit(sets[r].set());
        model->predict(q.xi(r), y.data());
      }
      const long after = g_allocations.load();
      EXPECT_EQ(after - before, 0) << name << (kernel == KernelType::gaussian ? " gaussian" : " polynomial")
                                   << ": allocations in " << kRounds << " refits (first fit made " << first_fit << ")";
    }
  }
#endif
}

}  // namespace
