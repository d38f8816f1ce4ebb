#include "perf/global_linear.h"

#include <Eigen/Dense>

namespace troupe::perf {

void GlobalLinearModel::fit(const MotionDatabase& db, double ridge) {
  dx_ = db.space.input_dim();
  dy_ = db.output_dim();
  const std::int64_t N = db.frames;
  Eigen::VectorXd mx = Eigen::VectorXd::Zero(dx_), my = Eigen::VectorXd::Zero(dy_);
  for (std::int64_t i = 0; i < N; ++i) {
    mx += Eigen::Map<const Eigen::VectorXf>(db.input(i), dx_).cast<double>();
    my += Eigen::Map<const Eigen::VectorXf>(db.output(i), dy_).cast<double>();
  }
  mx /= static_cast<double>(N);
  my /= static_cast<double>(N);
  Eigen::MatrixXd xtx = Eigen::MatrixXd::Zero(dx_, dx_), xty = Eigen::MatrixXd::Zero(dx_, dy_);
  for (std::int64_t i = 0; i < N; ++i) {
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXf>(db.input(i), dx_).cast<double>() - mx;
    const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXf>(db.output(i), dy_).cast<double>() - my;
    xtx.selfadjointView<Eigen::Lower>().rankUpdate(x);
    xty.noalias() += x * y.transpose();
  }
  xtx = xtx.selfadjointView<Eigen::Lower>();
  const double lambda = ridge * xtx.trace() / dx_ + 1e-12;
  xtx.diagonal().array() += lambda;
  const Eigen::MatrixXd w = xtx.ldlt().solve(xty).transpose();  // dy × dx
  w_.assign(w.data(), w.data() + w.size());                     // column-major dy × dx
  x_mean_.assign(mx.data(), mx.data() + dx_);
  y_mean_.assign(my.data(), my.data() + dy_);
}

void GlobalLinearModel::predict(const double* x, double* y_out) const {
  // Plain loops: no Eigen temporaries, so no allocation per frame.
  for (int r = 0; r < dy_; ++r) y_out[r] = y_mean_[static_cast<std::size_t>(r)];
  for (int c = 0; c < dx_; ++c) {
    const double d = x[c] - x_mean_[static_cast<std::size_t>(c)];
    const double* col = w_.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(dy_);
    for (int r = 0; r < dy_; ++r) y_out[r] += col[r] * d;
  }
}

}  // namespace troupe::perf
