// "nanoflann": exact k-d tree (nanoflann) over the full #dim features,
// leaves scored with the scan's float kernel (knn_common.h), so it returns
// bit-identical distances. Query scratch lives in the index object: one
// object must not be queried from two threads at once.
//
// Serialised form: the sealed framing of knn_common.h, magic "tknnnfl2",
// payload the tree (save_tree, knn_tree.h).
#include <algorithm>
#include <memory>

#include "perf/knn_common.h"
#include "perf/knn_tree.h"

namespace troupe::perf::detail {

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
    base::BinaryWriter w;
    if (tree_) save_tree(*tree_, w);
    return seal(kMagic, static_cast<std::int64_t>(rows_.n), rows_.dim, w.bytes());
  }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    auto r = payload_reader(unseal(bytes, kMagic, n, dim, name()), name());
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

std::unique_ptr<KnnIndex> make_nanoflann_index() { return std::make_unique<NanoflannIndex>(); }

}  // namespace troupe::perf::detail
