// Private to the k-NN sources: the nanoflann plumbing shared by
// "nanoflann" (knn_nanoflann.cpp), "pca-kdtree" (knn_pca_kdtree.cpp) and the
// seed tree of "hnsw" (knn_hnsw.cpp), and the trees' serialised form.
//
// Shapes and units as in knn_common.h: tree coordinates and distances are
// floats in the feature space (squared distances, never square-rooted).
#pragma once

#include <cstdint>
#include <memory>
#include <nanoflann.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "base/binary_io.h"
#include "base/error.h"
#include "perf/knn_common.h"

namespace troupe::perf::detail {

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
void save_tree(const TreeOf<Rows>& tree, base::BinaryWriter& w) {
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
std::unique_ptr<TreeOf<Rows>> load_tree(const Rows& rows, int tree_dim, base::BinaryReader& r, std::size_t leaf_size,
                                        std::string_view who) {
  using Tree = TreeOf<Rows>;
  using Node = typename Tree::Node;
  auto bad = [&] { throw base::Error("knn " + std::string(who) + ": serialized tree is corrupt"); };
  auto tree = std::make_unique<Tree>(tree_dim, rows,
                                     nanoflann::KDTreeSingleIndexAdaptorParams(
                                         leaf_size, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex));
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

}  // namespace troupe::perf::detail
