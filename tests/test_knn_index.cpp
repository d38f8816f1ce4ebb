// The k-NN back-ends (src/perf/knn_index.h): exact answers where a back-end
// is exact, edge cases, serialise/restore, the factory's errors, and that a
// query does not allocate.
#include <gtest/gtest.h>

#include "base/error.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "perf/knn_index.h"

// ---------------------------------------------------------------------------
// Counting global operator new: counts only while g_counting is set.
namespace {
std::atomic<long> g_news{0};
std::atomic<bool> g_counting{false};

void* counted_alloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_alloc(size); }
void* operator new[](std::size_t size) { return counted_alloc(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using troupe::perf::default_knn_index;
using troupe::perf::knn_index_names;
using troupe::perf::KnnIndex;
using troupe::perf::make_knn_index;
using troupe::perf::Neighbor;

// Back-ends that return the exact k nearest. "hnsw" is approximate, except
// on databases of at most 256 points, where it scans.
bool is_exact(const std::string& name) { return name != "hnsw"; }
constexpr std::int64_t kHnswExactBelow = 256;

// Back-ends whose query allocates (documented in knn_ann.cpp): ANN's
// annkSearch news its k-best list on every call.
bool allocates_per_query(const std::string& name) { return name == "ann"; }

struct Points {
  std::int64_t n = 0;
  int dim = 0;
  std::vector<float> v;  // #n by #dim
  const float* row(std::int64_t i) const { return v.data() + i * dim; }
};

Points uniform_points(std::int64_t n, int dim, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  Points p{n, dim, std::vector<float>(static_cast<std::size_t>(n * dim))};
  for (float& x : p.v) x = u(rng);
  return p;
}

// Motion-like: a few smooth curves in a 3-d latent space, mapped linearly
// into #dim with a little noise (consecutive rows are near-duplicates).
Points curve_points(std::int64_t n, int dim, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> map(static_cast<std::size_t>(3 * dim));
  for (double& m : map) m = g(rng);
  Points p{n, dim, std::vector<float>(static_cast<std::size_t>(n * dim))};
  double z[3] = {0, 0, 0}, vz[3] = {0, 0, 0};
  for (std::int64_t i = 0; i < n; ++i) {
    if (i % 500 == 0)
      for (int a = 0; a < 3; ++a) z[a] = 2 * g(rng);  // a new "clip"
    for (int a = 0; a < 3; ++a) {
      vz[a] = 0.95 * vz[a] + 0.02 * g(rng);
      z[a] += vz[a];
    }
    for (int d = 0; d < dim; ++d) {
      double x = 0.01 * g(rng);
      for (int a = 0; a < 3; ++a) x += map[static_cast<std::size_t>(a * dim + d)] * std::sin(z[a] + d);
      p.v[static_cast<std::size_t>(i * dim + d)] = static_cast<float>(x);
    }
  }
  return p;
}

std::vector<float> near_row(const Points& p, std::int64_t i, float noise, std::mt19937& rng) {
  std::normal_distribution<float> g(0, noise);
  std::vector<float> q(p.row(i), p.row(i) + p.dim);
  for (float& x : q) x += g(rng);
  return q;
}

double distance2(const float* a, const float* b, int dim) {
  double s = 0;
  for (int d = 0; d < dim; ++d) {
    const double t = static_cast<double>(a[d]) - b[d];
    s += t * t;
  }
  return s;
}

// The k smallest squared distances to q, in double, ascending.
std::vector<double> reference_distances(const Points& p, const float* q, int k) {
  std::vector<double> d(static_cast<std::size_t>(p.n));
  for (std::int64_t i = 0; i < p.n; ++i) d[static_cast<std::size_t>(i)] = distance2(q, p.row(i), p.dim);
  std::sort(d.begin(), d.end());
  d.resize(static_cast<std::size_t>(std::min<std::int64_t>(k, p.n)));
  return d;
}

bool close(double a, double b) { return std::fabs(a - b) <= 1e-5 * std::max(a, b) + 1e-6; }

// A result is well-formed: `got` entries, valid distinct indices, each
// distance the true one of its index, nearest first.
void expect_well_formed(const Points& p, const float* q, const Neighbor* out, int got, const std::string& what) {
  std::set<std::int32_t> seen;
  for (int i = 0; i < got; ++i) {
    ASSERT_GE(out[i].index, 0) << what;
    ASSERT_LT(out[i].index, p.n) << what;
    EXPECT_TRUE(seen.insert(out[i].index).second) << what << ": index " << out[i].index << " twice";
    EXPECT_TRUE(close(out[i].distance2, distance2(q, p.row(out[i].index), p.dim)))
        << what << ": distance of " << out[i].index << " is " << out[i].distance2;
    if (i > 0) {
      EXPECT_LE(out[i - 1].distance2, out[i].distance2) << what << ": not nearest first at " << i;
    }
  }
}

// Exact: well-formed and the distances are the k smallest (ties and
// duplicates may pick other indices at the same distance).
void expect_exact(const Points& p, const float* q, const Neighbor* out, int got, int k, const std::string& what) {
  const std::vector<double> ref = reference_distances(p, q, k);
  ASSERT_EQ(got, static_cast<int>(ref.size())) << what;
  expect_well_formed(p, q, out, got, what);
  for (int i = 0; i < got; ++i)
    EXPECT_TRUE(close(out[i].distance2, ref[static_cast<std::size_t>(i)]))
        << what << ": neighbour " << i << " at " << out[i].distance2 << ", the exact one at "
        << ref[static_cast<std::size_t>(i)];
}

// Fraction of returned neighbours within the exact k-th distance.
double recall(const Points& p, const float* q, const Neighbor* out, int got, int k) {
  const std::vector<double> ref = reference_distances(p, q, k);
  int hit = 0;
  for (int i = 0; i < got; ++i)
    if (out[i].distance2 <= ref.back() * (1 + 1e-5) + 1e-7) ++hit;
  return static_cast<double>(hit) / static_cast<double>(ref.size());
}

std::unique_ptr<KnnIndex> built(const std::string& name, const Points& p) {
  auto index = make_knn_index(name);
  index->build(p.v.data(), p.n, p.dim, {});
  return index;
}

// ---------------------------------------------------------------------------

TEST(KnnFactory, NamesDefaultAndUnknown) {
  const std::vector<std::string> names = knn_index_names();
  for (const char* expected : {"scan", "nanoflann", "pca-kdtree", "hnsw", "ann"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  EXPECT_NE(std::find(names.begin(), names.end(), std::string(default_knn_index())), names.end());
  for (const auto& n : names) {
    EXPECT_EQ(make_knn_index(n)->name(), n);
    const auto backend = troupe::perf::parse_knn_backend(n);
    EXPECT_EQ(troupe::perf::to_string(backend), n);
    EXPECT_EQ(make_knn_index(backend)->name(), n);
  }
  EXPECT_EQ(troupe::perf::to_string(troupe::perf::default_knn_backend()), default_knn_index());
  try {
    make_knn_index("kd-forest");
    FAIL() << "no exception for an unknown name";
  } catch (const troupe::base::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("kd-forest"), std::string::npos) << what;
    for (const auto& n : names) EXPECT_NE(what.find(n), std::string::npos) << what << " lacks " << n;
  }
}

class KnnBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(KnnBackend, ExactOnSmallRandomData) {
  const std::string name = GetParam();
  for (const int dim : {1, 3, 7, 50, 95}) {
    const Points p = uniform_points(kHnswExactBelow, dim, 10u + static_cast<std::uint32_t>(dim));
    const auto index = built(name, p);
    std::mt19937 rng(7);
    for (int t = 0; t < 40; ++t) {
      const std::vector<float> q = t % 2 ? near_row(p, t * 5, 0.05f, rng) : uniform_points(1, dim, 100u + t).v;
      for (const int k : {1, 8, 20}) {
        std::vector<Neighbor> out(static_cast<std::size_t>(k));
        const int got = index->query(q.data(), k, out.data());
        expect_exact(p, q.data(), out.data(), got, k, name + " dim " + std::to_string(dim) + " k " + std::to_string(k));
      }
    }
  }
}

TEST_P(KnnBackend, ExactDistancesAreTheScansBitForBit) {
  const std::string name = GetParam();
  if (!is_exact(name)) GTEST_SKIP() << name << " is approximate";
  const Points p = curve_points(3000, 20, 3);
  const auto index = built(name, p);
  const auto scan = built("scan", p);
  std::mt19937 rng(11);
  for (int t = 0; t < 100; ++t) {
    const std::vector<float> q = near_row(p, (t * 29) % p.n, 0.02f, rng);
    Neighbor a[8], b[8];
    ASSERT_EQ(index->query(q.data(), 8, a), 8);
    ASSERT_EQ(scan->query(q.data(), 8, b), 8);
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(a[i].index, b[i].index) << name << " query " << t << " rank " << i;
      EXPECT_EQ(a[i].distance2, b[i].distance2) << name << " query " << t << " rank " << i;
    }
  }
}

TEST_P(KnnBackend, GraphSizedDataRecall) {
  const std::string name = GetParam();
  const Points p = curve_points(5000, 24, 5);
  const auto index = built(name, p);
  std::mt19937 rng(13);
  double sum = 0;
  const int queries = 200;
  for (int t = 0; t < queries; ++t) {
    const std::vector<float> q = near_row(p, (t * 97) % p.n, 0.02f, rng);
    Neighbor out[8];
    const int got = index->query(q.data(), 8, out);
    ASSERT_EQ(got, 8);
    expect_well_formed(p, q.data(), out, got, name);
    if (is_exact(name)) expect_exact(p, q.data(), out, got, 8, name);
    sum += recall(p, q.data(), out, got, 8);
  }
  std::printf("  %s: recall@8 %.4f on 5000 curve points\n", name.c_str(), sum / queries);
  EXPECT_GE(sum / queries, is_exact(name) ? 1.0 : 0.97) << name;
}

TEST_P(KnnBackend, HintsNeverHurtAndExactAnswersStayExact) {
  // A tracked query: far from the data (off the curves) and moving along a
  // clip; the hints are the previous query's answer. Hints out of range are
  // ignored.
  const std::string name = GetParam();
  const Points p = curve_points(5000, 24, 7);
  const auto index = built(name, p);
  std::mt19937 rng(17);
  double plain = 0, hinted = 0;
  Neighbor previous[8];
  int previous_count = 0;
  const int queries = 300;
  for (int t = 0; t < queries; ++t) {
    const std::vector<float> q = near_row(p, 1000 + t, 0.3f, rng);
    Neighbor a[8], b[10];
    const int got_a = index->query(q.data(), 8, a);
    Neighbor hints[10];
    std::copy(previous, previous + previous_count, hints);
    hints[previous_count] = Neighbor{-5, 0};
    hints[previous_count + 1] = Neighbor{static_cast<std::int32_t>(p.n + 3), 0};
    const int got_b = index->query_near(q.data(), 8, b, hints, previous_count + 2);
    ASSERT_EQ(got_a, 8);
    ASSERT_EQ(got_b, 8);
    expect_well_formed(p, q.data(), b, got_b, name + " with hints");
    if (is_exact(name)) expect_exact(p, q.data(), b, got_b, 8, name + " with hints");
    plain += recall(p, q.data(), a, got_a, 8);
    hinted += recall(p, q.data(), b, got_b, 8);
    std::copy(b, b + got_b, previous);
    previous_count = got_b;
  }
  std::printf("  %s: recall@8 %.4f plain, %.4f with hints (tracked queries off the data)\n", name.c_str(),
              plain / queries, hinted / queries);
  EXPECT_GE(hinted, plain - 1e-9) << name;
  EXPECT_EQ(index->query_near(p.row(0), 8, previous, nullptr, 0), 8);
}

TEST_P(KnnBackend, BuildWithThreads) {
  const std::string name = GetParam();
  const Points p = curve_points(3000, 16, 7);
  auto index = make_knn_index(name);
  index->build(p.v.data(), p.n, p.dim, troupe::perf::KnnBuildOptions{2});
  std::mt19937 rng(17);
  double sum = 0;
  for (int t = 0; t < 100; ++t) {
    const std::vector<float> q = near_row(p, (t * 31) % p.n, 0.02f, rng);
    Neighbor out[8];
    const int got = index->query(q.data(), 8, out);
    if (is_exact(name))
      expect_exact(p, q.data(), out, got, 8, name);
    else
      expect_well_formed(p, q.data(), out, got, name);
    sum += recall(p, q.data(), out, got, 8);
  }
  EXPECT_GE(sum / 100, is_exact(name) ? 1.0 : 0.97) << name;
}

TEST_P(KnnBackend, KAboveNAndSinglePointAndEmpty) {
  const std::string name = GetParam();
  const Points five = uniform_points(5, 4, 21);
  const auto index = built(name, five);
  const std::vector<float> q = uniform_points(1, 4, 22).v;
  Neighbor out[12];
  const int got = index->query(q.data(), 12, out);
  expect_exact(five, q.data(), out, got, 12, name + " k > n");
  EXPECT_EQ(got, 5);
  EXPECT_EQ(index->query(q.data(), 0, out), 0);

  const Points one = uniform_points(1, 4, 23);
  const auto single = built(name, one);
  ASSERT_EQ(single->query(q.data(), 8, out), 1);
  EXPECT_EQ(out[0].index, 0);
  EXPECT_TRUE(close(out[0].distance2, distance2(q.data(), one.row(0), 4)));
  ASSERT_EQ(single->query(one.row(0), 1, out), 1);
  EXPECT_EQ(out[0].distance2, 0.0f);

  const Points none{0, 4, {}};
  const auto empty = built(name, none);
  EXPECT_EQ(empty->query(q.data(), 8, out), 0);
}

TEST_P(KnnBackend, DuplicatePoints) {
  const std::string name = GetParam();
  // Small (exact for every back-end) and graph-sized; every point three times.
  for (const std::int64_t distinct : {std::int64_t{60}, std::int64_t{1500}}) {
    const Points base = curve_points(distinct, 10, 31);
    Points p{3 * distinct, 10, {}};
    for (int copy = 0; copy < 3; ++copy) p.v.insert(p.v.end(), base.v.begin(), base.v.end());
    const auto index = built(name, p);
    const bool exact = is_exact(name) || p.n <= kHnswExactBelow;
    std::mt19937 rng(37);
    double sum = 0;
    const int queries = 60;
    for (int t = 0; t < queries; ++t) {
      const std::int64_t src = (t * 13) % distinct;
      const std::vector<float> q =
          t % 2 ? near_row(p, src, 0.01f, rng) : std::vector<float>(p.row(src), p.row(src) + p.dim);
      Neighbor out[8];
      const int got = index->query(q.data(), 8, out);
      const std::string what = name + " duplicates, " + std::to_string(p.n) + " points";
      if (exact)
        expect_exact(p, q.data(), out, got, 8, what);
      else
        expect_well_formed(p, q.data(), out, got, what);
      sum += recall(p, q.data(), out, got, 8);
      if (t % 2 == 0) {  // the query is a database row: its three copies come first, at distance 0
        ASSERT_GE(got, 3);
        for (int i = 0; i < 3; ++i) EXPECT_EQ(out[i].distance2, 0.0f) << what;
      }
    }
    EXPECT_GE(sum / queries, exact ? 1.0 : 0.95) << name << " " << p.n;
  }
}

TEST_P(KnnBackend, SerializeRestoreGivesIdenticalResults) {
  const std::string name = GetParam();
  for (const std::int64_t n : {std::int64_t{200}, std::int64_t{4000}}) {
    const Points p = curve_points(n, 16, 41);
    const auto index = built(name, p);
    const std::string bytes = index->serialize();
    auto restored = make_knn_index(name);
    restored->restore(bytes, p.v.data(), p.n, p.dim);
    EXPECT_TRUE(restored->serialize() == bytes) << name << ": serialize() after restore() differs";
    std::mt19937 rng(43);
    for (int t = 0; t < 100; ++t) {
      const std::vector<float> q = near_row(p, (t * 37) % p.n, 0.03f, rng);
      Neighbor a[8], b[8];
      const int ga = index->query(q.data(), 8, a);
      const int gb = restored->query(q.data(), 8, b);
      ASSERT_EQ(ga, gb);
      for (int i = 0; i < ga; ++i) {
        EXPECT_EQ(a[i].index, b[i].index) << name << " n " << n << " query " << t;
        EXPECT_EQ(a[i].distance2, b[i].distance2) << name << " n " << n << " query " << t;
      }
    }
    // Other points, damaged or foreign bytes: refused.
    auto other = make_knn_index(name);
    EXPECT_THROW(other->restore(bytes, p.v.data(), p.n - 1, p.dim), std::exception) << name;
    EXPECT_THROW(other->restore(bytes, p.v.data(), p.n, p.dim + 1), std::exception) << name;
    EXPECT_THROW(other->restore(bytes.substr(0, bytes.size() / 2), p.v.data(), p.n, p.dim), std::exception) << name;
    if (bytes.size() > 40) {
      std::string damaged = bytes;
      damaged[damaged.size() - 1] = static_cast<char>(damaged.back() ^ 0x5a);
      EXPECT_THROW(other->restore(damaged, p.v.data(), p.n, p.dim), std::exception) << name;
    }
    const std::string foreign = built(name == "scan" ? "nanoflann" : "scan", p)->serialize();
    EXPECT_THROW(other->restore(foreign, p.v.data(), p.n, p.dim), std::exception) << name;
  }
}

TEST_P(KnnBackend, QueryDoesNotAllocate) {
  const std::string name = GetParam();
  const Points p = curve_points(4000, 50, 51);
  const auto index = built(name, p);
  std::mt19937 rng(53);
  std::vector<std::vector<float>> queries;
  for (int t = 0; t < 100; ++t) queries.push_back(near_row(p, (t * 41) % p.n, 0.02f, rng));
  Neighbor out[8];
  for (int t = 0; t < 10; ++t) index->query(queries[static_cast<std::size_t>(t)].data(), 8, out);  // warm-up
  g_news = 0;
  g_counting = true;
  for (const auto& q : queries) index->query(q.data(), 8, out);
  g_counting = false;
  const long news = g_news;
  if (allocates_per_query(name)) {
    std::printf("  %s: %ld allocations in %zu queries (documented: this back-end allocates per query)\n", name.c_str(),
                news, queries.size());
    RecordProperty("allocations_per_100_queries", static_cast<int>(news));
  } else {
    EXPECT_EQ(news, 0) << name << " allocated during queries";
  }
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(All, KnnBackend, ::testing::ValuesIn(knn_index_names()), param_name);

}  // namespace
