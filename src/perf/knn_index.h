// k-nearest-neighbour search over the motion database's query features
// (thesis §3.4.1: the k nearest database frames of the current input).
//
// Points are #N by #D float rows (row-major), already weighted and
// normalised so that the squared Euclidean distance is the query metric of
// thesis eq. 3.2. Several back-ends sit behind this one interface; the
// database file stores which one it was built with and its serialised data.
// query() must not allocate (per-frame path).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "perf/names.h"

namespace troupe::perf {

struct Neighbor {
  std::int32_t index = -1;  // database frame
  float distance2 = 0;      // squared distance in feature space
};

struct KnnBuildOptions {
  int threads = 1;  // build-time threads (queries are always single-threaded)
};

class KnnIndex {
 public:
  virtual ~KnnIndex() = default;
  virtual std::string_view name() const = 0;

  // Builds over `points` (#n by #dim). The index may keep a pointer to
  // `points`: the caller keeps them alive and unchanged while it is used.
  virtual void build(const float* points, std::int64_t n, int dim, const KnnBuildOptions& options) = 0;

  // Writes the index's own data (not the points) for the database file;
  // restore() rebuilds the same index from it over the same points. A
  // back-end whose build is cheap may store nothing and rebuild.
  virtual std::string serialize() const = 0;
  virtual void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) = 0;

  // The k nearest points to `q` (#dim floats), nearest first, into out[0..k).
  // Returns how many were found (min(k, n)).
  virtual int query(const float* q, int k, Neighbor* out) const = 0;

  // The same, given hints: #hint_count database points likely near the
  // answer (in the pipeline: the previous frame's neighbours, as the
  // performer moves continuously). A graph back-end also starts its search
  // from them, which recovers neighbourhoods its own entry misses; an exact
  // back-end ignores them. hints may be null when hint_count is 0.
  virtual int query_near(const float* q, int k, Neighbor* out, const Neighbor* hints, int hint_count) const {
    (void)hints;
    (void)hint_count;
    return query(q, k, out);
  }
};

// Back-ends by name, one file each (knn_index.cpp lists them): "scan" (exact
// linear scan), "nanoflann", "pca-kdtree", "hnsw", "ann". Throws base::Error
// listing the valid names.
std::unique_ptr<KnnIndex> make_knn_index(KnnBackend backend);
std::unique_ptr<KnnIndex> make_knn_index(std::string_view name);  // make_knn_index(parse_knn_backend(name))
std::vector<std::string> knn_index_names();                       // in listing order
// The back-end used when none is asked for (chosen by bench/bench_knn).
KnnBackend default_knn_backend();
std::string_view default_knn_index();  // its name

}  // namespace troupe::perf
