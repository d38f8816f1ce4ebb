// The k-NN back-ends other than the exact scan (knn_index.cpp):
//
//   nanoflann   exact k-d tree (nanoflann) over the full #dim features.
//   pca-kdtree  exact: a nanoflann k-d tree over the leading principal
//               components of the features plus one coordinate holding the
//               norm of the rest (a lower bound of the full distance, so the
//               tree prunes safely), leaves scored with the full distance.
//   hnsw        approximate: a hierarchical navigable small-world graph built
//               by hnswlib, searched by our own allocation-free beam search
//               over a copy of that graph (hnswlib's searchKnn returns a
//               std::priority_queue, i.e. allocates on every query), seeded
//               from a PCA k-d tree as well as from the graph's entry point.
//   ann         exact k-d tree of the ANN library (the one the thesis used).
//               ANN allocates on every query (annkSearch news its k-best
//               list) and keeps its search state in globals: one ANN query at
//               a time per process.
//
// All back-ends score candidates with the same float kernel as the scan
// (knn_common.h), so an exact back-end returns bit-identical distances.
// Queries keep their scratch space in the index object (sized at
// build/restore), so one object must not be queried from two threads at once.
//
// Serialised form of every back-end: an 8-byte magic, n, dim, the payload's
// size and FNV-1a hash, then the payload; restore() refuses data whose
// magic, sizes or hash do not match.
#include <ANN/ANN.h>
// hnswlib.h defines non-inline functions: include it in this one file only.
// hnswlib 0.6.2's SSE prefetches read the link-list entry after the last one
// (hnswalg.h:214, searchBaseLayer, used by addPoint): harmless, but
// AddressSanitizer reports it, so under ASan use hnswlib's plain code paths.
#if defined(__SANITIZE_ADDRESS__)
#define NO_MANUAL_VECTORIZATION
#endif
#include <hnswlib/hnswlib.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <nanoflann.hpp>
#include <span>
#include <stdexcept>
#include <thread>

#include "perf/knn_common.h"
#include "base/error.h"
#include "perf/knn_index.h"

namespace troupe::perf {

namespace {

using detail::FlushSubnormals;
using detail::squared_distance;
using detail::sum_lanes;

constexpr float kInf = std::numeric_limits<float>::infinity();

void check_points(std::string_view who, const float* points, std::int64_t n, int dim) {
  if (n < 0 || dim <= 0 || (n > 0 && points == nullptr))
    throw base::Error("knn " + std::string(who) + ": need n >= 0 points of dimension >= 1");
  if (n >= std::numeric_limits<std::int32_t>::max())
    throw base::Error("knn " + std::string(who) + ": more points than a 32-bit index can name");
}

// The running k best, sorted nearest first, in the caller's array. Also the
// result set nanoflann's searchLevel() fills (worstDist/addPoint).
class TopK {
 public:
  TopK(Neighbor* out, int k) : out_(out), k_(k) {}
  float worstDist() const { return count_ == k_ ? out_[k_ - 1].distance2 : kInf; }
  bool addPoint(float d2, std::uint32_t index) {
    detail::offer_sorted(out_, count_, k_, Neighbor{static_cast<std::int32_t>(index), d2});
    return true;  // keep searching
  }
  int size() const { return count_; }

 private:
  Neighbor* out_;
  int k_;
  int count_ = 0;
};

// ---------------------------------------------------------------------------
// Serialisation helpers.

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void put_array(const T* p, std::size_t count) {
    bytes_.append(reinterpret_cast<const char*>(p), count * sizeof(T));
  }
  void put_bytes(std::string_view b) { bytes_.append(b); }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view who) : bytes_(bytes), who_(who) {}
  template <class T>
  T get() {
    T v;
    get_array(&v, 1);
    return v;
  }
  template <class T>
  void get_array(T* p, std::size_t count) {
    const std::size_t size = count * sizeof(T);
    if (count > bytes_.size() / sizeof(T) || size > bytes_.size() - pos_) truncated();
    std::memcpy(p, bytes_.data() + pos_, size);
    pos_ += size;
  }
  std::string_view rest() const { return bytes_.substr(pos_); }
  void expect_end() const {
    if (pos_ != bytes_.size())
      throw base::Error("knn " + std::string(who_) + ": serialized data has trailing bytes");
  }

 private:
  [[noreturn]] void truncated() const {
    throw base::Error("knn " + std::string(who_) + ": serialized data is truncated");
  }
  std::string_view bytes_;
  std::string_view who_;
  std::size_t pos_ = 0;
};

// magic(8) n(8) dim(8) payload size(8) payload hash(8), payload.
std::string seal(const char (&magic)[9], std::int64_t n, int dim, std::string_view payload) {
  Writer w;
  w.put_array(magic, 8);
  w.put(n);
  w.put(static_cast<std::int64_t>(dim));
  w.put(static_cast<std::uint64_t>(payload.size()));
  w.put(fnv1a(payload));
  w.put_bytes(payload);
  return std::move(w.bytes());
}

std::string_view unseal(std::string_view bytes, const char (&magic)[9], std::int64_t n, int dim,
                        std::string_view who) {
  Reader r(bytes, who);
  char m[8];
  r.get_array(m, 8);
  if (std::memcmp(m, magic, 8) != 0)
    throw base::Error("knn " + std::string(who) + ": serialized data is not a " + std::string(who) +
                             " index");
  const auto sn = r.get<std::int64_t>();
  const auto sdim = r.get<std::int64_t>();
  if (sn != n || sdim != dim)
    throw base::Error("knn " + std::string(who) + ": index was built over " + std::to_string(sn) +
                             " points of dimension " + std::to_string(sdim) + ", restored over " +
                             std::to_string(n) + " of " + std::to_string(dim));
  const auto size = r.get<std::uint64_t>();
  const auto hash = r.get<std::uint64_t>();
  const std::string_view payload = r.rest();
  if (payload.size() != size || fnv1a(payload) != hash)
    throw base::Error("knn " + std::string(who) + ": serialized data is corrupt (size or checksum)");
  return payload;
}

// ---------------------------------------------------------------------------
// nanoflann plumbing shared by "nanoflann" and "pca-kdtree".
//
// A Rows type is nanoflann's dataset adaptor (kdtree_get_point_count,
// kdtree_get_pt: the coordinates the tree splits on) plus leaf_distance(i):
// how a leaf scores point i against the current query. The tree's
// coordinates must give lower bounds of leaf_distance, so that nanoflann's
// pruning stays exact.

template <class Rows>
struct Metric {
  using ElementType = float;
  using DistanceType = float;
  const Rows& rows;
  explicit Metric(const Rows& r) : rows(r) {}
  float evalMetric(const float*, std::uint32_t i, std::size_t) const { return rows.leaf_distance(i); }
  template <class U, class V>
  float accum_dist(U a, V b, std::size_t) const {
    return (a - b) * (a - b);
  }
};

template <class Rows>
using TreeOf = nanoflann::KDTreeSingleIndexAdaptor<Metric<Rows>, Rows, -1, std::uint32_t>;

// findNeighbors() allocates a std::vector per query for a run-time
// dimension; this does its two steps over a kept buffer. `top` is the
// result set (nearest first into the caller's array).
template <class Rows>
void tree_search(const TreeOf<Rows>& tree, const float* coords_query, std::vector<float>& cell_dists, TopK& top,
                 float eps_error) {
  std::fill(cell_dists.begin(), cell_dists.end(), 0.0f);
  const float d0 = tree.computeInitialDistances(tree, coords_query, cell_dists);
  tree.searchLevel(top, coords_query, tree.root_node, d0, cell_dists, eps_error);
}

// nanoflann's own saveIndex() writes its nodes raw, child pointers
// included, so the bytes change from one run to the next. This writes the
// same tree without pointers (bounding box, leaf size, vAcc, then the nodes
// in pre-order: a tag, then a leaf's vAcc range or a split's dimension and
// values), so equal trees give equal bytes.
template <class Rows>
void save_tree(const TreeOf<Rows>& tree, Writer& w) {
  using Node = typename TreeOf<Rows>::Node;
  w.put(static_cast<std::uint64_t>(tree.m_leaf_max_size));
  w.put(static_cast<std::uint64_t>(tree.root_bbox.size()));
  for (const auto& b : tree.root_bbox) {
    w.put(b.low);
    w.put(b.high);
  }
  w.put(static_cast<std::uint64_t>(tree.vAcc.size()));
  w.put_array(tree.vAcc.data(), tree.vAcc.size());
  std::vector<const Node*> stack{tree.root_node};
  while (!stack.empty()) {
    const Node* node = stack.back();
    stack.pop_back();
    if (node->child1 == nullptr && node->child2 == nullptr) {
      w.put(std::uint8_t{0});
      w.put(static_cast<std::uint64_t>(node->node_type.lr.left));
      w.put(static_cast<std::uint64_t>(node->node_type.lr.right));
    } else {
      w.put(std::uint8_t{1});
      w.put(static_cast<std::int32_t>(node->node_type.sub.divfeat));
      w.put(node->node_type.sub.divlow);
      w.put(node->node_type.sub.divhigh);
      stack.push_back(node->child2);
      stack.push_back(node->child1);
    }
  }
}

template <class Rows>
std::unique_ptr<TreeOf<Rows>> load_tree(const Rows& rows, int tree_dim, Reader& r, std::size_t leaf_size,
                                        std::string_view who) {
  using Tree = TreeOf<Rows>;
  using Node = typename Tree::Node;
  auto bad = [&] { throw base::Error("knn " + std::string(who) + ": serialized tree is corrupt"); };
  auto tree = std::make_unique<Tree>(
      tree_dim, rows,
      nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex));
  const std::size_t n = rows.kdtree_get_point_count();
  if (r.get<std::uint64_t>() != leaf_size || r.get<std::uint64_t>() != static_cast<std::uint64_t>(tree_dim)) bad();
  tree->root_bbox.resize(static_cast<std::size_t>(tree_dim));
  for (auto& b : tree->root_bbox) {
    b.low = r.get<float>();
    b.high = r.get<float>();
  }
  if (r.get<std::uint64_t>() != n) bad();
  tree->vAcc.resize(n);
  r.get_array(tree->vAcc.data(), n);
  for (const auto i : tree->vAcc)
    if (i >= n) bad();
  // Pre-order: each slot is where the next node read goes.
  std::vector<Node**> slots{&tree->root_node};
  std::size_t nodes = 0;
  while (!slots.empty()) {
    Node** slot = slots.back();
    slots.pop_back();
    if (++nodes > 2 * n + 1) bad();
    Node* node = tree->pool.template allocate<Node>();
    node->child1 = node->child2 = nullptr;
    *slot = node;
    if (r.get<std::uint8_t>() == 0) {
      const auto left = r.get<std::uint64_t>(), right = r.get<std::uint64_t>();
      if (left > right || right > n) bad();
      node->node_type.lr.left = left;
      node->node_type.lr.right = right;
    } else {
      const auto feat = r.get<std::int32_t>();
      if (feat < 0 || feat >= tree_dim) bad();
      node->node_type.sub.divfeat = feat;
      node->node_type.sub.divlow = r.get<float>();
      node->node_type.sub.divhigh = r.get<float>();
      slots.push_back(&node->child2);
      slots.push_back(&node->child1);
    }
  }
  tree->m_size = n;
  tree->m_size_at_index_build = n;
  return tree;
}

// ---------------------------------------------------------------------------
// "nanoflann": exact k-d tree in the full space.

struct PlainRows {
  const float* points = nullptr;  // #n by #dim
  std::size_t n = 0;
  int dim = 0;
  mutable const float* query = nullptr;  // set by each query

  std::size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i * static_cast<std::size_t>(dim) + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
  float leaf_distance(std::uint32_t i) const {
    return squared_distance(query, points + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim), dim);
  }
};

class NanoflannIndex final : public KnnIndex {
 public:
  std::string_view name() const override { return "nanoflann"; }

  void build(const float* points, std::int64_t n, int dim, const KnnBuildOptions&) override {
    set(points, n, dim);
    if (n > 0) tree_ = std::make_unique<Tree>(dim, rows_, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  }

  std::string serialize() const override {
    Writer w;
    if (tree_) save_tree(*tree_, w);
    return seal(kMagic, static_cast<std::int64_t>(rows_.n), rows_.dim, w.bytes());
  }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    Reader r(unseal(bytes, kMagic, n, dim, name()), name());
    set(points, n, dim);
    if (n > 0) tree_ = load_tree(rows_, dim, r, kLeafSize, name());
    r.expect_end();
  }

  int query(const float* q, int k, Neighbor* out) const override {
    if (k <= 0 || !tree_) return 0;
    const FlushSubnormals flush;
    rows_.query = q;
    TopK top(out, k);
    tree_search(*tree_, q, cell_dists_, top, 1.0f);
    return top.size();
  }

 private:
  using Tree = TreeOf<PlainRows>;
  static constexpr std::size_t kLeafSize = 16;
  static constexpr char kMagic[9] = "tknnnfl2";

  void set(const float* points, std::int64_t n, int dim) {
    check_points(name(), points, n, dim);
    tree_.reset();
    rows_ = PlainRows{points, static_cast<std::size_t>(n), dim, nullptr};
    cell_dists_.assign(static_cast<std::size_t>(dim), 0.0f);
  }

  PlainRows rows_;
  std::unique_ptr<Tree> tree_;
  mutable std::vector<float> cell_dists_;
};

// ---------------------------------------------------------------------------
// Principal axes of a point set, used by "pca-kdtree" and by "hnsw"'s seeds.
//
// z = Vᵀ(x − mean) rotates a point into its principal axes (V #dim by #dim
// orthonormal, axes by falling variance), which keeps all distances. A k-d
// tree over r+1 coordinates — the first r components z_0..z_{r-1} and
// ρ = ‖(z_r, …, z_{dim-1})‖, the norm of the rest — has cell bounds that are
// lower bounds of the true distance, because for any two points
//   Σ_{j<r} (z_a,j − z_b,j)² + (ρ_a − ρ_b)² ≤ ‖z_a − z_b‖² = ‖a − b‖²
// (the reverse triangle inequality on the tails). So the tree prunes exactly
// while living in a low dimension, where k-d trees work.

struct PcaFrame {
  int dim = 0;
  int reduced = 1;            // r
  std::vector<float> mean;    // #dim
  std::vector<float> basis;   // #dim by #dim, row a = principal axis a (falling variance)

  // r = the fewest leading axes explaining `variance_kept` of the variance,
  // at most max_reduced.
  void fit(const float* points, std::int64_t n, int d, int max_reduced, double variance_kept) {
    using Eigen::Index;
    dim = d;
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(d);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
    if (n > 0) {
      using RowsF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      const Eigen::Map<const RowsF> all(points, static_cast<Index>(n), d);
      mu = all.cast<double>().colwise().sum().transpose() / static_cast<double>(n);
      constexpr Index kChunk = 4096;
      for (Index i = 0; i < static_cast<Index>(n); i += kChunk) {
        const Index rows = std::min<Index>(kChunk, static_cast<Index>(n) - i);
        const Eigen::MatrixXd c = all.middleRows(i, rows).cast<double>().rowwise() - mu.transpose();
        cov.selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
      }
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);  // reads the lower triangle; ascending
    const Eigen::VectorXd values = eig.eigenvalues().cwiseMax(0.0);
    const double total = values.sum();
    int r = 0;
    double kept = 0;
    while (r < std::min(d, max_reduced) && (r == 0 || kept < variance_kept * total)) {
      kept += values(d - 1 - r);
      ++r;
    }
    reduced = r;
    mean.resize(static_cast<std::size_t>(d));
    for (Index j = 0; j < d; ++j) mean[static_cast<std::size_t>(j)] = static_cast<float>(mu(j));
    basis.resize(static_cast<std::size_t>(d) * static_cast<std::size_t>(d));
    for (Index a = 0; a < d; ++a)
      for (Index j = 0; j < d; ++j)
        basis[static_cast<std::size_t>(a * d + j)] = static_cast<float>(eig.eigenvectors()(j, d - 1 - a));
  }

  void write(Writer& w) const {
    w.put(static_cast<std::int32_t>(reduced));
    w.put_array(mean.data(), mean.size());
    w.put_array(basis.data(), basis.size());
  }
  void read(Reader& r, int d) {
    const auto red = r.get<std::int32_t>();
    if (red < 1 || red > d) throw base::Error("knn: serialized principal axes are corrupt");
    dim = d;
    reduced = red;
    mean.resize(static_cast<std::size_t>(d));
    basis.resize(static_cast<std::size_t>(d) * static_cast<std::size_t>(d));
    r.get_array(mean.data(), mean.size());
    r.get_array(basis.data(), basis.size());
  }

  // The first `axes` components of x into z; returns Σ of their squares
  // (double) and puts ‖x − mean‖² into centred_norm2. `centred` is #dim scratch.
  double components(const float* x, int axes, float* z, float* centred, double& centred_norm2) const {
    const std::size_t d = static_cast<std::size_t>(dim);
    centred_norm2 = 0;
    for (std::size_t j = 0; j < d; ++j) {
      centred[j] = x[j] - mean[j];
      centred_norm2 += static_cast<double>(centred[j]) * centred[j];
    }
    double head = 0;
    for (std::size_t a = 0; a < static_cast<std::size_t>(axes); ++a) {
      const float* v = basis.data() + a * d;
      float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      std::size_t j = 0;
      for (; j + 8 <= d; j += 8)
        for (std::size_t l = 0; l < 8; ++l) acc[l] += v[j + l] * centred[j + l];
      float rest = 0;
      for (; j < d; ++j) rest += v[j] * centred[j];
      z[a] = sum_lanes(acc) + rest;
      if (a < static_cast<std::size_t>(reduced)) head += static_cast<double>(z[a]) * z[a];
    }
    return head;
  }

  // All #dim components of x into z; returns the tail norm ρ (from the
  // components themselves, no cancellation).
  float rotate(const float* x, float* z, float* centred) const {
    double norm2 = 0;
    components(x, dim, z, centred, norm2);
    double tail = 0;
    for (int a = reduced; a < dim; ++a) tail += static_cast<double>(z[a]) * z[a];
    return static_cast<float>(std::sqrt(tail));
  }

  // The r+1 tree coordinates of x only (ρ from ‖x − mean‖² minus the head:
  // r dot products instead of #dim).
  void tree_coords(const float* x, float* coords, float* centred) const {
    double norm2 = 0;
    const double head = components(x, reduced, coords, centred, norm2);
    coords[reduced] = static_cast<float>(std::sqrt(std::max(0.0, norm2 - head)));
  }
};

// ---------------------------------------------------------------------------
// "pca-kdtree": exact k-d tree over the PCA-reduced coordinates (PcaFrame).
//
// Leaves score points in the rotated space, accumulating the components in
// order of falling variance and stopping once the sum passes the current
// k-th best: most candidates are rejected after 8 or 16 of the #dim
// components. The k results then get their distance recomputed in the
// original space with the scan's kernel. Exact up to float rounding (the
// rotation moves distances by ~1e-6 relative, which can swap near-ties).

struct PcaRows {
  const float* rotated = nullptr;  // #n by #dim rotated points
  const float* rho = nullptr;      // #n tail norms
  std::size_t n = 0;
  int dim = 0;
  int reduced = 0;                       // r
  mutable const float* query = nullptr;  // the rotated query (#dim)
  mutable const TopK* top = nullptr;     // the query's running k best

  std::size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(std::size_t i, std::size_t d) const {
    return d < static_cast<std::size_t>(reduced) ? rotated[i * static_cast<std::size_t>(dim) + d] : rho[i];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
  // Squared distance in the rotated space, or some partial sum above the
  // current k-th best once it is certain to be above it.
  float leaf_distance(std::uint32_t i) const {
    const float* b = rotated + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim);
    const float bound = top->worstDist();
    float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    int d = 0;
    while (d + 8 <= dim) {
      for (int l = 0; l < 8; ++l) {
        const float t = query[d + l] - b[d + l];
        acc[l] += t * t;
      }
      d += 8;
      const float partial = sum_lanes(acc);
      if (partial > bound) return partial;
    }
    float tail = 0;
    for (; d < dim; ++d) {
      const float t = query[d] - b[d];
      tail += t * t;
    }
    return sum_lanes(acc) + tail;
  }
};

class PcaKdTreeIndex final : public KnnIndex {
 public:
  std::string_view name() const override { return "pca-kdtree"; }

  void build(const float* points, std::int64_t n, int dim, const KnnBuildOptions&) override {
    check_points(name(), points, n, dim);
    tree_.reset();
    pca_.fit(points, n, dim, kMaxReduced, kVarianceKept);
    set(points, n, dim);
    if (n > 0)
      tree_ = std::make_unique<Tree>(pca_.reduced + 1, rows_, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  }

  std::string serialize() const override {
    Writer w;
    pca_.write(w);
    if (tree_) save_tree(*tree_, w);
    return seal(kMagic, static_cast<std::int64_t>(rows_.n), pca_.dim, w.bytes());
  }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    Reader r(unseal(bytes, kMagic, n, dim, name()), name());
    check_points(name(), points, n, dim);
    tree_.reset();
    pca_.read(r, dim);
    set(points, n, dim);
    if (n > 0) tree_ = load_tree(rows_, pca_.reduced + 1, r, kLeafSize, name());
    r.expect_end();
  }

  int query(const float* q, int k, Neighbor* out) const override {
    if (k <= 0 || !tree_) return 0;
    const FlushSubnormals flush;
    float* zq = query_rotated_.data();
    float* cq = query_coords_.data();
    const float rho = pca_.rotate(q, zq, centred_.data());
    std::copy(zq, zq + pca_.reduced, cq);
    cq[pca_.reduced] = rho;
    TopK top(out, k);
    rows_.query = zq;
    rows_.top = &top;
    tree_search(*tree_, cq, cell_dists_, top, kPruneFactor);
    // Report the distances of the original space (the scan's kernel).
    const int found = top.size();
    for (int i = 0; i < found; ++i) {
      const float* x = points_ + static_cast<std::size_t>(out[i].index) * static_cast<std::size_t>(pca_.dim);
      out[i].distance2 = squared_distance(q, x, pca_.dim);
    }
    for (int i = 1; i < found; ++i)  // the rotation's rounding may swap near-ties
      for (int j = i; j > 0 && out[j - 1].distance2 > out[j].distance2; --j) std::swap(out[j - 1], out[j]);
    return found;
  }

 private:
  using Tree = TreeOf<PcaRows>;
  static constexpr std::size_t kLeafSize = 16;
  static constexpr int kMaxReduced = 8;          // measured best of 6..16 on the mocap features (D 50 and 95)
  static constexpr double kVarianceKept = 0.999;  // i.e. fewer only for nearly degenerate data
  static constexpr float kPruneFactor = 1.0f;     // nanoflann's 1+eps: 1 = exact
  static constexpr char kMagic[9] = "tknnpca2";

  void set(const float* points, std::int64_t n, int dim) {
    points_ = points;
    const std::size_t count = static_cast<std::size_t>(n), d = static_cast<std::size_t>(dim);
    centred_.assign(d, 0.0f);
    rotated_.resize(count * d);
    rho_.resize(count);
    {
      const FlushSubnormals flush;  // as in query()
      for (std::size_t i = 0; i < count; ++i) rho_[i] = pca_.rotate(points + i * d, rotated_.data() + i * d, centred_.data());
    }
    rows_ = PcaRows{rotated_.data(), rho_.data(), count, dim, pca_.reduced, nullptr, nullptr};
    cell_dists_.assign(static_cast<std::size_t>(pca_.reduced) + 1, 0.0f);
    query_coords_.assign(static_cast<std::size_t>(pca_.reduced) + 1, 0.0f);
    query_rotated_.assign(d, 0.0f);
  }

  const float* points_ = nullptr;
  PcaFrame pca_;
  std::vector<float> rotated_;  // #n by #dim
  std::vector<float> rho_;      // #n tail norms
  PcaRows rows_;
  std::unique_ptr<Tree> tree_;
  mutable std::vector<float> cell_dists_;
  mutable std::vector<float> query_coords_;
  mutable std::vector<float> query_rotated_;
  mutable std::vector<float> centred_;
};

// ---------------------------------------------------------------------------
// "hnsw": hnswlib's graph, our own search, seeded by a PCA k-d tree.
//
// On motion features plain HNSW search misses whole neighbourhoods (recall
// 0.96 on noisy database rows of the mocap features, and no better at 5× the
// beam width): frames lie on thin curves (the clips), hnswlib's
// neighbour-selection heuristic leaves them few links across (10 on average
// of 32 allowed), and a greedy search from the top-level entry can settle on
// the wrong curve. So the beam also starts from the points around the k-d
// tree leaf the query falls in (one root-to-leaf descent in PcaFrame
// coordinates, no backtracking), which lie near the query along the leading
// principal axes wherever the graph's entry point leads; and it follows the
// rows adjacent in the database as if linked (consecutive frames). With
// these, M 16, ef_construction 200 (100 costs ~0.005 of recall) and a beam
// of 48, recall@8 is ≥ 0.994 on the mocap features, D = 50 and 95
// (bench/bench_knn).

struct SeedRows {
  const float* coords = nullptr;  // #n by (r+1) PcaFrame tree coordinates
  std::size_t n = 0;
  std::size_t stride = 0;

  std::size_t kdtree_get_point_count() const { return n; }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return coords[i * stride + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
  float leaf_distance(std::uint32_t) const { return 0; }  // the seed tree is only descended, never searched
};

class HnswIndex final : public KnnIndex {
 public:
  std::string_view name() const override { return "hnsw"; }

  void build(const float* points, std::int64_t n, int dim, const KnnBuildOptions& options) override {
    set(points, n, dim);
    if (n <= kExactBelow) return;
    const auto count = static_cast<std::size_t>(n);
    const std::size_t stride = static_cast<std::size_t>(dim);
    hnswlib::L2Space space(stride);
    hnswlib::HierarchicalNSW<float> g(&space, count, kM, kEfConstruction, kSeed);
    const int threads = std::max(1, options.threads);
    if (threads == 1) {
      for (std::size_t i = 0; i < count; ++i) g.addPoint(points + i * stride, i);
    } else {  // hnswlib's addPoint is thread-safe; the graph then depends on the schedule
      g.addPoint(points, 0);
      std::atomic<std::size_t> next{1};
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&] {
          for (std::size_t i = next++; i < count; i = next++) g.addPoint(points + i * stride, i);
        });
      for (auto& t : pool) t.join();
    }
    // Copy the graph out, by label (= our row index).
    links0_.assign(count * kStride0, 0);
    levels_.assign(count, 0);
    upper_offset_.assign(count, kNoUpper);
    upper_.clear();
    std::vector<std::uint32_t> label_of(count);
    for (std::size_t i = 0; i < count; ++i)
      label_of[i] = static_cast<std::uint32_t>(g.getExternalLabel(static_cast<hnswlib::tableint>(i)));
    auto copy_list = [&](hnswlib::linklistsizeint* ll, std::uint32_t* dst, std::size_t cap) {
      const std::size_t c = std::min<std::size_t>(g.getListCount(ll), cap);
      dst[0] = static_cast<std::uint32_t>(c);
      for (std::size_t j = 0; j < c; ++j) dst[1 + j] = label_of[ll[1 + j]];
    };
    for (std::size_t i = 0; i < count; ++i) {
      const auto id = static_cast<hnswlib::tableint>(i);
      const std::uint32_t label = label_of[i];
      copy_list(g.get_linklist0(id), links0_.data() + label * kStride0, kMaxM0);
      const int levels = g.element_levels_[i];
      levels_[label] = static_cast<std::uint8_t>(levels);
      if (levels > 0) {
        upper_offset_[label] = static_cast<std::uint32_t>(upper_.size());
        upper_.resize(upper_.size() + static_cast<std::size_t>(levels) * kStrideUpper, 0);
        for (int l = 1; l <= levels; ++l)
          copy_list(g.get_linklist(id, l),
                    upper_.data() + upper_offset_[label] + static_cast<std::size_t>(l - 1) * kStrideUpper, kM);
      }
    }
    entry_ = label_of[g.enterpoint_node_];
    max_level_ = g.maxlevel_;
    // The seed tree.
    seed_pca_.fit(points, n, dim, kSeedReduced, 1.0);
    set_seed_coords();
    seed_tree_ = std::make_unique<SeedTree>(seed_pca_.reduced + 1, seed_rows_,
                                            nanoflann::KDTreeSingleIndexAdaptorParams(kSeedLeaf));
  }

  // Payload: entry, max level; then (when there is a graph) per point its
  // level-0 list (count, ids) and its number of upper levels with their
  // lists; the seed tree's principal axes, and the tree (save_tree).
  std::string serialize() const override {
    Writer w;
    w.put(entry_);
    w.put(static_cast<std::int32_t>(max_level_));
    if (n_ > kExactBelow) {
      for (std::int64_t i = 0; i < n_; ++i) {
        const std::uint32_t* l0 = links0_.data() + static_cast<std::size_t>(i) * kStride0;
        w.put_array(l0, 1 + l0[0]);
        const std::uint32_t off = upper_offset_[static_cast<std::size_t>(i)];
        const std::uint32_t levels = levels_[static_cast<std::size_t>(i)];
        w.put(levels);
        for (std::uint32_t l = 0; l < levels; ++l) {
          const std::uint32_t* lu = upper_.data() + off + l * kStrideUpper;
          w.put_array(lu, 1 + lu[0]);
        }
      }
      seed_pca_.write(w);
      save_tree(*seed_tree_, w);
    }
    return seal(kMagic, n_, dim_, w.bytes());
  }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    Reader r(unseal(bytes, kMagic, n, dim, name()), name());
    set(points, n, dim);
    entry_ = r.get<std::uint32_t>();
    max_level_ = r.get<std::int32_t>();
    if (n <= kExactBelow) {
      r.expect_end();
      return;
    }
    const auto count = static_cast<std::size_t>(n);
    auto bad = [] { throw base::Error("knn hnsw: serialized graph is corrupt"); };
    if (entry_ >= count || max_level_ < 0 || max_level_ > 64) bad();
    links0_.assign(count * kStride0, 0);
    levels_.assign(count, 0);
    upper_offset_.assign(count, kNoUpper);
    upper_.clear();
    auto read_list = [&](std::uint32_t* dst, std::size_t cap) {
      dst[0] = r.get<std::uint32_t>();
      if (dst[0] > cap) bad();
      r.get_array(dst + 1, dst[0]);
      for (std::uint32_t j = 0; j < dst[0]; ++j)
        if (dst[1 + j] >= count) bad();
    };
    for (std::size_t i = 0; i < count; ++i) {
      read_list(links0_.data() + i * kStride0, kMaxM0);
      const auto levels = r.get<std::uint32_t>();
      if (levels > static_cast<std::uint32_t>(max_level_)) bad();
      levels_[i] = static_cast<std::uint8_t>(levels);
      if (levels > 0) {
        upper_offset_[i] = static_cast<std::uint32_t>(upper_.size());
        upper_.resize(upper_.size() + levels * kStrideUpper, 0);
        for (std::uint32_t l = 0; l < levels; ++l) read_list(upper_.data() + upper_offset_[i] + l * kStrideUpper, kM);
      }
    }
    // The search walks level l only through points that have level l.
    if (levels_[entry_] != max_level_) bad();
    for (std::size_t i = 0; i < count; ++i)
      for (std::uint32_t l = 1; l <= levels_[i]; ++l) {
        const std::uint32_t* lu = upper_.data() + upper_offset_[i] + (l - 1) * kStrideUpper;
        for (std::uint32_t j = 1; j <= lu[0]; ++j)
          if (levels_[lu[j]] < l) bad();
      }
    seed_pca_.read(r, dim);
    set_seed_coords();
    seed_tree_ = load_tree(seed_rows_, seed_pca_.reduced + 1, r, kSeedLeaf, name());
    r.expect_end();
  }

  int query(const float* q, int k, Neighbor* out) const override { return search(q, k, out, nullptr, 0); }

  int query_near(const float* q, int k, Neighbor* out, const Neighbor* hints, int hint_count) const override {
    return search(q, k, out, hints, hint_count);
  }

 private:
  int search(const float* q, int k, Neighbor* out, const Neighbor* hints, int hint_count) const {
    if (k <= 0 || n_ == 0) return 0;
    if (n_ <= kExactBelow || k >= n_) return exact_->query(q, k, out);
    const FlushSubnormals flush;
    const int ef = std::max(kEfSearch, k);
    if (pool_.size() < static_cast<std::size_t>(ef) + 1)
      pool_.resize(static_cast<std::size_t>(ef) + 1);  // only for a k above every earlier one
    if (++epoch_ == 0) {  // wrapped: clear the marks
      std::fill(visited_.begin(), visited_.end(), 0);
      epoch_ = 1;
    }
    Candidate* pool = pool_.data();
    int size = 0;
    auto offer = [&](std::uint32_t id, float d) {  // into the sorted pool; returns its slot or ef
      return detail::offer_sorted(pool, size, ef, Candidate{d, id, false});
    };
    // Seeds: the kSeeds points around the query's leaf of the seed tree (one
    // root-to-leaf descent, no backtracking). A subtree's points are
    // contiguous in vAcc, so a window there is a small neighbourhood even
    // where the leaf itself holds a point or two.
    {
      float* c = seed_query_.data();
      seed_pca_.tree_coords(q, c, seed_centred_.data());
      const auto* node = seed_tree_->root_node;
      while (node->child1 != nullptr && node->child2 != nullptr) {
        const auto& cut = node->node_type.sub;
        const float v = c[cut.divfeat];
        node = (v - cut.divlow) + (v - cut.divhigh) < 0 ? node->child1 : node->child2;
      }
      const std::size_t count = seed_tree_->vAcc.size(), seeds = std::min(kSeeds, count);
      const std::size_t centre = (node->node_type.lr.left + node->node_type.lr.right) / 2;
      const std::size_t first = std::min(centre - std::min(centre, seeds / 2), count - seeds);
      const std::uint32_t* ids = seed_tree_->vAcc.data() + first;
      for (std::size_t i = 0; i < seeds; ++i) prefetch_row(ids[i]);
      for (std::size_t i = 0; i < seeds; ++i) {
        visited_[ids[i]] = epoch_;
        offer(ids[i], squared_distance(q, row(ids[i]), dim_));
      }
    }
    // The hints, when given (valid rows only).
    for (int i = 0; i < hint_count; ++i) {
      const std::int64_t h = hints[i].index;
      if (h < 0 || h >= n_) continue;
      const auto id = static_cast<std::uint32_t>(h);
      if (visited_[id] == epoch_) continue;
      visited_[id] = epoch_;
      offer(id, squared_distance(q, row(id), dim_));
    }
    // And the end of hnswlib's greedy descent through the upper layers.
    std::uint32_t cur = entry_;
    float cur_d = squared_distance(q, row(cur), dim_);
    for (int level = max_level_; level >= 1; --level) {
      for (bool changed = true; changed;) {
        changed = false;
        const std::uint32_t* list =
            upper_.data() + upper_offset_[cur] + static_cast<std::size_t>(level - 1) * kStrideUpper;
        for (std::uint32_t j = 1; j <= list[0]; ++j) {
          const float d = squared_distance(q, row(list[j]), dim_);
          if (d < cur_d) {
            cur_d = d;
            cur = list[j];
            changed = true;
          }
        }
      }
    }
    if (visited_[cur] != epoch_) {
      visited_[cur] = epoch_;
      offer(cur, cur_d);
    }
    // Beam search on level 0: the sorted pool keeps the ef best seen, each
    // expanded once (hnswlib's searchBaseLayerST without its two heaps).
    std::uint32_t fresh[kMaxM0 + 2];
    for (int at = 0; at < size;) {
      int next = size;
      if (!pool[at].expanded) {
        pool[at].expanded = true;
        const std::uint32_t* list = links0_.data() + static_cast<std::size_t>(pool[at].id) * kStride0;
        int nf = 0;
        for (std::uint32_t j = 1; j <= list[0]; ++j) {
          const std::uint32_t v = list[j];
          if (visited_[v] == epoch_) continue;
          visited_[v] = epoch_;
          fresh[nf++] = v;
          prefetch_row(v);
        }
        // The rows before and after count as linked too: in a motion
        // database they are the neighbouring frames (elsewhere they are two
        // wasted distances).
        const std::uint32_t u = pool[at].id;
        if (u > 0 && visited_[u - 1] != epoch_) {
          visited_[u - 1] = epoch_;
          fresh[nf++] = u - 1;
        }
        if (u + 1 < static_cast<std::uint32_t>(n_) && visited_[u + 1] != epoch_) {
          visited_[u + 1] = epoch_;
          fresh[nf++] = u + 1;
        }
        for (int f = 0; f < nf; ++f) next = std::min(next, offer(fresh[f], squared_distance(q, row(fresh[f]), dim_)));
      }
      at = next <= at ? next : at + 1;
    }
    const int found = std::min(k, size);
    for (int i = 0; i < found; ++i) out[i] = Neighbor{static_cast<std::int32_t>(pool[i].id), pool[i].distance2};
    return found;
  }

  using SeedTree = TreeOf<SeedRows>;
  static constexpr std::size_t kM = 16;          // hnswlib M: links per point on the upper levels
  static constexpr std::size_t kMaxM0 = 2 * kM;  // and on level 0
  static constexpr std::size_t kEfConstruction = 200;
  static constexpr std::size_t kSeed = 100;
  static constexpr int kEfSearch = 48;              // beam width of a query (at least k)
  static constexpr int kSeedReduced = 8;            // seed tree: 8 principal components + tail norm
  static constexpr std::size_t kSeedLeaf = 8;       // its leaf size
  static constexpr std::size_t kSeeds = 32;         // seeds per query
  static constexpr std::int64_t kExactBelow = 256;  // smaller databases: exact scan, no graph
  static constexpr std::size_t kStride0 = 1 + kMaxM0;
  static constexpr std::size_t kStrideUpper = 1 + kM;
  static constexpr std::uint32_t kNoUpper = std::numeric_limits<std::uint32_t>::max();
  static constexpr char kMagic[9] = "tknnhns2";

  struct Candidate {
    float distance2;
    std::uint32_t id;
    bool expanded;
  };

  const float* row(std::uint32_t i) const {
    return points_ + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim_);
  }
  void prefetch_row(std::uint32_t i) const {
    const char* p = reinterpret_cast<const char*>(row(i));
    for (std::size_t b = 0; b < static_cast<std::size_t>(dim_) * sizeof(float); b += 64) __builtin_prefetch(p + b);
  }
  void set(const float* points, std::int64_t n, int dim) {
    check_points(name(), points, n, dim);
    points_ = points;
    n_ = n;
    dim_ = dim;
    links0_.clear();
    levels_.clear();
    upper_offset_.clear();
    upper_.clear();
    entry_ = 0;
    max_level_ = 0;
    seed_tree_.reset();
    seed_coords_.clear();
    exact_ = make_knn_index("scan");
    exact_->build(points, n, dim, {});
    visited_.assign(static_cast<std::size_t>(n), 0);
    epoch_ = 0;
    pool_.assign(static_cast<std::size_t>(kEfSearch) + 1, Candidate{});
  }

  void set_seed_coords() {
    const std::size_t stride = static_cast<std::size_t>(seed_pca_.reduced) + 1;
    const std::size_t count = static_cast<std::size_t>(n_);
    seed_coords_.resize(count * stride);
    seed_centred_.assign(static_cast<std::size_t>(dim_), 0.0f);
    seed_query_.assign(stride, 0.0f);
    const FlushSubnormals flush;  // as in query()
    for (std::size_t i = 0; i < count; ++i)
      seed_pca_.tree_coords(row(static_cast<std::uint32_t>(i)), seed_coords_.data() + i * stride, seed_centred_.data());
    seed_rows_ = SeedRows{seed_coords_.data(), count, stride};
  }

  const float* points_ = nullptr;
  std::int64_t n_ = 0;
  int dim_ = 0;
  std::vector<std::uint32_t> links0_;        // #n by (1 + kMaxM0): count, neighbours
  std::vector<std::uint8_t> levels_;         // #n: number of levels above 0
  std::vector<std::uint32_t> upper_offset_;  // #n: start of the point's level-1 list in upper_, or kNoUpper
  std::vector<std::uint32_t> upper_;         // per point with levels: levels × (1 + kM)
  std::uint32_t entry_ = 0;
  int max_level_ = 0;
  PcaFrame seed_pca_;
  std::vector<float> seed_coords_;  // #n by (r+1)
  SeedRows seed_rows_;
  std::unique_ptr<SeedTree> seed_tree_;
  std::unique_ptr<KnnIndex> exact_;  // tiny databases and k ≥ n
  mutable std::vector<std::uint16_t> visited_;
  mutable std::uint16_t epoch_ = 0;
  mutable std::vector<Candidate> pool_;
  mutable std::vector<float> seed_query_;
  mutable std::vector<float> seed_centred_;

};

// ---------------------------------------------------------------------------
// "ann": the ANN library's k-d tree (exact, eps = 0).

class AnnIndex final : public KnnIndex {
 public:
  AnnIndex() = default;
  AnnIndex(const AnnIndex&) = delete;
  AnnIndex& operator=(const AnnIndex&) = delete;
  ~AnnIndex() override { release(); }

  std::string_view name() const override { return "ann"; }

  void build(const float* points, std::int64_t n, int dim, const KnnBuildOptions&) override {
    check_points(name(), points, n, dim);
    release();
    points_ = points;
    n_ = n;
    dim_ = dim;
    query_.assign(static_cast<std::size_t>(dim), 0.0);
    if (n == 0) return;
    const int count = static_cast<int>(n);
    pts_ = annAllocPts(count, dim);  // ANN works in double
    for (int i = 0; i < count; ++i)
      for (int d = 0; d < dim; ++d)
        pts_[i][d] = points[static_cast<std::size_t>(i) * static_cast<std::size_t>(dim) + static_cast<std::size_t>(d)];
    tree_ = new ANNkd_tree(pts_, count, dim, kBucketSize, ANN_KD_SUGGEST);
    ensure_k(8);
  }

  // ANN's own Dump() is a text file with the points in it; the build is
  // cheap and deterministic, so store nothing and rebuild.
  std::string serialize() const override { return seal(kMagic, n_, dim_, ""); }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    Reader(unseal(bytes, kMagic, n, dim, name()), name()).expect_end();
    build(points, n, dim, {});
  }

  int query(const float* q, int k, Neighbor* out) const override {
    if (k <= 0 || tree_ == nullptr) return 0;
    const int kk = static_cast<int>(std::min<std::int64_t>(k, n_));
    ensure_k(kk);
    const FlushSubnormals flush;
    for (int d = 0; d < dim_; ++d) query_[static_cast<std::size_t>(d)] = q[d];
    tree_->annkSearch(query_.data(), kk, idx_.data(), dist_.data(), 0.0);
    // Rescore with the float kernel shared by every back-end (and keep the
    // order consistent with those distances).
    TopK top(out, kk);
    for (int i = 0; i < kk; ++i) {
      const auto id = static_cast<std::uint32_t>(idx_[static_cast<std::size_t>(i)]);
      top.addPoint(squared_distance(q, points_ + static_cast<std::size_t>(id) * static_cast<std::size_t>(dim_), dim_), id);
    }
    return top.size();
  }

 private:
  static constexpr int kBucketSize = 1;  // ANN's default
  static constexpr char kMagic[9] = "tknnann1";

  void ensure_k(int k) const {
    if (idx_.size() < static_cast<std::size_t>(k)) {
      idx_.resize(static_cast<std::size_t>(k));
      dist_.resize(static_cast<std::size_t>(k));
    }
  }
  void release() {
    delete tree_;
    tree_ = nullptr;
    if (pts_ != nullptr) annDeallocPts(pts_);
    pts_ = nullptr;
  }

  const float* points_ = nullptr;
  std::int64_t n_ = 0;
  int dim_ = 0;
  ANNpointArray pts_ = nullptr;
  ANNkd_tree* tree_ = nullptr;
  mutable std::vector<double> query_;
  mutable std::vector<ANNidx> idx_;
  mutable std::vector<ANNdist> dist_;
};

template <class T>
std::unique_ptr<KnnIndex> make() {
  return std::make_unique<T>();
}

}  // namespace

std::span<const detail::KnnBackend> detail::extra_knn_backends() {
  static constexpr KnnBackend kBackends[] = {
      {"nanoflann", &make<NanoflannIndex>},
      {"pca-kdtree", &make<PcaKdTreeIndex>},
      {"hnsw", &make<HnswIndex>},
      {"ann", &make<AnnIndex>},
  };
  return kBackends;
}

}  // namespace troupe::perf
