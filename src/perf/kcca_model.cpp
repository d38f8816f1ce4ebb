// kcca: regression through regularised kernel CCA (thesis §3.4.2; Hardoon,
// Szedmak & Shawe-Taylor 2004, "Canonical correlation analysis: an overview
// with application to learning methods", §3.3–3.4).
//
// Shapes: m training pairs, x_i ∈ R^dx, y_i ∈ R^dy, l kept canonical pairs.
//
// Kernels. Gaussian k(a,b) = exp(−‖a−b‖²/2σ²) with σ = sigma_scale·s, where
// s² = (1/m)Σ‖x_i − x̄‖² is the mean squared distance of the training inputs
// to their mean (the "standard deviation" of the point cloud; pairwise
// distances then average 2s², so off-diagonal kernel values sit around e⁻¹
// whatever dx is — a per-dimension std would give exp(−dx) ≈ 0 at dx = 35).
// The outputs get their own σ_y from their own spread. When the points
// coincide (s = 0) the kernel is the constant 1, whose centred matrix is 0.
// Polynomial k(a,b) = (ãᵀb̃ + c)^p evaluated on standardised points
// ã = (a − x̄)/s: an affine change of variables, so the same function class
// (polynomials of degree ≤ p for c > 0), but kernel values of order (1+c)^p
// instead of ‖a‖^2p, which keeps the eigenproblem well scaled for positions
// in centimetres.
//
// Centring. K̃ = HKH, H = I − 11ᵀ/m; a test vector k(x) = (k(x,x_i))_i is
// centred with the training row means r and grand mean t:
//   k̃(x) = k(x) − r − (mean(k(x)) − t)·1,
// which reproduces column i of K̃ for x = x_i.
//
// Regularised KCCA. Maximise αᵀK̃xK̃yβ subject to αᵀ(K̃x² + κx K̃x)α = 1 and
// βᵀ(K̃y² + κy K̃y)β = 1 — Hardoon et al.'s regularised problem, whose
// stationarity conditions are the generalised eigenproblem
//   (K̃x + κx I)⁻¹ K̃y (K̃y + κy I)⁻¹ K̃x α = ρ² α —
// with κ = kcca_regularization × trace(K̃)/m (relative to the mean eigenvalue
// of each centred kernel, so it is scale free). It is solved as Hardoon et
// al. §4 suggest, through low-rank factors: pivoted (incomplete) Cholesky
// K̃ ≈ G Gᵀ (G m×r, stopping at a residual diagonal of 1e-9·max diag(K̃),
// which also drops the constant direction, duplicates and rounding noise),
// then with GᵀG + κI = LLᵀ and F = G L⁻ᵀ
//   K̃² + κK̃ = G L Lᵀ Gᵀ,  p = LᵀGᵀα  ⇒  the constraint is ‖p‖ = 1 and
//   K̃α = F p, so ρ = max pᵀ (FxᵀFy) q: the canonical correlations are the
// singular values of M = FxᵀFy (rx×ry), M = W diag(ρ) Vᵀ, taken from the
// symmetric eigenproblem of the smaller of MMᵀ, MᵀM — the only
// eigendecomposition in the fit (the rest is Cholesky and triangular
// solves). The l = min(bases, rx, ry) leading pairs with ρ > 1e-6 are kept.
// X̂ = α solves LᵀGᵀα = W on the pivot points (the Nyström extension of the
// incomplete Cholesky basis), so X̂ᵀk̃(x_i) = K̃xα reproduces F_x W at every
// training input; ȳ_i = (K̃yβ)_i = (Fy V)_i.
//
// Regression (thesis eq. 3.4, 3.5) with affine terms and ridge
// λ = ridge × (trace of the normal matrix)/l:
//   z_i = X̂ᵀk̃(x_i) = (K̃x α)_i,   ȳ_i = (K̃y β)_i
//   A = argmin Σ‖A(z_i − z̄) − (ȳ_i − ȳ̄)‖² + λ_A‖A‖²      (l × l)
//   B = argmin Σ‖B(ȳ_i − ȳ̄) − (y_i − ȳ_y)‖² + λ_B‖B‖²    (dy × l)
// so y(x) = ȳ_y + B·A·(X̂ᵀk̃(x) − z̄); B·A (dy × l) and the offset are folded
// at fit time, so predict() is m kernel evaluations, an l×m and a dy×l
// product. The training-output mean is reproduced exactly, m = 1 or
// coincident inputs/outputs give l = 0 and predict the training-output mean.
#include <cmath>
#include <string_view>

#include "perf/model_math.h"

namespace troupe::perf::detail {

namespace {

double int_power(double b, int p) {
  double r = 1.0;
  for (int i = 0; i < p; ++i) r *= b;
  return r;
}

template <int MaxM>
class KccaCore : private CoreBase {
 public:
  static constexpr std::string_view kName = "kcca";

  using CoreBase::CoreBase;

  void fit(const TrainingSet& set) {
    const auto [X, Y] = begin_fit(set);
    const Eigen::Index m = m_;

    // Outputs: mean and centred copy (used by the polynomial kernel and by B).
    const auto [Yc, mu_y] = centre_rows(Y, yc_, mu_y_);
    VecMap y0(y0_.take(static_cast<std::size_t>(dy_)), dy_);
    y0 = mu_y;
    l_ = 0;
    if (m < 2) return;

    // Input kernel (kept for predict) and output kernel, both centred.
    const double diag_x = input_kernel(X);
    centre_kernel(Kx_, row_mean_, grand_mean_);
    const double diag_y = output_kernel(Y, Yc);
    double unused_grand = 0.0;
    centre_kernel(Ky_, row_mean_y_, unused_grand);

    // Low-rank factors K̃ ≈ G Gᵀ by pivoted (incomplete) Cholesky.
    const int max_rank = m_ - 1;  // centring removes the constant direction
    const int rx = pivoted_cholesky(Kx_, kernel_tolerance(Kx_, diag_x), max_rank, Gx_, resid_, piv_x_);
    const int ry = pivoted_cholesky(Ky_, kernel_tolerance(Ky_, diag_y), max_rank, Gy_, resid_, piv_y_);
    if (rx == 0 || ry == 0) return;
    const auto Gx = Gx_.leftCols(rx);
    const auto Gy = Gy_.leftCols(ry);

    // Regularised whitening: Fᵀ = L⁻¹Gᵀ with GᵀG + κI = LLᵀ, so that
    // K̃² + κK̃ = G L Lᵀ Gᵀ and K̃α = F p with p = LᵀGᵀα.
    const double md = static_cast<double>(m);
    const double kappa_x = opt_.kcca_regularization * Kx_.trace() / md;
    const double kappa_y = opt_.kcca_regularization * Ky_.trace() / md;
    whiten(Gx, kappa_x, llt_x_, FxT_);
    whiten(Gy, kappa_y, llt_y_, FyT_);

    // Canonical pairs: SVD M = FxᵀFy = W diag(ρ) Vᵀ, through the symmetric
    // eigenproblem of the smaller of MMᵀ and MᵀM.
    M_.resize(rx, ry);
    M_.noalias() = FxT_ * FyT_.transpose();
    const bool left = rx <= ry;
    const int rs = left ? rx : ry;
    S_.resize(rs, rs);
    if (left)
      S_.noalias() = M_ * M_.transpose();
    else
      S_.noalias() = M_.transpose() * M_;
    eig_s_.compute(S_);
    const int max_l = std::min({opt_.bases, rx, ry});
    int l = 0;
    while (l < max_l && eig_s_.eigenvalues()(rs - 1 - l) > 1e-12) ++l;  // ρ > 1e-6
    if (l == 0) return;
    rho_.resize(l);
    for (int j = 0; j < l; ++j) rho_(j) = std::sqrt(eig_s_.eigenvalues()(rs - l + j));
    W_.resize(rx, l);
    V_.resize(ry, l);
    if (left) {
      W_ = eig_s_.eigenvectors().rightCols(l);
      V_.noalias() = M_.transpose() * W_;
      V_.array().rowwise() /= rho_.transpose().array();
    } else {
      V_ = eig_s_.eigenvectors().rightCols(l);
      W_.noalias() = M_ * V_;
      W_.array().rowwise() /= rho_.transpose().array();
    }

    // X̂ = α (m × l): LᵀGᵀα = W, supported on the pivot points (Nyström),
    // α_piv = G_pivᵀ⁻¹ L⁻ᵀ W with G_piv = G(pivots, :) lower triangular.
    llt_x_.matrixU().solveInPlace(W_);
    Lpiv_.resize(rx, rx);
    for (int k = 0; k < rx; ++k) Lpiv_.row(k) = Gx.row(piv_x_(k));
    Lpiv_.template triangularView<Eigen::Lower>().transpose().solveInPlace(W_);
    alpha_.setZero(m, l);
    for (int k = 0; k < rx; ++k) alpha_.row(piv_x_(k)) = W_.row(k);
    // Reduced training inputs Z = K̃x α (what predict() computes at x_i) and
    // outputs Ȳ = K̃y β = Fy V.
    Z_.resize(m, l);
    Z_.noalias() = Kx_ * alpha_;
    Ybar_.resize(m, l);
    Ybar_.noalias() = FyT_.transpose() * V_;

    // Affine least squares: centre the reduced coordinates.
    subtract_row_mean(Z_, zmean_);
    subtract_row_mean(Ybar_, ybar_mean_);

    // Aᵀ = (ZᵀZ + λ_A I)⁻¹ ZᵀȲ   (eq. 3.4)
    Q_.resize(l, l);
    Q_.noalias() = Z_.transpose() * Z_;
    Q_.diagonal().array() += scaled_ridge(opt_.ridge, Q_.trace(), l);
    llt_.compute(Q_);
    R_.resize(l, l);
    R_.noalias() = Z_.transpose() * Ybar_;
    At_.resize(l, l);
    At_ = llt_.solve(R_);
    // B = Ycᵀ Ȳ (ȲᵀȲ + λ_B I)⁻¹   (eq. 3.5); B·A = Ycᵀ · Ȳ (ȲᵀȲ + λ_B I)⁻¹ Aᵀᵀ.
    Q_.noalias() = Ybar_.transpose() * Ybar_;
    Q_.diagonal().array() += scaled_ridge(opt_.ridge, Q_.trace(), l);
    llt_.compute(Q_);
    R_ = llt_.solve(At_.transpose());
    C_.resize(m, l);
    C_.noalias() = Ybar_ * R_;
    // Sized by the bound min(bases, m), not l, so a later fit with more kept
    // pairs does not allocate.
    ColMap T(t_.take(static_cast<std::size_t>(dy_) * std::min(opt_.bases, m_)), dy_, l);
    T.noalias() = Yc.transpose() * C_;
    y0.noalias() -= T * zmean_;
    l_ = l;
  }

  void predict(const double* x, double* y_out) const {
    VecMap y(y_out, dy_);
    const ConstVecMap y0(y0_.data(), dy_);
    if (l_ == 0) {
      y = y0;
      return;
    }
    const Eigen::Index m = m_;
    const Eigen::Map<const Eigen::RowVectorXd> xr(x, dx_);
    const ConstRowMap Xs(xs_.data(), m, dx_);
    MVec<MaxM> k(m);
    double k_sum = 0.0;
    if (opt_.kernel == KernelType::gaussian) {
      for (Eigen::Index i = 0; i < m; ++i) {
        k(i) = std::exp(-(xr - Xs.row(i)).squaredNorm() * inv_two_sigma2_);
        k_sum += k(i);
      }
    } else {
      const Eigen::Map<const Eigen::RowVectorXd> mu(mu_x_.data(), dx_);
      for (Eigen::Index i = 0; i < m; ++i) {
        k(i) = int_power((xr - mu).dot(Xs.row(i)) + opt_.poly_c, opt_.poly_degree);
        k_sum += k(i);
      }
    }
    // Centre consistently with the training kernel: k̃ = k − r − (mean(k) − t)·1.
    const double shift = k_sum / static_cast<double>(m) - grand_mean_;
    for (Eigen::Index i = 0; i < m; ++i) k(i) -= row_mean_(i) + shift;
    MVec<MaxM> z(l_);
    z.noalias() = alpha_.transpose() * k;
    const ConstColMap T(t_.data(), dy_, l_);
    y = y0;
    y.noalias() += T * z;
    finite_or_mean(y_out, mu_y_.data(), dy_);
  }

 private:
  // Pivoted-Cholesky stopping threshold on the residual diagonal: 1e-9 of
  // the centred kernel's largest diagonal entry, and at least 1e-12 of the
  // raw kernel's (so rounding noise of a constant kernel is rank 0).
  static double kernel_tolerance(const SqMat<MaxM>& centred, double raw_diag_max) {
    return std::max(1e-9 * centred.diagonal().maxCoeff(), 1e-12 * raw_diag_max);
  }

  // FT = L⁻¹Gᵀ (r × m) with GᵀG + κI = LLᵀ (κ floored so L exists with κ = 0).
  template <typename GBlock>
  static void whiten(const GBlock& G, double kappa, Eigen::LLT<SqMat<MaxM>>& llt, SqMat<MaxM>& FT) {
    const Eigen::Index r = G.cols();
    SqMat<MaxM> C(r, r);
    C.noalias() = G.transpose() * G;
    C.diagonal().array() += std::max(kappa, 1e-12 * C.trace() / static_cast<double>(r));
    llt.compute(C);
    FT = G.transpose();
    llt.matrixL().solveInPlace(FT);
  }

  // Raw input kernel into Kx_; stores what predict needs (xs_, σ or μ).
  // Returns the largest diagonal entry (the kernel's scale).
  double input_kernel(const ConstRowMap& X) {
    const Eigen::Index m = X.rows();
    RowMap Xs(xs_.take(static_cast<std::size_t>(m) * dx_), m, dx_);
    if (opt_.kernel == KernelType::gaussian) {
      Xs = X;
      inv_two_sigma2_ = gaussian_kernel(X, Kx_);
      return 1.0;
    }
    VecMap mu(mu_x_.take(static_cast<std::size_t>(dx_)), dx_);
    centre_rows(X, Xs, mu);
    return polynomial_kernel(Xs, Kx_);
  }

  double output_kernel(const ConstRowMap& Y, const RowMap& Yc) {
    if (opt_.kernel == KernelType::gaussian) {
      gaussian_kernel(Y, Ky_);
      return 1.0;
    }
    RowMap Ys(ys_.take(static_cast<std::size_t>(Yc.size())), Yc.rows(), Yc.cols());
    Ys = Yc;
    return polynomial_kernel(Ys, Ky_);
  }

  // K = exp(−‖p_i − p_j‖²/2σ²) over the rows p_i of P (m×d), σ = sigma_scale·s
  // with s² the rows' mean squared distance to their mean (D_ holds the
  // squared distances). Returns 1/(2σ²), 0 when the rows coincide (K = 1).
  double gaussian_kernel(const ConstRowMap& P, SqMat<MaxM>& K) {
    pairwise_squared_distances(P, D_);
    const double s2 = mean_squared_spread(D_) * opt_.sigma_scale * opt_.sigma_scale;
    const double a = reciprocal_or_zero(2.0 * s2);
    K = (-a * D_.array()).exp().matrix();
    return a;
  }

  // K = (Pc Pcᵀ/s² + c)^p for centred rows Pc (m×d), s² = mean squared norm
  // of the rows; afterwards the rows of Pc are scaled to Pc/s² so that
  // k(x, x_i) = ((x − μ)·Pc_i + c)^p. Returns max diag(K).
  double polynomial_kernel(RowMap& Pc, SqMat<MaxM>& K) {
    const Eigen::Index m = Pc.rows();
    const double scale = reciprocal_or_zero(Pc.squaredNorm() / static_cast<double>(m));
    Pc *= std::sqrt(scale);
    K.resize(m, m);
    K.noalias() = Pc * Pc.transpose();
    Pc *= std::sqrt(scale);
    K = K.unaryExpr([this](double g) { return int_power(g + opt_.poly_c, opt_.poly_degree); });
    return std::max(K.diagonal().maxCoeff(), 1e-300);
  }

  using Mat = SqMat<MaxM>;
  using Vec = MVec<MaxM>;

  int l_ = 0;

  // State read by predict().
  double inv_two_sigma2_ = 0.0;  // Gaussian input kernel: 1/(2σ²), 0 if degenerate
  Buffer xs_;                    // m×dx: training inputs (Gaussian) or (x_i − μ)/s² (polynomial)
  Buffer mu_x_;                  // dx: training-input mean (polynomial)
  Vec row_mean_;                 // m: row means of the raw input kernel
  double grand_mean_ = 0.0;      // its grand mean
  Mat alpha_;                    // m×l: X̂
  Buffer t_;                     // dy×l: B·A
  Buffer y0_;                    // dy: offset, ȳ_y − B·A·z̄
  Buffer mu_y_;                  // dy: training-output mean (the fallback)

  // Fit workspaces.
  Buffer yc_, ys_;
  Mat D_, Kx_, Ky_, Gx_, Gy_, FxT_, FyT_, M_, S_, W_, V_, Lpiv_, Z_, Ybar_, Q_, R_, At_, C_;
  Vec row_mean_y_, resid_, rho_, zmean_, ybar_mean_;
  IndexVec<MaxM> piv_x_, piv_y_;
  Eigen::SelfAdjointEigenSolver<Mat> eig_s_;
  Eigen::LLT<Mat> llt_, llt_x_, llt_y_;
};

}  // namespace

std::unique_ptr<LocalModel> make_kcca_model(const LocalModelOptions& options) {
  return std::make_unique<DispatchModel<KccaCore>>(options);
}

}  // namespace troupe::perf::detail
