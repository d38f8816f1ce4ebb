// Private to the k-NN sources: the principal axes of a point set (PcaFrame),
// used by "pca-kdtree" (knn_pca_kdtree.cpp) and by the seeds of "hnsw"
// (knn_hnsw.cpp).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "base/binary_io.h"
#include "base/error.h"
#include "perf/knn_common.h"

namespace troupe::perf::detail {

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
  int reduced = 1;           // r
  std::vector<float> mean;   // #dim
  std::vector<float> basis;  // #dim by #dim, row a = principal axis a (falling variance)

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

  void write(base::BinaryWriter& w) const {
    w.put(static_cast<std::int32_t>(reduced));
    w.put_array(mean.data(), mean.size());
    w.put_array(basis.data(), basis.size());
  }
  void read(base::BinaryReader& r, int d) {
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

}  // namespace troupe::perf::detail
