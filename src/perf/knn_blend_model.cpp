// knn_blend: inverse-squared-distance blend of the training outputs (the
// k-NN weighted blending baseline of docs/perf.md):
//
//   y(x) = Σ w_i y_i / Σ w_i,   w_i = 1/(‖x − x_i‖² + ε),   ε = 1e-9·s²
//
// with s² = (1/m)Σ‖x_i − x̄‖² the spread of the training inputs (so ε scales
// with the data and only guards the division). At a training input
// (‖x − x_i‖² = 0 exactly) the result is y_i itself — the mean of the y_i of
// all training inputs equal to x — rather than a blend dominated by 1/ε.
// The weights are evaluated as (d_min + ε)/(d_i + ε) ∈ (0, 1], which is the
// same normalised blend but cannot overflow. The result is a convex
// combination of the training outputs (quaternions are renormalised by the
// pipeline).
#include <cmath>
#include <limits>
#include <string_view>

#include "perf/model_math.h"

namespace troupe::perf::detail {

namespace {

template <int MaxM>
class KnnBlendCore : private CoreBase {
 public:
  static constexpr std::string_view kName = "knn_blend";

  using CoreBase::CoreBase;

  void fit(const TrainingSet& set) {
    const auto [X, Y] = begin_fit(set);
    RowMap Ys(ys_.take(static_cast<std::size_t>(m_) * dy_), m_, dy_);
    Ys = Y;
    // Spread of the inputs via a centred copy in xs_, then the inputs themselves.
    RowMap Xs = centre_rows(X, xs_, mu_x_).rows;
    epsilon_ = 1e-9 * Xs.squaredNorm() / static_cast<double>(m_);
    Xs = X;
    VecMap mu_y(mu_y_.take(static_cast<std::size_t>(dy_)), dy_);
    mu_y.noalias() = Y.colwise().mean().transpose();
  }

  void predict(const double* x, double* y_out) const {
    const Eigen::Index m = m_;
    VecMap y(y_out, dy_);
    const ConstRowMap Xs(xs_.data(), m, dx_);
    const ConstRowMap Ys(ys_.data(), m, dy_);
    const Eigen::Map<const Eigen::RowVectorXd> xr(x, dx_);
    MVec<MaxM> w(m);
    double d_min = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < m; ++i) {
      w(i) = (xr - Xs.row(i)).squaredNorm();
      d_min = std::min(d_min, w(i));
    }
    if (!std::isfinite(d_min)) {  // NaN or infinite query
      y = ConstVecMap(mu_y_.data(), dy_);
      return;
    }
    if (d_min == 0.0) {
      for (Eigen::Index i = 0; i < m; ++i) w(i) = w(i) == 0.0 ? 1.0 : 0.0;
    } else {
      for (Eigen::Index i = 0; i < m; ++i) w(i) = (d_min + epsilon_) / (w(i) + epsilon_);
    }
    w /= w.sum();
    y.noalias() = Ys.transpose() * w;
    finite_or_mean(y_out, mu_y_.data(), dy_);
  }

 private:
  double epsilon_ = 0.0;
  Buffer xs_;    // m×dx: training inputs
  Buffer ys_;    // m×dy: training outputs
  Buffer mu_x_;  // dx: scratch (input mean)
  Buffer mu_y_;  // dy: training-output mean (the fallback)
};

}  // namespace

std::unique_ptr<LocalModel> make_knn_blend_model(const LocalModelOptions& options) {
  return std::make_unique<DispatchModel<KnnBlendCore>>(options);
}

}  // namespace troupe::perf::detail
