// Private to the k-NN sources (knn_index.cpp: the registry and the sealed
// form; knn_scan.cpp, knn_nanoflann.cpp, knn_pca_kdtree.cpp, knn_hnsw.cpp,
// knn_ann.cpp: one back-end each): the distance kernel, the running sorted
// top k and the subnormal guard they all share, so that every exact back-end
// reports bit-identical distances to the scan's (tests/test_knn_index.cpp
// checks), and the serialised framing they all use. Nothing else includes it.
//
// Shapes and units: points and queries are rows of #dim floats in the
// feature space of knn_index.h (already weighted and normalised);
// distances are squared Euclidean distances in that space (float), never
// square-rooted.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "base/binary_io.h"
#include "base/error.h"
#include "perf/knn_index.h"

namespace troupe::perf::detail {

// The back-ends' factories (one per file), listed by knn_index.cpp's registry.
std::unique_ptr<KnnIndex> make_scan_index();
std::unique_ptr<KnnIndex> make_nanoflann_index();
std::unique_ptr<KnnIndex> make_pca_kdtree_index();
std::unique_ptr<KnnIndex> make_hnsw_index();
std::unique_ptr<KnnIndex> make_ann_index();

inline constexpr float kInf = std::numeric_limits<float>::infinity();

// Throws base::Error unless #n ≥ 0 points of #dim ≥ 1 floats are given and
// every index fits a 32-bit Neighbor::index.
inline void check_points(std::string_view who, const float* points, std::int64_t n, int dim) {
  if (n < 0 || dim <= 0 || (n > 0 && points == nullptr))
    throw base::Error("knn " + std::string(who) + ": need n >= 0 points of dimension >= 1");
  if (n >= std::numeric_limits<std::int32_t>::max())
    throw base::Error("knn " + std::string(who) + ": more points than a 32-bit index can name");
}

// Serialised form of every back-end but the scan: an 8-byte magic, n and
// dim (int64), then the payload sealed (base/binary_io.h: its size and
// checksum, then the bytes). unseal() returns the payload and throws
// base::Error when the magic, sizes or hash do not match.
std::string seal(const char (&magic)[9], std::int64_t n, int dim, std::string_view payload);
std::string_view unseal(std::string_view bytes, const char (&magic)[9], std::int64_t n, int dim, std::string_view who);
// Reads a payload; errors are prefixed "knn <who>".
inline base::BinaryReader payload_reader(std::string_view payload, std::string_view who) {
  return base::BinaryReader(payload, "knn " + std::string(who));
}

// The sum of eight lane accumulators, always in this pairing (so the
// result does not depend on how the caller's loop is vectorised).
inline float sum_lanes(const float (&acc)[8]) {
  return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

// Squared Euclidean distance ‖a − b‖² of two #dim float rows. Eight lanes
// of partial sums: GCC turns the inner loop into packed SSE (two 4-wide
// sub/mul/add per step) at -O3 without reassociating a single accumulator
// (no -ffast-math needed); the last dim mod 8 components go into a separate
// tail sum added last.
inline float squared_distance(const float* a, const float* b, int dim) {
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int d = 0;
  for (; d + 8 <= dim; d += 8)
    for (int l = 0; l < 8; ++l) {
      const float t = a[d + l] - b[d + l];
      acc[l] += t * t;
    }
  float tail = 0;
  for (; d < dim; ++d) {
    const float t = a[d] - b[d];
    tail += t * t;
  }
  return sum_lanes(acc) + tail;
}

// Inserts `item` into items[0..count), kept sorted by ascending
// item.distance2 (nearest first), which holds at most `capacity` (≥ 1)
// entries: count grows by one until it reaches capacity, after which the
// last (farthest) entry drops out. The caller has checked that a full list's
// last entry is farther than `item`. Equal distances keep the earlier entry
// first. Returns the slot `item` went to. Item is any type with a float
// distance2 (Neighbor, a back-end's candidate); no allocation.
template <class Item>
inline int insert_sorted(Item* items, int& count, int capacity, const Item& item) {
  int j = count < capacity ? count++ : capacity - 1;
  while (j > 0 && items[j - 1].distance2 > item.distance2) {
    items[j] = items[j - 1];
    --j;
  }
  items[j] = item;
  return j;
}

// insert_sorted() unless the list is full and `item` is not nearer than its
// last entry; then returns `capacity` and leaves the list as it is.
template <class Item>
inline int offer_sorted(Item* items, int& count, int capacity, const Item& item) {
  if (count == capacity && !(item.distance2 < items[capacity - 1].distance2)) return capacity;
  return insert_sorted(items, count, capacity, item);
}

// The running k best, sorted nearest first, in the caller's array. Also the
// result set nanoflann's searchLevel() fills (worstDist/addPoint).
class TopK {
 public:
  TopK(Neighbor* out, int k) : out_(out), k_(k) {}
  float worstDist() const { return count_ == k_ ? out_[k_ - 1].distance2 : kInf; }
  bool addPoint(float d2, std::uint32_t index) {
    offer_sorted(out_, count_, k_, Neighbor{static_cast<std::int32_t>(index), d2});
    return true;  // keep searching
  }
  int size() const { return count_; }

 private:
  Neighbor* out_;
  int k_;
  int count_ = 0;
};

// Flushes subnormal floats to zero (FTZ, DAZ) for one query, restoring the
// caller's mode after. Feature rows can hold values like 1e-20 where a
// component is zero up to rounding; their squares are subnormal, and x86
// takes a ~100-cycle assist on every such operation, making a query several
// times slower for no change in the result (they contribute < 1e-37).
class FlushSubnormals {
 public:
#if defined(__SSE__)
  FlushSubnormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushSubnormals() { _mm_setcsr(saved_); }
#else
  FlushSubnormals() = default;
#endif
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

 private:
#if defined(__SSE__)
  unsigned saved_;
#endif
};

}  // namespace troupe::perf::detail
