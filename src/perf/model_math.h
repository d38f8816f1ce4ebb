// Private to the local-model sources (local_model.cpp, kcca_model.cpp,
// local_pca_model.cpp, local_linear_model.cpp, knn_blend_model.cpp): the
// Eigen types, workspaces and helpers they share. Nothing else includes it,
// so Eigen stays out of every public header.
//
// Allocation policy (local_model.h: no allocation per frame). Everything
// sized by m (the number of training pairs) lives in fixed-capacity Eigen
// matrices of at most kInlineM×kInlineM, stored in the model, so m may vary
// from frame to frame without touching the heap; Eigen's eigen solvers and
// Cholesky factorisations on those types keep their workspaces inline too.
// Everything sized by dx or dy lives in grow-only buffers (Buffer) viewed
// through Eigen::Map, so it is allocated once for the largest (m, dx, dy)
// seen. Training sets with m > kInlineM take a fully dynamic copy of the
// same code (SizeDispatch), which does allocate whenever m changes.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

#include <string_view>
#include <utility>
#include <vector>
#include "base/error.h"

#include "base/error.h"
#include "perf/local_model.h"

namespace troupe::perf::detail {

// Largest m served by the fixed-capacity (allocation-free) workspaces. The
// pipeline uses m ≤ 16 (k = 8 of this frame + 8 of the previous one); 32
// leaves room for k = 16.
inline constexpr int kInlineM = 32;

// m×m (or m×l, l×l: l ≤ m) matrices and m-vectors with capacity MaxM.
template <int MaxM>
using SqMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxM, MaxM>;
template <int MaxM>
using MVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxM, 1>;

template <int MaxM>
using IndexVec = Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1, Eigen::ColMajor, MaxM, 1>;

using RowMajorMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// Training data as handed in: m×dx / m×dy, row-major.
using ConstRowMap = Eigen::Map<const RowMajorMat>;
using RowMap = Eigen::Map<RowMajorMat>;
using ColMap = Eigen::Map<Eigen::MatrixXd>;
using ConstColMap = Eigen::Map<const Eigen::MatrixXd>;
using VecMap = Eigen::Map<Eigen::VectorXd>;
using ConstVecMap = Eigen::Map<const Eigen::VectorXd>;

// Grow-only storage behind the dx/dy-sized Eigen::Map views: take(n) only
// allocates when n exceeds every earlier request.
class Buffer {
 public:
  double* take(std::size_t n) {
    if (data_.size() < n) data_.resize(n);
    return data_.data();
  }
  const double* data() const { return data_.data(); }
  double* data() { return data_.data(); }

 private:
  std::vector<double> data_;
};

// Throws base::Error for m < 1, dx < 1, dy < 1, null data or a
// non-finite training value (naming the model, the row and the column).
void validate_training_set(const TrainingSet& set, std::string_view model);

// D(i,j) = ‖x_i − x_j‖² for the rows of X (m×d). Exact zeros for duplicated rows.
template <int MaxM>
void pairwise_squared_distances(const ConstRowMap& X, SqMat<MaxM>& D) {
  const Eigen::Index m = X.rows();
  D.resize(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    D(i, i) = 0.0;
    for (Eigen::Index j = i + 1; j < m; ++j) {
      const double d = (X.row(i) - X.row(j)).squaredNorm();
      D(i, j) = d;
      D(j, i) = d;
    }
  }
}

// Mean (over the m rows) of the squared distance to the rows' mean, from the
// pairwise squared distances: (1/m)Σ‖x_i − x̄‖² = Σ_ij D_ij / (2m²).
template <int MaxM>
double mean_squared_spread(const SqMat<MaxM>& D) {
  const double m = static_cast<double>(D.rows());
  return D.sum() / (2.0 * m * m);
}

// Double-centres a symmetric kernel matrix in place, K ← HKH with
// H = I − 11ᵀ/m, and returns the row means of the raw K and its grand mean,
// which centre a test kernel vector consistently:
//   k̃(x) = k(x) − row_mean − (mean(k(x)) − grand_mean)·1.
template <int MaxM>
void centre_kernel(SqMat<MaxM>& K, MVec<MaxM>& row_mean, double& grand_mean) {
  const Eigen::Index m = K.rows();
  row_mean.resize(m);
  row_mean.noalias() = K.rowwise().mean();
  grand_mean = row_mean.mean();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < m; ++i) K(i, j) += grand_mean - row_mean(i) - row_mean(j);
}

// Rows of X (m×d) minus their mean, into Xc (m×d); the mean into mu (d).
// The mean is taken of the differences to the first row, so identical rows
// give exact zeros (no rounding noise masquerading as variance).
inline void centre_rows(const ConstRowMap& X, RowMap& Xc, VecMap& mu) {
  const Eigen::Index m = X.rows();
  for (Eigen::Index i = 0; i < m; ++i) Xc.row(i) = X.row(i) - X.row(0);
  mu.noalias() = Xc.colwise().mean().transpose();
  for (Eigen::Index i = 0; i < m; ++i) Xc.row(i) -= mu.transpose();
  mu += X.row(0).transpose();
}

// Views of what centre_rows() wrote into a model's grow-only buffers.
struct CentredRows {
  RowMap rows;  // m×d: x_i − x̄
  VecMap mean;  // d: x̄
};

// centre_rows() of X (m×d) into grow-only storage: the centred rows into
// `rows` (m·d doubles), the mean into `mean` (d). The views stay valid until
// the next take() of either buffer.
inline CentredRows centre_rows(const ConstRowMap& X, Buffer& rows, Buffer& mean) {
  const Eigen::Index m = X.rows(), d = X.cols();
  CentredRows c{RowMap(rows.take(static_cast<std::size_t>(m) * static_cast<std::size_t>(d)), m, d),
                VecMap(mean.take(static_cast<std::size_t>(d)), d)};
  centre_rows(X, c.rows, c.mean);
  return c;
}

// Rows of A (r×c, any Eigen matrix) minus their mean, in place; the plain
// column means (c) into `mean` (resized). Unlike centre_rows(), no shift by
// the first row: for derived coordinates, not raw training data.
template <typename Mat, typename Vec>
void subtract_row_mean(Mat& A, Vec& mean) {
  mean.resize(A.cols());
  mean.noalias() = A.colwise().mean().transpose();
  A.rowwise() -= mean.transpose();
}

// 1/v, or 0 when v ≤ 0, v is NaN or 1/v overflows: the inverse of a scale
// (a spread, 2σ²) that degrades to 0 for coincident data.
inline double reciprocal_or_zero(double v) {
  const double inv = 1.0 / v;
  return (v > 0.0 && std::isfinite(inv)) ? inv : 0.0;
}

// Base of every Core (SizeDispatch below): the model's options and the
// shape of the training set it was last fitted to, m pairs (x_i ∈ R^dx,
// y_i ∈ R^dy).
class CoreBase {
 public:
  explicit CoreBase(const LocalModelOptions& options) : opt_(options) {}

 protected:
  // Records the shape of `set` (already validated) in m_, dx_, dy_; returns
  // row-major views of its inputs X (m×dx) and outputs Y (m×dy).
  std::pair<ConstRowMap, ConstRowMap> begin_fit(const TrainingSet& set) {
    m_ = set.m;
    dx_ = set.dx;
    dy_ = set.dy;
    return {ConstRowMap(set.x, m_, dx_), ConstRowMap(set.y, m_, dy_)};
  }

  LocalModelOptions opt_;
  int m_ = 0, dx_ = 0, dy_ = 0;
};

// Pivoted (incomplete) Cholesky of a symmetric positive semi-definite K
// (m×m): K ≈ G Gᵀ with G = G_out.leftCols(r), r ≤ max_rank, stopping when
// the largest residual diagonal entry is ≤ tol (Fine & Scheinberg 2001; the
// "partial Gram-Schmidt" of Hardoon et al. §4). The pivot columns of K are
// reproduced exactly, G(pivot[k], j) = 0 for j > k, and G's columns are
// linearly independent. resid is scratch (m). Returns r.
template <int MaxM>
int pivoted_cholesky(const SqMat<MaxM>& K, double tol, int max_rank, SqMat<MaxM>& G, MVec<MaxM>& resid,
                     IndexVec<MaxM>& pivot) {
  const Eigen::Index m = K.rows();
  G.resize(m, m);
  pivot.resize(m);
  resid = K.diagonal();
  int r = 0;
  while (r < max_rank && r < m) {
    Eigen::Index j = 0;
    const double dj = resid.maxCoeff(&j);
    if (!(dj > tol)) break;
    G.col(r) = K.col(j);
    if (r > 0) G.col(r).noalias() -= G.leftCols(r) * G.row(j).head(r).transpose();
    G.col(r) /= std::sqrt(dj);
    for (int k = 0; k < r; ++k) G(pivot(k), r) = 0.0;  // exact zeros above the pivot
    pivot(r) = j;
    resid -= G.col(r).cwiseAbs2();
    resid(j) = 0.0;
    ++r;
  }
  return r;
}

// Number of eigenvalues (ascending, as SelfAdjointEigenSolver returns them)
// that count as non-zero: above rel × the largest and above abs_floor. The
// kept ones are the last `rank` entries.
template <typename Vector>
int numerical_rank(const Vector& eigenvalues_ascending, double rel, double abs_floor) {
  const Eigen::Index n = eigenvalues_ascending.size();
  if (n == 0) return 0;
  const double top = eigenvalues_ascending(n - 1);
  const double tol = std::max(rel * top, abs_floor);
  int r = 0;
  for (Eigen::Index i = n - 1; i >= 0 && eigenvalues_ascending(i) > tol; --i) ++r;
  return r;
}

// The ridge parameter actually used for a least-squares step whose normal
// matrix has trace `trace` over `n` unknowns: ridge × trace/n (the mean
// eigenvalue), floored at 1e-10 × trace/n so the Cholesky factorisation of a
// rank-deficient normal matrix stays well defined even with ridge = 0.
inline double scaled_ridge(double ridge, double trace, Eigen::Index n) {
  const double mean_eig = n > 0 ? trace / static_cast<double>(n) : 0.0;
  if (!(mean_eig > 0.0) || !std::isfinite(mean_eig)) return 1.0;
  return std::max(ridge, 1e-10) * mean_eig;
}

// Sets y (dy) to the stored mean when the prediction is not finite (a NaN or
// infinite query, overflow): predict() never returns NaN.
inline void finite_or_mean(double* y, const double* mean, int dy) {
  for (int j = 0; j < dy; ++j) {
    if (!std::isfinite(y[j])) {
      for (int k = 0; k < dy; ++k) y[k] = mean[k];
      return;
    }
  }
}

// Holds one Core<kInlineM> for m ≤ kInlineM and, created on first need, one
// Core<Eigen::Dynamic> for larger sets. Core<MaxM> provides
//   explicit Core(const LocalModelOptions&);
//   void fit(const TrainingSet&);          // set already validated
//   void predict(const double* x, double* y) const;
template <template <int> class Core>
class SizeDispatch {
 public:
  explicit SizeDispatch(const LocalModelOptions& options) : options_(options) {}

  void fit(const TrainingSet& set, std::string_view model) {
    validate_training_set(set, model);
    fitted_ = false;
    if (set.m <= kInlineM) {
      if (!small_) small_ = std::make_unique<Core<kInlineM>>(options_);
      small_->fit(set);
      large_active_ = false;
    } else {
      if (!large_) large_ = std::make_unique<Core<Eigen::Dynamic>>(options_);
      large_->fit(set);
      large_active_ = true;
    }
    fitted_ = true;
  }

  void predict(const double* x, double* y, std::string_view model) const {
    if (!fitted_) throw std::logic_error(std::string(model) + ": predict() called before a successful fit()");
    if (large_active_)
      large_->predict(x, y);
    else
      small_->predict(x, y);
  }

 private:
  LocalModelOptions options_;
  std::unique_ptr<Core<kInlineM>> small_;
  std::unique_ptr<Core<Eigen::Dynamic>> large_;
  bool large_active_ = false;
  bool fitted_ = false;
};

// One LocalModel per Core; Core::kName is the factory name.
template <template <int> class Core>
class DispatchModel final : public LocalModel {
 public:
  explicit DispatchModel(const LocalModelOptions& options) : impl_(options) {}
  std::string_view name() const override { return Core<kInlineM>::kName; }
  void fit(const TrainingSet& set) override { impl_.fit(set, name()); }
  void predict(const double* x, double* y_out) const override { impl_.predict(x, y_out, name()); }

 private:
  SizeDispatch<Core> impl_;
};

// The per-model factories (one per *_model.cpp), called by make_local_model
// after it has validated the options.
std::unique_ptr<LocalModel> make_kcca_model(const LocalModelOptions& options);
std::unique_ptr<LocalModel> make_local_pca_model(const LocalModelOptions& options);
std::unique_ptr<LocalModel> make_local_linear_model(const LocalModelOptions& options);
std::unique_ptr<LocalModel> make_knn_blend_model(const LocalModelOptions& options);

}  // namespace troupe::perf::detail
