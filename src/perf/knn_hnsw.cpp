// "hnsw": approximate: a hierarchical navigable small-world graph built by
// hnswlib, searched by our own allocation-free beam search over a copy of
// that graph (hnswlib's searchKnn returns a std::priority_queue, i.e.
// allocates on every query), seeded from a PCA k-d tree as well as from the
// graph's entry point. Candidates are scored with the scan's float kernel
// (knn_common.h). Query scratch lives in the index object: one object must
// not be queried from two threads at once.
//
// Serialised form: the sealed framing of knn_common.h, magic "tknnhns2";
// the payload is described at serialize().
// hnswlib.h defines non-inline functions: include it in this one file only.
// hnswlib 0.6.2's SSE prefetches read the link-list entry after the last one
// (hnswalg.h:214, searchBaseLayer, used by addPoint): harmless, but
// AddressSanitizer reports it, so under ASan use hnswlib's plain code paths.
#if defined(__SANITIZE_ADDRESS__)
#define NO_MANUAL_VECTORIZATION
#endif
#include <hnswlib/hnswlib.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "perf/knn_common.h"
#include "perf/knn_pca_frame.h"
#include "perf/knn_tree.h"

namespace troupe::perf::detail {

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
    base::BinaryWriter w;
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
    auto r = payload_reader(unseal(bytes, kMagic, n, dim, name()), name());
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
    if (++epoch_ == 0) {                               // wrapped: clear the marks
      std::fill(visited_.begin(), visited_.end(), 0);
      epoch_ = 1;
    }
    Candidate* pool = pool_.data();
    int size = 0;
    auto offer = [&](std::uint32_t id, float d) {  // into the sorted pool; returns its slot or ef
      return offer_sorted(pool, size, ef, Candidate{d, id, false});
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
    exact_ = make_scan_index();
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

std::unique_ptr<KnnIndex> make_hnsw_index() { return std::make_unique<HnswIndex>(); }

}  // namespace troupe::perf::detail
