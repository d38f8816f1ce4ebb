// "pca-kdtree": exact: a nanoflann k-d tree over the leading principal
// components of the features plus one coordinate holding the norm of the
// rest (a lower bound of the full distance, so the tree prunes safely),
// leaves scored with the full distance. Query scratch lives in the index
// object: one object must not be queried from two threads at once.
//
// Serialised form: the sealed framing of knn_common.h, magic "tknnpca2",
// payload the principal axes (PcaFrame::write) and the tree (save_tree).
#include <algorithm>
#include <memory>
#include <utility>

#include "perf/knn_common.h"
#include "perf/knn_pca_frame.h"
#include "perf/knn_tree.h"

namespace troupe::perf::detail {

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
    base::BinaryWriter w;
    pca_.write(w);
    if (tree_) save_tree(*tree_, w);
    return seal(kMagic, static_cast<std::int64_t>(rows_.n), pca_.dim, w.bytes());
  }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    auto r = payload_reader(unseal(bytes, kMagic, n, dim, name()), name());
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
  static constexpr int kMaxReduced = 8;           // measured best of 6..16 on the mocap features (D 50 and 95)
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
      for (std::size_t i = 0; i < count; ++i)
        rho_[i] = pca_.rotate(points + i * d, rotated_.data() + i * d, centred_.data());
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

std::unique_ptr<KnnIndex> make_pca_kdtree_index() { return std::make_unique<PcaKdTreeIndex>(); }

}  // namespace troupe::perf::detail
