#include "crowd/snapback.h"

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

}  // namespace

const char* snapback_algorithm_name(SnapbackAlgorithm a) { return a == SnapbackAlgorithm::sdp ? "sdp" : "admm"; }

SnapbackAlgorithm parse_snapback_algorithm(const std::string& name) {
  if (name == "admm") return SnapbackAlgorithm::admm;
  if (name == "sdp") return SnapbackAlgorithm::sdp;
  throw base::Error("unknown snapback algorithm '" + name +
                    "' (expected admm: ADMM on the QCQP, or sdp: the thesis's SDP relaxation solved by CSDP)");
}

void check_snapback_problem(const SnapbackProblem& p, const std::vector<double>& x0, const std::string& who) {
  const int n = p.n;
  const std::size_t un = n > 0 ? static_cast<std::size_t>(n) : 0;
  if (n <= 0 || n % 2 || p.S0.size() != un * un || p.s0.size() != un || x0.size() != un ||
      p.lo.size() != p.edges.size() || p.hi.size() != p.edges.size())
    throw base::Error(who + ": inconsistent problem sizes");
  for (std::size_t e = 0; e < p.edges.size(); ++e) {
    const auto [i, j] = p.edges[e];
    if (i < 0 || j < 0 || 2 * i >= n || 2 * j >= n || i == j)
      throw base::Error(who + ": edge " + std::to_string(e) + " names a vertex that does not exist");
    if (!(std::isfinite(p.lo[e]) && std::isfinite(p.hi[e]) && p.lo[e] > 0 && p.lo[e] <= p.hi[e]))
      throw base::Error(who + ": edge " + std::to_string(e) + " has invalid bounds");
  }
  double largest = 0;
  for (double v : p.S0) {
    if (!std::isfinite(v)) throw base::Error(who + ": the objective is not finite");
    largest = std::max(largest, std::abs(v));
  }
  for (double v : p.s0)
    if (!std::isfinite(v)) throw base::Error(who + ": the objective is not finite");
  if (!std::isfinite(p.c0)) throw base::Error(who + ": the objective is not finite");
  for (std::size_t i = 0; i < un; ++i)
    for (std::size_t j = i + 1; j < un; ++j)
      if (std::abs(p.S0[i * un + j] - p.S0[j * un + i]) > 1e-10 * largest)
        throw base::Error(who + ": the objective's matrix S0 is not symmetric (entries " + std::to_string(i) + ", " +
                          std::to_string(j) + ")");
  for (double v : x0)
    if (!std::isfinite(v)) throw base::Error(who + ": the start point is not finite");
}

double meet_length_bounds(const SnapbackProblem& p, std::vector<double>& x, double tolerance, int max_passes) {
  if (x.size() != static_cast<std::size_t>(std::max(0, p.n)))
    throw base::Error("snapback: the point has " + std::to_string(x.size()) + " entries, the problem " +
                      std::to_string(p.n));
  for (int pass = 0; pass < max_passes && p.max_violation(x) > tolerance; ++pass)
    for (std::size_t e = 0; e < p.edges.size(); ++e) {
      const auto [i, j] = p.edges[e];
      const double ex = x[2 * j] - x[2 * i], ey = x[2 * j + 1] - x[2 * i + 1];
      const double len = std::hypot(ex, ey);
      const double target =
          std::clamp(len, std::sqrt(p.lo[e]) * (1 + 0.5 * tolerance), std::sqrt(p.hi[e]) * (1 - 0.5 * tolerance));
      if (len == target) continue;
      if (len < 1e-300) {  // coincident ends have no direction: part them along x
        x[2 * j] += 0.5 * target, x[2 * i] -= 0.5 * target;
        continue;
      }
      const double f = 0.5 * (target - len) / len;
      x[2 * j] += f * ex, x[2 * j + 1] += f * ey, x[2 * i] -= f * ex, x[2 * i + 1] -= f * ey;
    }
  return std::max(0.0, p.max_violation(x));
}

double SnapbackProblem::objective(const std::vector<double>& x) const {
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> S(S0.data(), n, n);
  const Eigen::Map<const VectorXd> v(x.data(), n), s(s0.data(), n);
  return v.dot(S * v) + s.dot(v) + c0;
}

double SnapbackProblem::max_violation(const std::vector<double>& x) const {
  double worst = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [i, j] = edges[e];
    const double len = std::hypot(x[2 * j] - x[2 * i], x[2 * j + 1] - x[2 * i + 1]);
    const double a = std::sqrt(lo[e]), b = std::sqrt(hi[e]);
    worst = std::max({worst, (a - len) / a, (len - b) / b});
  }
  return worst;
}

SnapbackSolution solve_snapback(const SnapbackProblem& p, const std::vector<double>& x0,
                                const SnapbackSolveOptions& o) {
  check_snapback_problem(p, x0, "snapback");
  const int n = p.n;

  // ADMM on the edge vectors z_e = D_e x with the non-convex sets
  // {a_e ≤ ‖z‖ ≤ b_e}: x-step (2S + ρDᵀD) x = −s0 + ρDᵀ(z − u) (one
  // back-substitution; refactorized only when ρ changes), z-step a radial
  // clamp, over-relaxation 1.6 and ρ balanced against the residuals
  // (Boyd et al. 2011, §3.4.1).
  const std::size_t E = p.edges.size();
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> S(p.S0.data(), n, n);
  const Eigen::Map<const VectorXd> s0(p.s0.data(), n);
  MatrixXd DtD = MatrixXd::Zero(n, n);
  for (const auto& [i, j] : p.edges)
    for (int q = 0; q < 2; ++q) {
      DtD(2 * i + q, 2 * i + q) += 1, DtD(2 * j + q, 2 * j + q) += 1;
      DtD(2 * i + q, 2 * j + q) -= 1, DtD(2 * j + q, 2 * i + q) -= 1;
    }
  std::vector<double> a(E), b(E);
  double scale = 0;
  for (std::size_t e = 0; e < E; ++e)
    a[e] = std::sqrt(p.lo[e]), b[e] = std::sqrt(p.hi[e]), scale = std::max(scale, b[e]);
  const auto clamp_len = [&](std::size_t e, double& zx, double& zy, double fx, double fy) {
    double len = std::hypot(zx, zy);
    if (len < 1e-300) {
      const double fl = std::hypot(fx, fy);
      zx = fl > 0 ? fx / fl : 1.0, zy = fl > 0 ? fy / fl : 0.0, len = 1.0;
    }
    const double target = std::clamp(len, a[e], b[e]);
    zx *= target / len, zy *= target / len;
  };

  VectorXd x = Eigen::Map<const VectorXd>(x0.data(), n);
  std::vector<double> z(2 * E), u(2 * E, 0.0), dx(2 * E);
  const auto edge_vecs = [&](const VectorXd& v) {
    for (std::size_t e = 0; e < E; ++e) {
      const auto [i, j] = p.edges[e];
      dx[2 * e] = v[2 * j] - v[2 * i], dx[2 * e + 1] = v[2 * j + 1] - v[2 * i + 1];
    }
  };
  edge_vecs(x);
  for (std::size_t e = 0; e < E; ++e) {
    z[2 * e] = dx[2 * e], z[2 * e + 1] = dx[2 * e + 1];
    clamp_len(e, z[2 * e], z[2 * e + 1], dx[2 * e], dx[2 * e + 1]);
  }
  double rho = std::max(1e-9, 2.0 * S.trace() / std::max(1.0, DtD.trace()));
  Eigen::LLT<MatrixXd> llt(2 * S + rho * DtD);
  const double alpha = 1.6;
  std::vector<double> xv(static_cast<std::size_t>(n)), best;
  double best_f = std::numeric_limits<double>::infinity();
  if (p.max_violation(x0) <= o.tolerance) best = x0, best_f = p.objective(x0);  // a feasible start counts
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    VectorXd r = -s0;
    for (std::size_t e = 0; e < E; ++e) {
      const auto [i, j] = p.edges[e];
      const double wx = rho * (z[2 * e] - u[2 * e]), wy = rho * (z[2 * e + 1] - u[2 * e + 1]);
      r[2 * j] += wx, r[2 * j + 1] += wy, r[2 * i] -= wx, r[2 * i + 1] -= wy;
    }
    x = llt.solve(r);
    edge_vecs(x);
    double primal = 0, dual = 0;
    for (std::size_t e = 0; e < E; ++e) {
      const double hx = alpha * dx[2 * e] + (1 - alpha) * z[2 * e];
      const double hy = alpha * dx[2 * e + 1] + (1 - alpha) * z[2 * e + 1];
      double zx = hx + u[2 * e], zy = hy + u[2 * e + 1];
      clamp_len(e, zx, zy, dx[2 * e], dx[2 * e + 1]);
      dual = std::max(dual, std::hypot(zx - z[2 * e], zy - z[2 * e + 1]));
      z[2 * e] = zx, z[2 * e + 1] = zy;
      u[2 * e] += hx - zx, u[2 * e + 1] += hy - zy;
      primal = std::max(primal, std::hypot(dx[2 * e] - zx, dx[2 * e + 1] - zy) / a[e]);
    }
    std::copy(x.data(), x.data() + n, xv.begin());
    // The iteration is not monotone on this non-convex problem: keep the
    // best nearly feasible iterate.
    const double viol = p.max_violation(xv);
    if (viol <= 1e-3) {
      const double f = p.objective(xv);
      if (f < best_f) best_f = f, best = xv;
    }
    if (primal <= o.tolerance && dual <= 1e-6 * scale && viol <= o.tolerance) {
      ++it;
      break;
    }
    // Residual balancing: keep the primal and dual residuals within 10× of each other.
    if (it % 10 == 9) {
      const double rel_dual = rho * dual / std::max(1e-300, scale);
      double f = 1;
      if (primal > 10 * rel_dual) f = 2;
      if (rel_dual > 10 * primal) f = 0.5;
      if (f != 1) {
        rho *= f;
        for (double& v : u) v /= f;  // scaled dual variable
        llt.compute(2 * S + rho * DtD);
      }
    }
  }
  if (best.empty())
    std::copy(x.data(), x.data() + n, xv.begin());
  else
    xv = best;
  const int total = it;
  // Feasibility pass: if the iteration stopped short, move edge ends
  // until every length is within its bounds.
  meet_length_bounds(p, xv, o.tolerance);
  SnapbackSolution sol;
  sol.x = xv;
  sol.iterations = total;
  sol.objective = p.objective(xv);
  sol.max_violation = std::max(0.0, p.max_violation(xv));
  return sol;
}

}  // namespace troupe::crowd
