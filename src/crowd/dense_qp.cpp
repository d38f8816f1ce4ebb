#include "crowd/dense_qp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/error.h"

namespace troupe::crowd {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

// The working set of the dual method: active constraints (equality k is
// stored as −(k+1), inequality k as k), their normals mapped by L⁻¹ (#n by
// #q) and their multipliers (#q).
struct WorkingSet {
  std::vector<int> ids;
  MatrixXd w;
  VectorXd u;
  int q = 0;

  void add(int id, const VectorXd& wp, double up) {
    if (w.cols() <= q) w.conservativeResize(w.rows(), std::max<Eigen::Index>(8, 2 * w.cols()));
    w.col(q) = wp;
    if (u.size() <= q) u.conservativeResize(std::max<Eigen::Index>(8, 2 * u.size()));
    u[q] = up;
    ids.push_back(id);
    ++q;
  }
  void drop(int k) {
    for (int j = k; j + 1 < q; ++j) w.col(j) = w.col(j + 1), u[j] = u[j + 1];
    ids.erase(ids.begin() + k);
    --q;
  }
};

// Step directions for adding a constraint with mapped normal wp = L⁻¹n_p:
// primal z = L⁻ᵀ(I − QQᵀ)wp, dual r = R⁻¹Qᵀwp (B = QR the working
// set's mapped normals), and zᵀn_p = ‖(I − QQᵀ)wp‖².
struct Direction {
  VectorXd z, r;
  double zn = 0;
  bool zero = false;  // n_p lies in the span of the working set's normals
};

Direction direction(const MatrixXd& L, const WorkingSet& ws, const VectorXd& wp) {
  Direction d;
  VectorXd v = wp;
  if (ws.q > 0) {
    const Eigen::HouseholderQR<MatrixXd> qr(ws.w.leftCols(ws.q));
    const MatrixXd Q = qr.householderQ() * MatrixXd::Identity(wp.size(), ws.q);
    const VectorXd proj = Q.transpose() * wp;
    d.r = qr.matrixQR().topLeftCorner(ws.q, ws.q).triangularView<Eigen::Upper>().solve(proj);
    v.noalias() -= Q * proj;
  }
  d.zn = v.squaredNorm();
  d.zero = std::sqrt(d.zn) <= 1e-10 * std::max(1.0, wp.norm());
  d.z = L.transpose().triangularView<Eigen::Upper>().solve(v);
  return d;
}

}  // namespace

double* QPConstraints::add_eq(double rhs) {
  eq_rhs.push_back(rhs);
  eq.resize(eq.size() + static_cast<std::size_t>(n), 0.0);
  return eq.data() + eq.size() - n;
}

double* QPConstraints::add_ge(double rhs) {
  ge_rhs.push_back(rhs);
  ge.resize(ge.size() + static_cast<std::size_t>(n), 0.0);
  return ge.data() + ge.size() - n;
}

struct DenseQP::Impl {
  int n = 0;
  MatrixXd G;
  MatrixXd L;  // G = L Lᵀ, lower triangular
  Eigen::LLT<MatrixXd> llt;
};

DenseQP::DenseQP() : impl_(std::make_unique<Impl>()) {}
DenseQP::~DenseQP() = default;
DenseQP::DenseQP(DenseQP&&) noexcept = default;
DenseQP& DenseQP::operator=(DenseQP&&) noexcept = default;

int DenseQP::size() const { return impl_->n; }

void DenseQP::factorize(int n, const std::vector<double>& G) {
  if (n < 1) throw base::Error("dense QP: no unknowns");
  if (G.size() != static_cast<std::size_t>(n) * n)
    throw base::Error("dense QP: G has " + std::to_string(G.size()) + " entries, expected " +
                      std::to_string(static_cast<long long>(n) * n));
  if (!all_finite(G)) throw base::Error("dense QP: G has a non-finite entry");
  Impl fresh;
  fresh.n = n;
  fresh.G = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(G.data(), n, n);
  fresh.G = 0.5 * (fresh.G + fresh.G.transpose()).eval();
  fresh.llt.compute(fresh.G);
  if (fresh.llt.info() != Eigen::Success) throw base::Error("dense QP: G is not positive definite");
  fresh.L = fresh.llt.matrixL();
  if (!(fresh.L.diagonal().array() > 0).all()) throw base::Error("dense QP: G is not positive definite");
  *impl_ = std::move(fresh);
}

QPResult DenseQP::solve(const std::vector<double>& g, const QPConstraints& c, const QPOptions& o) const {
  const Impl& d = *impl_;
  const int n = d.n;
  if (n < 1) throw base::Error("dense QP: solve() before factorize()");
  if (g.size() != static_cast<std::size_t>(n))
    throw base::Error("dense QP: g has " + std::to_string(g.size()) + " entries, expected " + std::to_string(n));
  if ((c.eq_count() > 0 || c.ge_count() > 0) && c.n != n)
    throw base::Error("dense QP: the constraints have " + std::to_string(c.n) + " columns, expected " +
                      std::to_string(n));
  if (c.eq.size() != c.eq_rhs.size() * static_cast<std::size_t>(n) && c.eq_count() > 0)
    throw base::Error("dense QP: equality rows and right-hand sides disagree in size");
  if (c.ge.size() != c.ge_rhs.size() * static_cast<std::size_t>(n) && c.ge_count() > 0)
    throw base::Error("dense QP: inequality rows and right-hand sides disagree in size");
  if (!all_finite(g) || !all_finite(c.eq) || !all_finite(c.eq_rhs) || !all_finite(c.ge) || !all_finite(c.ge_rhs))
    throw base::Error("dense QP: non-finite data");
  const int max_iter = o.max_iterations > 0 ? o.max_iterations : 20 * (n + c.eq_count() + c.ge_count()) + 100;

  const Eigen::Map<const VectorXd> gv(g.data(), n);
  VectorXd x = d.llt.solve(-gv);
  WorkingSet ws;
  ws.w.resize(n, 0);
  QPResult res;
  const auto mapped = [&](const double* row) {
    return VectorXd(d.L.triangularView<Eigen::Lower>().solve(Eigen::Map<const VectorXd>(row, n)));
  };
  const auto dot_row = [&](const double* row) { return Eigen::Map<const VectorXd>(row, n).dot(x); };

  // Equalities: full steps, no inequality is active yet.
  for (int k = 0; k < c.eq_count(); ++k) {
    const double* row = c.eq_row(k);
    const VectorXd wp = mapped(row);
    const Direction dir = direction(d.L, ws, wp);
    const double s = dot_row(row) - c.eq_rhs[k];
    if (dir.zero) {
      if (std::abs(s) <= 1e-8 * (1 + std::abs(c.eq_rhs[k]))) continue;  // dependent and consistent
      throw base::Error("dense QP: equality " + std::to_string(k) + " contradicts the equalities before it");
    }
    const double t = -s / dir.zn;
    x.noalias() += t * dir.z;
    if (ws.q > 0) ws.u.head(ws.q).noalias() -= t * dir.r;
    ws.add(-(k + 1), wp, t);
    ++res.iterations;
  }

  // Inequalities: add the most violated one until none is.
  std::vector<char> in_set(static_cast<std::size_t>(c.ge_count()), 0);
  for (;;) {
    int p = -1;
    double worst = 0;
    for (int k = 0; k < c.ge_count(); ++k) {
      if (in_set[k]) continue;
      const double s = dot_row(c.ge_row(k)) - c.ge_rhs[k];
      if (s < -o.tolerance * (1 + std::abs(c.ge_rhs[k])) && s < worst) worst = s, p = k;
    }
    if (p < 0) break;
    const double* row = c.ge_row(p);
    const VectorXd wp = mapped(row);
    double up = 0;
    for (;;) {
      if (++res.iterations > max_iter)
        throw base::Error("dense QP: no solution after " + std::to_string(max_iter) + " active-set changes");
      const Direction dir = direction(d.L, ws, wp);
      // Partial step: the largest dual step keeping the active
      // inequalities' multipliers non-negative.
      double t1 = kInf;
      int drop = -1;
      for (int j = 0; j < ws.q; ++j)
        if (ws.ids[j] >= 0 && dir.r[j] > 1e-14 && ws.u[j] / dir.r[j] < t1) t1 = ws.u[j] / dir.r[j], drop = j;
      const double s = dot_row(row) - c.ge_rhs[p];
      const double t2 = dir.zero ? kInf : -s / dir.zn;
      if (t1 == kInf && t2 == kInf)
        throw base::Error("dense QP: the constraints are infeasible (inequality " + std::to_string(p) +
                          " cannot be met together with the active ones)");
      const double t = std::min(t1, t2);
      if (t2 < kInf) x.noalias() += t * dir.z;
      if (ws.q > 0) ws.u.head(ws.q).noalias() -= t * dir.r;
      up += t;
      if (t2 <= t1) {
        ws.add(p, wp, up);
        in_set[p] = 1;
        break;
      }
      in_set[ws.ids[drop]] = 0;
      ws.drop(drop);
    }
  }

  res.x.assign(x.data(), x.data() + n);
  for (int j = 0; j < ws.q; ++j)
    if (ws.ids[j] >= 0) res.active.push_back(ws.ids[j]);
  std::sort(res.active.begin(), res.active.end());
  res.objective = 0.5 * x.dot(d.G * x) + gv.dot(x);
  return res;
}

}  // namespace troupe::crowd
