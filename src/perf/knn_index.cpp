// The k-NN registry (one table of back-ends: enum, name, factory, listing
// order; to_string and parse_knn_backend of names.h read it) and the
// serialised framing the back-ends share (knn_common.h).
#include "perf/knn_index.h"

#include <cstring>

#include "base/error.h"
#include "perf/knn_common.h"

namespace troupe::perf {

namespace {

struct Backend {
  KnnBackend backend;
  std::string_view name;  // in the CLI, JSON outputs and database metadata
  std::unique_ptr<KnnIndex> (*make)();
};

// In listing order (names in errors and --help).
constexpr Backend kBackends[] = {
    {KnnBackend::scan, "scan", &detail::make_scan_index},
    {KnnBackend::nanoflann, "nanoflann", &detail::make_nanoflann_index},
    {KnnBackend::pca_kdtree, "pca-kdtree", &detail::make_pca_kdtree_index},
    {KnnBackend::hnsw, "hnsw", &detail::make_hnsw_index},
    {KnnBackend::ann, "ann", &detail::make_ann_index},
};

const Backend& entry(KnnBackend backend) {
  for (const auto& b : kBackends)
    if (b.backend == backend) return b;
  throw base::Error("k-NN index: no such back-end (" + std::to_string(static_cast<int>(backend)) + ")");
}

}  // namespace

std::string_view to_string(KnnBackend backend) { return entry(backend).name; }

KnnBackend parse_knn_backend(std::string_view name) {
  for (const auto& b : kBackends)
    if (b.name == name) return b.backend;
  std::string valid;
  for (const auto& b : kBackends) valid += (valid.empty() ? "" : ", ") + std::string(b.name);
  throw base::Error("unknown k-NN index '" + std::string(name) + "' (valid: " + valid + ")");
}

std::vector<std::string> knn_index_names() {
  std::vector<std::string> names;
  for (const auto& b : kBackends) names.emplace_back(b.name);
  return names;
}

std::unique_ptr<KnnIndex> make_knn_index(KnnBackend backend) { return entry(backend).make(); }

std::unique_ptr<KnnIndex> make_knn_index(std::string_view name) { return make_knn_index(parse_knn_backend(name)); }

// Chosen with bench/bench_knn on the query features of all shared mocap
// (136k frames, D = 50 and D = 95) and its synthetic stand-in: "hnsw" is the
// fastest with recall@8 >= 0.99 on noisy and held-out queries (0.995-1.0,
// 12-30 us, 50-75x the scan). "pca-kdtree" is the fastest exact one (17-20x
// at D = 50 but 9x at D = 95); the plain k-d trees gain 1-11x.
KnnBackend default_knn_backend() { return KnnBackend::hnsw; }
std::string_view default_knn_index() { return to_string(default_knn_backend()); }

namespace detail {

// magic(8) n(8) dim(8), then the sealed payload: size(8) hash(8) payload.
std::string seal(const char (&magic)[9], std::int64_t n, int dim, std::string_view payload) {
  base::BinaryWriter w;
  w.put_array(magic, 8);
  w.put(n);
  w.put(static_cast<std::int64_t>(dim));
  w.put_sealed(payload);
  return w.take();
}

std::string_view unseal(std::string_view bytes, const char (&magic)[9], std::int64_t n, int dim, std::string_view who) {
  auto r = payload_reader(bytes, who);
  char m[8];
  r.get_array(m, 8);
  if (std::memcmp(m, magic, 8) != 0)
    throw base::Error("knn " + std::string(who) + ": serialized data is not a " + std::string(who) + " index");
  const auto sn = r.get<std::int64_t>();
  const auto sdim = r.get<std::int64_t>();
  if (sn != n || sdim != dim)
    throw base::Error("knn " + std::string(who) + ": index was built over " + std::to_string(sn) +
                      " points of dimension " + std::to_string(sdim) + ", restored over " + std::to_string(n) + " of " +
                      std::to_string(dim));
  return r.get_sealed();
}

}  // namespace detail

}  // namespace troupe::perf
