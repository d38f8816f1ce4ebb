// The exact linear scan ("scan").
//
// The scan is the reference of every other back-end: bench_knn measures their
// recall against it and their speed-up over it, so it is written to be as fast
// as a plain scan honestly gets on one core: one pass over the contiguous
// #n by #dim float rows, a distance kernel the compiler vectorises (eight
// independent partial sums, so no -ffast-math reassociation is needed), and the
// running top k kept sorted in the caller's output array (insertion, k is 8 in
// the per-frame path) — no heap, no allocation, no second pass. The kernel and
// the insertion are shared with the other back-ends (knn_common.h).
//
// Serialised form: a header only, "tknnscn1", n and dim (int64), 24 bytes
// (the scan has no data of its own), so restore() can check that it is given
// the points it was built over.
#include <cstring>
#include <limits>

#include "perf/knn_common.h"

namespace troupe::perf::detail {

class ScanIndex final : public KnnIndex {
 public:
  std::string_view name() const override { return "scan"; }

  void build(const float* points, std::int64_t n, int dim, const KnnBuildOptions&) override { set(points, n, dim); }

  std::string serialize() const override {
    base::BinaryWriter w;
    w.put_array(kMagic, 8);
    w.put(n_);
    w.put(static_cast<std::int64_t>(dim_));
    return w.take();
  }

  void restore(std::string_view bytes, const float* points, std::int64_t n, int dim) override {
    if (bytes.size() != kHeaderSize || std::memcmp(bytes.data(), kMagic, 8) != 0)
      throw base::Error("knn scan: serialized data is not a scan index");
    auto r = payload_reader(bytes.substr(8), name());
    const auto sn = r.get<std::int64_t>();
    const auto sdim = r.get<std::int64_t>();
    if (sn != n || sdim != dim)
      throw base::Error("knn scan: index was built over " + std::to_string(sn) + " points of dimension " +
                        std::to_string(sdim) + ", restored over " + std::to_string(n) + " of " + std::to_string(dim));
    set(points, n, dim);
  }

  int query(const float* q, int k, Neighbor* out) const override {
    if (k <= 0 || n_ == 0) return 0;
    const FlushSubnormals flush;
    const std::int64_t kk = k < n_ ? k : n_;
    const int want = static_cast<int>(kk);
    const float* row = points_;
    int count = 0;
    float worst = std::numeric_limits<float>::infinity();  // out[want-1] once full
    for (std::int64_t i = 0; i < n_; ++i, row += dim_) {
      const float d2 = squared_distance(q, row, dim_);
      if (count == want && !(d2 < worst)) continue;
      // Into the sorted out[0..count), dropping the last when full.
      insert_sorted(out, count, want, Neighbor{static_cast<std::int32_t>(i), d2});
      if (count == want) worst = out[want - 1].distance2;
    }
    return count;
  }

 private:
  static constexpr std::size_t kHeaderSize = 24;
  static constexpr char kMagic[9] = "tknnscn1";

  void set(const float* points, std::int64_t n, int dim) {
    if (n < 0 || dim <= 0 || (n > 0 && points == nullptr))
      throw base::Error("knn scan: need n >= 0 points of dimension >= 1");
    if (n > std::numeric_limits<std::int32_t>::max())
      throw base::Error("knn scan: more points than a 32-bit Neighbor::index can name");
    points_ = points;
    n_ = n;
    dim_ = dim;
  }

  const float* points_ = nullptr;
  std::int64_t n_ = 0;
  int dim_ = 0;
};

std::unique_ptr<KnnIndex> make_scan_index() { return std::make_unique<ScanIndex>(); }

}  // namespace troupe::perf::detail
