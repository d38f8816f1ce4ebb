// local_pca: the kcca model's two-step regression made linear (docs/perf.md,
// baselines): PCA of the centred training inputs and of the centred training
// outputs, A: x̄ → ȳ and B: ȳ → y by least squares.
//
// Shapes: m pairs, x ∈ R^dx, y ∈ R^dy; lx = min(bases, rank of the inputs),
// ly = min(bases, rank of the outputs).
//
// PCA through the m×m Gram matrix G = XcXcᵀ = V D Vᵀ (m ≤ dx here, and m is
// the fixed-capacity dimension): principal axes U = Xcᵀ V D^{-1/2}
// (orthonormal), reduced input x̄ = Uᵀ(x − x̄_train) (lx), training scores
// X̄ = V D^{1/2}; likewise Ȳ for the outputs (ly). Eigenvalues below
// 1e-12·max or 1e-24·Σ‖x_i‖² (rounding noise of constant data) count as 0.
// A (ly×lx) = ȲᵀX̄(X̄ᵀX̄ + λ_A I)⁻¹ and B (dy×ly) = YcᵀȲ(ȲᵀȲ + λ_B I)⁻¹ with
// X̄ᵀX̄ = D diagonal, λ = ridge × trace/l (the mean kept eigenvalue).
// Predict y = ȳ_train + B·A·Uᵀ(x − x̄_train), with B·A folded at fit time.
// With bases ≥ rank of the data, an exactly linear map is reproduced up to
// the ridge shrinkage.
#include <cmath>
#include <string_view>

#include "perf/model_math.h"

namespace troupe::perf::detail {

namespace {

template <int MaxM>
class LocalPcaCore : private CoreBase {
 public:
  static constexpr std::string_view kName = "local_pca";

  using CoreBase::CoreBase;

  void fit(const TrainingSet& set) {
    const auto [X, Y] = begin_fit(set);
    const Eigen::Index m = m_;
    const auto [Xc, mu_x] = centre_rows(X, xc_, mu_x_);
    const auto Yc = centre_rows(Y, yc_, mu_y_).rows;
    lx_ = 0;
    if (m < 2) return;

    G_.resize(m, m);
    G_.noalias() = Xc * Xc.transpose();
    eig_x_.compute(G_);
    const int lx = std::min(opt_.bases, numerical_rank(eig_x_.eigenvalues(), 1e-12, 1e-24 * X.squaredNorm() + 1e-300));
    G_.noalias() = Yc * Yc.transpose();
    eig_y_.compute(G_);
    const int ly = std::min(opt_.bases, numerical_rank(eig_y_.eigenvalues(), 1e-12, 1e-24 * Y.squaredNorm() + 1e-300));
    if (lx == 0 || ly == 0) return;

    const auto Vx = eig_x_.eigenvectors().rightCols(lx);  // m×lx
    const auto dxv = eig_x_.eigenvalues().tail(lx);
    const auto Vy = eig_y_.eigenvectors().rightCols(ly);  // m×ly
    const auto dyv = eig_y_.eigenvalues().tail(ly);

    // Input axes as rows: P = D^{-1/2} Vᵀ Xc (lx × dx); pm = P·x̄_train.
    // Buffers sized by the bound min(bases, m), not lx, so later fits do not allocate.
    const std::size_t l_bound = static_cast<std::size_t>(std::min(opt_.bases, m_));
    ColMap P(p_.take(l_bound * dx_), lx, dx_);
    P.noalias() = Vx.transpose() * Xc;
    P.array().colwise() /= dxv.array().sqrt();
    pm_.resize(lx);
    pm_.noalias() = P * mu_x;

    // Scores: X̄ = Vx D^{1/2} (m×lx), Ȳ = Vy D^{1/2} (m×ly).
    Xbar_ = Vx;
    Xbar_.array().rowwise() *= dxv.transpose().array().sqrt();
    Ybar_ = Vy;
    Ybar_.array().rowwise() *= dyv.transpose().array().sqrt();
    const double lambda_a = scaled_ridge(opt_.ridge, dxv.sum(), lx);
    const double lambda_b = scaled_ridge(opt_.ridge, dyv.sum(), ly);

    // A = Ȳᵀ X̄ diag(1/(d_x + λ_A))   (eq. 3.4; X̄ᵀX̄ = D_x)
    A_.resize(ly, lx);
    A_.noalias() = Ybar_.transpose() * Xbar_;
    A_.array().rowwise() /= (dxv.array() + lambda_a).transpose();
    // B·A = Ycᵀ · Ȳ diag(1/(d_y + λ_B)) · A   (eq. 3.5; ȲᵀȲ = D_y)
    Ybar_.array().rowwise() /= (dyv.array() + lambda_b).transpose();
    C_.resize(m, lx);
    C_.noalias() = Ybar_ * A_;
    ColMap T(t_.take(l_bound * dy_), dy_, lx);
    T.noalias() = Yc.transpose() * C_;
    lx_ = lx;
  }

  void predict(const double* x, double* y_out) const {
    VecMap y(y_out, dy_);
    const ConstVecMap mu_y(mu_y_.data(), dy_);
    y = mu_y;
    if (lx_ == 0) return;
    const ConstVecMap xv(x, dx_);
    const ConstColMap P(p_.data(), lx_, dx_);
    MVec<MaxM> z(lx_);
    z.noalias() = P * xv;
    z -= pm_;
    const ConstColMap T(t_.data(), dy_, lx_);
    y.noalias() += T * z;
    finite_or_mean(y_out, mu_y_.data(), dy_);
  }

 private:
  using Mat = SqMat<MaxM>;
  using Vec = MVec<MaxM>;

  int lx_ = 0;

  // State read by predict().
  Buffer mu_x_;  // dx
  Buffer mu_y_;  // dy
  Buffer p_;     // lx×dx: principal input axes (rows)
  Vec pm_;       // lx: P·x̄_train
  Buffer t_;     // dy×lx: B·A

  // Fit workspaces.
  Buffer xc_, yc_;
  Mat G_, Xbar_, Ybar_, A_, C_;
  Eigen::SelfAdjointEigenSolver<Mat> eig_x_, eig_y_;
};

}  // namespace

std::unique_ptr<LocalModel> make_local_pca_model(const LocalModelOptions& options) {
  return std::make_unique<DispatchModel<LocalPcaCore>>(options);
}

}  // namespace troupe::perf::detail
