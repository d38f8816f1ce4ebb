// local_linear: ridge regression y = W·x + b on the m training pairs (the
// online local linear models of Chai & Hodgins 2005 / Liu et al.; a docs/perf.md
// baseline).
//
//   W = argmin Σ‖W(x_i − x̄) − (y_i − ȳ)‖² + λ‖W‖²_F,  b = ȳ − W·x̄
//   λ = ridge × trace(XcᵀXc)/dx
// i.e. ridge relative to the mean per-dimension scatter of the training
// inputs, so the fit does not change when the inputs are rescaled (λ is
// floored at 1e-12 × that scale so the Cholesky factorisation stays defined
// with ridge = 0). Solved in the dual (kernel) form, which has the m×m normal
// matrix since m ≤ dx here:
//   W(x − x̄) = Ycᵀ (XcXcᵀ + λI)⁻¹ Xc(x − x̄)
// fit: one m×m Cholesky and D = (G + λI)⁻¹Yc (m×dy); predict: g = Xc·x − Xc·x̄
// (m), y = ȳ + Dᵀg. Constant inputs (zero scatter) predict ȳ.
#include <cmath>
#include <string_view>

#include "perf/model_math.h"

namespace troupe::perf::detail {

namespace {

template <int MaxM>
class LocalLinearCore : private CoreBase {
 public:
  static constexpr std::string_view kName = "local_linear";

  using CoreBase::CoreBase;

  void fit(const TrainingSet& set) {
    const auto [X, Y] = begin_fit(set);
    const Eigen::Index m = m_;
    const auto [Xc, mu_x] = centre_rows(X, xc_, mu_x_);
    const auto Yc = centre_rows(Y, yc_, mu_y_).rows;
    active_ = false;

    G_.resize(m, m);
    G_.noalias() = Xc * Xc.transpose();
    const double scatter = G_.trace() / static_cast<double>(dx_);
    if (!(scatter > 0.0)) return;  // constant inputs: predict ȳ
    G_.diagonal().array() += std::max(opt_.ridge, 1e-12) * scatter;
    llt_.compute(G_);
    if (llt_.info() != Eigen::Success) return;
    ColMap D(d_.take(static_cast<std::size_t>(m) * dy_), m, dy_);
    D = Yc;
    llt_.solveInPlace(D);
    gm_.resize(m);
    gm_.noalias() = Xc * mu_x;
    active_ = true;
  }

  void predict(const double* x, double* y_out) const {
    VecMap y(y_out, dy_);
    y = ConstVecMap(mu_y_.data(), dy_);
    if (!active_) return;
    const Eigen::Index m = m_;
    const ConstRowMap Xc(xc_.data(), m, dx_);
    MVec<MaxM> g(m);
    g.noalias() = Xc * ConstVecMap(x, dx_);
    g -= gm_;
    const ConstColMap D(d_.data(), m, dy_);
    y.noalias() += D.transpose() * g;
    finite_or_mean(y_out, mu_y_.data(), dy_);
  }

 private:
  using Mat = SqMat<MaxM>;
  using Vec = MVec<MaxM>;

  bool active_ = false;

  // State read by predict().
  Buffer xc_;    // m×dx: centred training inputs
  Buffer mu_x_;  // dx
  Buffer mu_y_;  // dy
  Buffer d_;     // m×dy: (G + λI)⁻¹ Yc
  Vec gm_;       // m: Xc·x̄

  // Fit workspaces.
  Buffer yc_;
  Mat G_;
  Eigen::LLT<Mat> llt_;
};

}  // namespace

std::unique_ptr<LocalModel> make_local_linear_model(const LocalModelOptions& options) {
  return std::make_unique<DispatchModel<LocalLinearCore>>(options);
}

}  // namespace troupe::perf::detail
