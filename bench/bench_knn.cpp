// k-NN back-ends compared on one core: build time, serialised size, restore
// time, query time (mean and p99) and recall@k against the exact scan.
//
//   bench_knn [FEATURES] [--queries Q] [--noise S] [--k K] [--backends a,b,...]
//             [--n N] [--features 3|6] [--threads T] [--passes P] [--seed S]
//
// FEATURES is a feature matrix file: two little-endian int64 (n, dim), then
// n*dim little-endian float32, row-major (the weighted query features of a
// motion database). Without it, a synthetic stand-in is generated: N frames
// (default 140,000) of 5 sensors × [position 3, quaternion 4, velocity 3]
// (--features 6 adds angular velocity, acceleration, angular acceleration:
// 95 dims) driven by a 10-dimensional latent motion (periodic primitives,
// cross-fades, holds) at 30 fps, each feature type normalised to unit RMS
// and weighted (0.6, 0.2, 0.2, ...) like the thesis's first try (§3.4.1).
//
// Two query sets, Q each (default 1000):
//   noisy     database rows plus Gaussian noise of S (default 0.02) times each
//             dimension's standard deviation;
//   held-out  rows taken out of the database before building: 20 contiguous
//             blocks spread over the file (a block is a short piece of motion
//             the index has not seen, like a new performance).
// Every back-end is built, serialised, restored into a fresh object, and the
// restored one is queried (so restore is exercised too). Each query is timed
// on its own; the query set runs P times (default 3) and a query's time is its
// least over the passes (other processes' preemption left out, caches as cold
// as in one pass). recall = mean |result ∩ scan result| / k; recall~ counts a
// result as correct when its distance is within the scan's k-th distance
// (ties and float rounding can make an exact answer differ in indices).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "perf/knn_index.h"

namespace {

using troupe::perf::KnnIndex;
using troupe::perf::Neighbor;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Matrix {
  std::int64_t n = 0;
  int dim = 0;
  std::vector<float> v;  // #n by #dim
  const float* row(std::int64_t i) const {
    return v.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim);
  }
  float* row(std::int64_t i) { return v.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim); }
};

Matrix read_features(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::int64_t n = 0, dim = 0;
  in.read(reinterpret_cast<char*>(&n), 8);
  in.read(reinterpret_cast<char*>(&dim), 8);
  if (!in || n <= 0 || dim <= 0 || dim > 100000 || n > (std::int64_t{1} << 34) / dim)
    throw std::runtime_error(path + ": bad header (expected int64 n, int64 dim)");
  Matrix m;
  m.n = n;
  m.dim = static_cast<int>(dim);
  m.v.resize(static_cast<std::size_t>(n * dim));
  in.read(reinterpret_cast<char*>(m.v.data()), static_cast<std::streamsize>(m.v.size() * sizeof(float)));
  if (!in) throw std::runtime_error(path + ": file shorter than n*dim floats");
  for (const float x : m.v)
    if (!std::isfinite(x)) throw std::runtime_error(path + ": non-finite feature value");
  return m;
}

// ---------------------------------------------------------------------------
// Synthetic motion features.

Matrix synthesize(std::int64_t frames, int feature_types, std::uint32_t seed) {
  constexpr int kLatent = 10, kHidden = 32, kSensors = 5, kPrimitives = 24, kHarmonics = 3;
  constexpr double kFps = 30;  // the shared mocap's rate
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uni(0, 1);

  struct Primitive {
    double base[kLatent];
    double amp[kHarmonics][kLatent];
    double freq[kHarmonics];
    double phase[kHarmonics];
  };
  std::vector<Primitive> prims(kPrimitives);
  for (auto& p : prims) {
    for (double& b : p.base) b = gauss(rng);
    for (int h = 0; h < kHarmonics; ++h) {
      p.freq[h] = 0.3 + 1.7 * uni(rng);
      p.phase[h] = 6.283 * uni(rng);
      for (double& a : p.amp[h]) a = 0.6 * gauss(rng) / (1 + h);
    }
  }
  // Latent → hidden → sensors (a fixed random non-linear "body").
  std::vector<double> U(kHidden * kLatent), c(kHidden), Wp(kSensors * 3 * kHidden), Wq(kSensors * 4 * kHidden),
      eq(kSensors * 4);
  for (double& x : U) x = gauss(rng) / std::sqrt(double(kLatent));
  for (double& x : c) x = 0.5 * gauss(rng);
  for (double& x : Wp) x = gauss(rng) / std::sqrt(double(kHidden));
  for (double& x : Wq) x = gauss(rng) / std::sqrt(double(kHidden));
  for (double& x : eq) x = 1.5 * gauss(rng);

  // Latent trajectory: clips of segments, each a primitive (or a hold),
  // cross-faded over 60 frames, plus a slow per-clip drift.
  std::vector<double> z(static_cast<std::size_t>(frames) * kLatent);
  std::int64_t t = 0;
  while (t < frames) {
    const std::int64_t clip_end = std::min<std::int64_t>(frames, t + 600 + static_cast<std::int64_t>(1800 * uni(rng)));
    double drift[kLatent] = {}, drift_v[kLatent] = {};
    double prev[kLatent];
    bool have_prev = false;
    while (t < clip_end) {
      const std::int64_t seg_len = 200 + static_cast<std::int64_t>(600 * uni(rng));
      const Primitive& p = prims[static_cast<std::size_t>(uni(rng) * kPrimitives) % kPrimitives];
      const bool hold = uni(rng) < 0.1;
      const double speed = 0.8 + 0.4 * uni(rng), phase0 = 6.283 * uni(rng);
      for (std::int64_t s = 0; s < seg_len && t < clip_end; ++s, ++t) {
        const double time = hold ? 0.0 : double(s) / kFps * speed;
        double* zt = z.data() + static_cast<std::size_t>(t) * kLatent;
        for (int l = 0; l < kLatent; ++l) {
          drift_v[l] = 0.995 * drift_v[l] + 0.0005 * gauss(rng);
          drift[l] = 0.999 * drift[l] + drift_v[l];
          double v = p.base[l] + drift[l];
          for (int h = 0; h < kHarmonics; ++h)
            v += p.amp[h][l] * std::sin(6.283 * p.freq[h] * time + p.phase[h] + phase0);
          if (have_prev && s < 60) {
            const double w = double(s) / 60.0;
            v = (1 - w) * prev[l] + w * v;
          }
          zt[l] = v;
        }
      }
      for (int l = 0; l < kLatent; ++l)
        prev[l] = z[static_cast<std::size_t>(t - 1) * kLatent + static_cast<std::size_t>(l)];
      have_prev = true;
    }
  }

  // Raw per-frame sensor values: position (3) and quaternion (4) per sensor.
  std::vector<double> pos(static_cast<std::size_t>(frames) * kSensors * 3),
      quat(static_cast<std::size_t>(frames) * kSensors * 4);
  for (std::int64_t f = 0; f < frames; ++f) {
    double h[kHidden];
    for (int j = 0; j < kHidden; ++j) {
      double a = c[static_cast<std::size_t>(j)];
      for (int l = 0; l < kLatent; ++l)
        a += U[static_cast<std::size_t>(j * kLatent + l)] *
             z[static_cast<std::size_t>(f) * kLatent + static_cast<std::size_t>(l)];
      h[j] = std::tanh(a);
    }
    for (int s = 0; s < kSensors; ++s) {
      for (int d = 0; d < 3; ++d) {
        double a = 0;
        for (int j = 0; j < kHidden; ++j) a += Wp[static_cast<std::size_t>((s * 3 + d) * kHidden + j)] * h[j];
        pos[static_cast<std::size_t>((f * kSensors + s) * 3 + d)] = a;
      }
      double q[4], norm = 0;
      for (int d = 0; d < 4; ++d) {
        double a = eq[static_cast<std::size_t>(s * 4 + d)];
        for (int j = 0; j < kHidden; ++j) a += Wq[static_cast<std::size_t>((s * 4 + d) * kHidden + j)] * h[j];
        q[d] = a;
        norm += a * a;
      }
      for (int d = 0; d < 4; ++d) quat[static_cast<std::size_t>((f * kSensors + s) * 4 + d)] = q[d] / std::sqrt(norm);
    }
  }
  // Feature types: value per frame and sensor, as a function of the frame.
  const int types = feature_types == 6 ? 6 : 3;
  const int widths[6] = {3, 4, 3, 3, 3, 3};
  const double weights[6] = {0.6, 0.2, 0.2, 0.1, 0.1, 0.1};
  int dim = 0;
  for (int ty = 0; ty < types; ++ty) dim += kSensors * widths[ty];
  Matrix m;
  m.n = frames;
  m.dim = dim;
  m.v.assign(static_cast<std::size_t>(frames) * static_cast<std::size_t>(dim), 0);
  auto P = [&](std::int64_t f, int s, int d) {
    return pos[static_cast<std::size_t>((std::max<std::int64_t>(f, 0) * kSensors + s) * 3 + d)];
  };
  auto Q = [&](std::int64_t f, int s, int d) {
    return quat[static_cast<std::size_t>((std::max<std::int64_t>(f, 0) * kSensors + s) * 4 + d)];
  };
  int col = 0;
  for (int ty = 0; ty < types; ++ty) {
    const int w = widths[ty];
    std::vector<double> val(static_cast<std::size_t>(frames) * kSensors * static_cast<std::size_t>(w));
    double ss = 0;
    for (std::int64_t f = 0; f < frames; ++f)
      for (int s = 0; s < kSensors; ++s)
        for (int d = 0; d < w; ++d) {
          double x = 0;
          switch (ty) {
            case 0:
              x = P(f, s, d);
              break;
            case 1:
              x = Q(f, s, d);
              break;
            case 2:
              x = (P(f, s, d) - P(f - 1, s, d)) * kFps;
              break;
            case 3:
              x = (Q(f, s, d + 1) - Q(f - 1, s, d + 1)) * 2 * kFps;
              break;
            case 4:
              x = (P(f, s, d) - 2 * P(f - 1, s, d) + P(f - 2, s, d)) * kFps * kFps;
              break;
            default:
              x = (Q(f, s, d + 1) - 2 * Q(f - 1, s, d + 1) + Q(f - 2, s, d + 1)) * 2 * kFps * kFps;
              break;
          }
          val[static_cast<std::size_t>((f * kSensors + s) * w + d)] = x;
          ss += x * x;
        }
    const double rms = std::sqrt(ss / static_cast<double>(val.size()));
    const double scale = std::sqrt(weights[ty]) / (rms > 0 ? rms : 1);
    for (std::int64_t f = 0; f < frames; ++f)
      for (int e = 0; e < kSensors * w; ++e)
        m.row(f)[col + e] = static_cast<float>(val[static_cast<std::size_t>(f * kSensors * w + e)] * scale +
                                               0.003 * gauss(rng) * std::sqrt(weights[ty]));
    col += kSensors * w;
  }
  return m;
}

// ---------------------------------------------------------------------------

struct Options {
  std::string features;
  std::int64_t n = 140000;
  int feature_types = 3;
  int queries = 1000;
  double noise = 0.02;
  int k = 8;
  int threads = 1;
  int passes = 3;
  std::uint32_t seed = 1;
  std::vector<std::string> backends;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--queries")
      o.queries = std::stoi(value());
    else if (a == "--noise")
      o.noise = std::stod(value());
    else if (a == "--k")
      o.k = std::stoi(value());
    else if (a == "--n")
      o.n = std::stoll(value());
    else if (a == "--features")
      o.feature_types = std::stoi(value());
    else if (a == "--threads")
      o.threads = std::stoi(value());
    else if (a == "--passes")
      o.passes = std::stoi(value());
    else if (a == "--seed")
      o.seed = static_cast<std::uint32_t>(std::stoul(value()));
    else if (a == "--backends") {
      std::stringstream ss(value());
      for (std::string b; std::getline(ss, b, ',');) o.backends.push_back(b);
    } else if (a == "-h" || a == "--help") {
      std::puts(
          "usage: bench_knn [FEATURES] [--queries Q] [--noise S] [--k K] [--backends a,b] [--n N] "
          "[--features 3|6] [--threads T] [--passes P] [--seed S]");
      std::exit(0);
    } else if (!a.empty() && a[0] == '-')
      throw std::invalid_argument("unknown option " + a);
    else
      o.features = a;
  }
  if (o.queries < 1 || o.k < 1 || o.passes < 1) throw std::invalid_argument("--queries, --k and --passes must be >= 1");
  return o;
}

struct QuerySet {
  std::string name;
  Matrix q;
};

struct SetResult {
  double mean_us = 0, p99_us = 0, recall = 0, recall_tie = 0;
};

// Runs the query set `passes` times, in order; a query's time is its least
// over the passes. Between two runs of one query all the others run, so its
// caches are as cold as in a single pass, while a pass that another process
// preempted does not count.
SetResult run_queries(const KnnIndex& index, const Matrix& q, int k, int passes, std::vector<Neighbor>& results) {
  std::vector<double> times(static_cast<std::size_t>(q.n), 1e300);
  results.assign(static_cast<std::size_t>(q.n * k), Neighbor{});
  // Warm-up (lazily sized scratch), untimed.
  for (std::int64_t i = 0; i < std::min<std::int64_t>(q.n, 20); ++i) index.query(q.row(i), k, results.data());
  for (int pass = 0; pass < passes; ++pass)
    for (std::int64_t i = 0; i < q.n; ++i) {
      const auto t0 = Clock::now();
      const int got = index.query(q.row(i), k, results.data() + i * k);
      times[static_cast<std::size_t>(i)] = std::min(times[static_cast<std::size_t>(i)], seconds_since(t0) * 1e6);
      if (got != k)
        throw std::runtime_error(std::string(index.name()) + ": returned " + std::to_string(got) + " of " +
                                 std::to_string(k));
    }
  SetResult r;
  for (const double t : times) r.mean_us += t;
  r.mean_us /= static_cast<double>(times.size());
  std::sort(times.begin(), times.end());
  r.p99_us = times[std::min(times.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(times.size())))];
  return r;
}

void score(SetResult& r, const std::vector<Neighbor>& got, const std::vector<Neighbor>& exact, std::int64_t nq, int k) {
  double hit = 0, hit_tie = 0;
  for (std::int64_t i = 0; i < nq; ++i) {
    const Neighbor* g = got.data() + i * k;
    const Neighbor* e = exact.data() + i * k;
    const float kth = e[k - 1].distance2;
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b)
        if (g[a].index == e[b].index) {
          hit += 1;
          break;
        }
      if (g[a].distance2 <= kth * (1 + 1e-5f) + 1e-12f) hit_tie += 1;
    }
  }
  r.recall = hit / static_cast<double>(nq * k);
  r.recall_tie = hit_tie / static_cast<double>(nq * k);
}

}  // namespace

int main(int argc, char** argv) try {
  const Options opt = parse(argc, argv);
  constexpr int kBlocks = 20;
  const std::int64_t block = std::max(1, opt.queries / kBlocks);
  const std::int64_t held = block * kBlocks;

  const auto t_data = Clock::now();
  Matrix all =
      opt.features.empty() ? synthesize(opt.n + held, opt.feature_types, opt.seed) : read_features(opt.features);
  if (all.n < 4 * held) throw std::runtime_error("too few rows for " + std::to_string(held) + " held-out queries");
  std::printf("data: %s, %lld rows x %d dims (%.1f s)\n",
              opt.features.empty() ? "synthetic motion features" : opt.features.c_str(), static_cast<long long>(all.n),
              all.dim, seconds_since(t_data));

  // Split: kBlocks contiguous held-out blocks, evenly spread.
  Matrix db, held_out;
  db.dim = held_out.dim = all.dim;
  const std::int64_t spacing = all.n / kBlocks;
  for (std::int64_t i = 0; i < all.n; ++i) {
    const std::int64_t in_slot = i % spacing, slot = i / spacing;
    const bool hold = slot < kBlocks && in_slot >= spacing / 2 && in_slot < spacing / 2 + block;
    Matrix& dst = hold ? held_out : db;
    dst.v.insert(dst.v.end(), all.row(i), all.row(i) + all.dim);
    ++dst.n;
  }
  all = Matrix{};

  // Noisy database rows.
  std::vector<double> mean(static_cast<std::size_t>(db.dim), 0), sd(static_cast<std::size_t>(db.dim), 0);
  for (std::int64_t i = 0; i < db.n; ++i)
    for (int d = 0; d < db.dim; ++d) mean[static_cast<std::size_t>(d)] += db.row(i)[d];
  for (double& m : mean) m /= static_cast<double>(db.n);
  for (std::int64_t i = 0; i < db.n; ++i)
    for (int d = 0; d < db.dim; ++d) {
      const double x = db.row(i)[d] - mean[static_cast<std::size_t>(d)];
      sd[static_cast<std::size_t>(d)] += x * x;
    }
  for (double& s : sd) s = std::sqrt(s / static_cast<double>(db.n));
  std::mt19937 rng(opt.seed + 1000);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_int_distribution<std::int64_t> pick(0, db.n - 1);
  Matrix noisy;
  noisy.dim = db.dim;
  noisy.n = opt.queries;
  noisy.v.resize(static_cast<std::size_t>(noisy.n) * static_cast<std::size_t>(noisy.dim));
  for (std::int64_t i = 0; i < noisy.n; ++i) {
    const float* src = db.row(pick(rng));
    for (int d = 0; d < db.dim; ++d)
      noisy.row(i)[d] = static_cast<float>(src[d] + opt.noise * sd[static_cast<std::size_t>(d)] * gauss(rng));
  }
  std::vector<QuerySet> sets;
  sets.push_back({"noisy", std::move(noisy)});
  sets.push_back({"held-out", std::move(held_out)});
  std::printf(
      "database %lld rows; queries: %lld noisy rows (noise %.3g sd), %lld held-out rows; k = %d; "
      "build threads %d; query time = least of %d passes\n\n",
      static_cast<long long>(db.n), static_cast<long long>(sets[0].q.n), opt.noise, static_cast<long long>(sets[1].q.n),
      opt.k, opt.threads, opt.passes);

  std::vector<std::string> names = opt.backends.empty() ? troupe::perf::knn_index_names() : opt.backends;
  names.erase(std::remove(names.begin(), names.end(), "scan"), names.end());
  names.insert(names.begin(), "scan");  // the reference first

  std::vector<std::vector<Neighbor>> exact(sets.size());
  double scan_mean_us = 0;
  struct Row {
    std::string name;
    double build_s, restore_s, mb;
    std::vector<SetResult> sets;
  };
  std::vector<Row> rows;
  for (const auto& name : names) {
    auto index = troupe::perf::make_knn_index(name);
    auto t0 = Clock::now();
    index->build(db.v.data(), db.n, db.dim, troupe::perf::KnnBuildOptions{opt.threads});
    Row row{name, seconds_since(t0), 0, 0, {}};
    const std::string bytes = index->serialize();
    row.mb = static_cast<double>(bytes.size()) / 1e6;
    index.reset();
    auto restored = troupe::perf::make_knn_index(name);
    t0 = Clock::now();
    restored->restore(bytes, db.v.data(), db.n, db.dim);
    row.restore_s = seconds_since(t0);
    double mean_all = 0;
    for (std::size_t s = 0; s < sets.size(); ++s) {
      std::vector<Neighbor> res;
      SetResult r = run_queries(*restored, sets[s].q, opt.k, opt.passes, res);
      if (name == "scan") exact[s] = res;
      score(r, res, exact[s], sets[s].q.n, opt.k);
      mean_all += r.mean_us / static_cast<double>(sets.size());
      row.sets.push_back(r);
    }
    if (name == "scan") scan_mean_us = mean_all;
    rows.push_back(row);
    std::fprintf(stderr, "  %s done\n", name.c_str());
  }

  std::printf("%-11s %8s %8s %8s |", "back-end", "build s", "index MB", "restore");
  for (const auto& s : sets) std::printf(" %-9s mean us  p99 us  recall recall~ |", s.name.c_str());
  std::printf(" speed-up\n");
  std::string best;
  double best_us = 1e300;
  for (const Row& r : rows) {
    std::printf("%-11s %8.2f %8.2f %8.3f |", r.name.c_str(), r.build_s, r.mb, r.restore_s);
    double mean_all = 0, worst_recall = 1;
    for (const SetResult& s : r.sets) {
      std::printf("           %7.1f %7.1f %7.4f %7.4f |", s.mean_us, s.p99_us, s.recall, s.recall_tie);
      mean_all += s.mean_us / static_cast<double>(r.sets.size());
      worst_recall = std::min(worst_recall, s.recall);
    }
    std::printf(" %7.1fx\n", scan_mean_us / mean_all);
    if (worst_recall >= 0.99 && mean_all < best_us) {
      best_us = mean_all;
      best = r.name;
    }
  }
  std::printf("\nfastest with recall@%d >= 0.99 on both query sets: %s (%.1f us mean); default_knn_index() = %.*s\n",
              opt.k, best.c_str(), best_us, static_cast<int>(troupe::perf::default_knn_index().size()),
              troupe::perf::default_knn_index().data());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_knn: %s\n", e.what());
  return 1;
}
