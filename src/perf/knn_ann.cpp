// "ann": exact k-d tree of the ANN library (the one the thesis used). ANN
// allocates on every query (annkSearch news its k-best list) and keeps its
// search state in globals: one ANN query at a time per process. Results are
// rescored with the scan's float kernel (knn_common.h), so it returns
// bit-identical distances.
//
// Serialised form: the sealed framing of knn_common.h, magic "tknnann1",
// empty payload (the build is cheap and deterministic: restore rebuilds).
#include <ANN/ANN.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "perf/knn_common.h"

namespace troupe::perf::detail {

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
    payload_reader(unseal(bytes, kMagic, n, dim, name()), name()).expect_end();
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
      top.addPoint(squared_distance(q, points_ + static_cast<std::size_t>(id) * static_cast<std::size_t>(dim_), dim_),
                   id);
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

std::unique_ptr<KnnIndex> make_ann_index() { return std::make_unique<AnnIndex>(); }

}  // namespace troupe::perf::detail
