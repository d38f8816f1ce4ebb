#include "crowd/snapback_sdp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "base/error.h"

// CSDP's C interface (Debian libsdp-dev): declarations.h pulls in its
// index macros (ijtok, …) and block structures; kept to this file.
#include <csdp/declarations.h>

namespace troupe::crowd {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// CSDP frees the problem with free(), so its parts are malloc'd (calloc'd).
template <class T>
T* c_alloc(std::size_t count) {
  auto* p = static_cast<T*>(std::calloc(count, sizeof(T)));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

// One entry (i, j, value) of a constraint block, 1-based; an off-diagonal
// value stands for both (i, j) and (j, i).
struct Entry {
  int i, j;
  double v;
};

sparseblock* make_block(int block, int size, int constraint, const std::vector<Entry>& entries) {
  auto* b = c_alloc<sparseblock>(1);
  b->blocknum = block;
  b->blocksize = size;
  b->constraintnum = constraint;
  b->numentries = static_cast<int>(entries.size());
  b->entries = c_alloc<double>(entries.size() + 1);
  b->iindices = c_alloc<int>(entries.size() + 1);
  b->jindices = c_alloc<int>(entries.size() + 1);
  for (std::size_t q = 0; q < entries.size(); ++q) {
    b->iindices[q + 1] = std::min(entries[q].i, entries[q].j);
    b->jindices[q + 1] = std::max(entries[q].i, entries[q].j);
    b->entries[q + 1] = entries[q].v;
  }
  return b;
}

// The problem in CSDP's form, max Tr(C Z) s.t. Tr(A_k Z) = a_k, Z ⪰ 0, with
// Z = diag(Y (m = n + 1 square), slacks (2E diagonal)), and its solution
// (X, y, Z). The destructor hands everything back to CSDP's free_prob.
struct Csdp {
  int dim = 0;  // Σ block sizes
  int k = 0;    // constraints
  blockmatrix C{};
  double* a = nullptr;
  constraintmatrix* constraints = nullptr;
  blockmatrix X{}, Z{};
  double* y = nullptr;
  bool started = false;  // initsoln ran: X, y, Z exist

  Csdp() = default;
  Csdp(const Csdp&) = delete;
  Csdp& operator=(const Csdp&) = delete;
  ~Csdp() {
    if (started) {
      free_prob(dim, k, C, a, constraints, X, y, Z);
      return;
    }
    // Before initsoln: free what was built (free_prob expects X, y, Z too).
    if (C.blocks != nullptr) {
      for (int b = 1; b <= C.nblocks; ++b)
        std::free(C.blocks[b].blockcategory == DIAG ? C.blocks[b].data.vec : C.blocks[b].data.mat);
      std::free(C.blocks);
    }
    if (constraints != nullptr) {
      for (int i = 1; i <= k; ++i)
        for (sparseblock* p = constraints[i].blocks; p != nullptr;) {
          sparseblock* next = p->next;
          std::free(p->entries), std::free(p->iindices), std::free(p->jindices), std::free(p);
          p = next;
        }
      std::free(constraints);
    }
    std::free(a);
  }
};

// The problem in CSDP's form, in the variables x' of x = x0 + L·x' and
// with f scaled by σ: `Sq` (n × n) and `s` (n) are σ·L²·S0 and
// σ·L·(2·S0·x0 + s0). An edge's squared length is then
// ‖d‖² + 2L·dᵀ(x'_j − x'_i) + L²‖x'_j − x'_i‖² with d = x0_j − x0_i, so its
// bounds, divided by L², are on Tr(E_e X') + (2/L)·dᵀ(x'_j − x'_i).
void build(Csdp& q, const SnapbackProblem& p, const std::vector<double>& x0, const MatrixXd& Sq, const VectorXd& s,
           double L) {
  const int n = p.n, E = static_cast<int>(p.edges.size()), m = n + 1;
  const double L2 = L * L;
  q.dim = m + 2 * E;
  q.k = 1 + 2 * E;
  q.C.nblocks = 2;
  q.C.blocks = c_alloc<blockrec>(3);
  q.C.blocks[1].blockcategory = MATRIX;
  q.C.blocks[1].blocksize = m;
  q.C.blocks[1].data.mat = c_alloc<double>(static_cast<std::size_t>(m) * m);
  q.C.blocks[2].blockcategory = DIAG;
  q.C.blocks[2].blocksize = 2 * E;
  q.C.blocks[2].data.vec = c_alloc<double>(2 * static_cast<std::size_t>(E) + 1);
  // C = −[[S, s/2], [sᵀ/2, 0]] (CSDP maximises), exactly symmetric: CSDP
  // checks that and exits on a mismatch.
  double* c = q.C.blocks[1].data.mat;
  for (int i = 1; i <= n; ++i) {
    for (int j = i; j <= n; ++j) c[ijtok(i, j, m)] = c[ijtok(j, i, m)] = -0.5 * (Sq(i - 1, j - 1) + Sq(j - 1, i - 1));
    c[ijtok(i, m, m)] = c[ijtok(m, i, m)] = -0.5 * s[i - 1];
  }
  q.a = c_alloc<double>(static_cast<std::size_t>(q.k) + 1);
  q.constraints = c_alloc<constraintmatrix>(static_cast<std::size_t>(q.k) + 1);
  // 1: the corner of Y is 1.
  q.a[1] = 1;
  q.constraints[1].blocks = make_block(1, m, 1, {{m, m, 1.0}});
  // Per edge: ℓ_e(Y) − s = lo' and ℓ_e(Y) + s' = hi', s, s' ≥ 0.
  for (int e = 0; e < E; ++e) {
    const auto [vi, vj] = p.edges[e];
    const int xi = 2 * vi + 1, xj = 2 * vj + 1;
    const double dx = x0[2 * vj] - x0[2 * vi], dy = x0[2 * vj + 1] - x0[2 * vi + 1], d2 = dx * dx + dy * dy;
    // An off-diagonal entry counts twice in Tr(A Y): (2/L)·d_x·x'_j is the entry d_x/L at (j, m).
    const std::vector<Entry> len2{{xi, xi, 1},          {xj, xj, 1},          {xi, xj, -1},     {xi + 1, xi + 1, 1},
                                  {xj + 1, xj + 1, 1},  {xi + 1, xj + 1, -1}, {xi, m, -dx / L}, {xj, m, dx / L},
                                  {xi + 1, m, -dy / L}, {xj + 1, m, dy / L}};
    for (int side = 0; side < 2; ++side) {
      const int k = 2 + 2 * e + side;
      q.a[k] = ((side == 0 ? p.lo[e] : p.hi[e]) - d2) / L2;
      sparseblock* yb = make_block(1, m, k, len2);
      yb->next = make_block(2, 2 * E, k, {{2 * e + 1 + side, 2 * e + 1 + side, side == 0 ? -1.0 : 1.0}});
      q.constraints[k].blocks = yb;
    }
  }
}

// CSDP's defaults (its initparams without a param.csdp), print level 0.
paramstruc csdp_parameters(int max_iterations) {
  paramstruc s{};
  s.axtol = 1e-8;
  s.atytol = 1e-8;
  s.objtol = 1e-8;
  s.pinftol = 1e8;
  s.dinftol = 1e8;
  s.maxiter = max_iterations;
  s.minstepfrac = 0.90;
  s.maxstepfrac = 0.97;
  s.minstepp = 1e-8;
  s.minstepd = 1e-8;
  s.usexzgap = 1;
  s.tweakgap = 0;
  s.affine = 0;
  s.perturbobj = 1;
  s.fastmode = 0;
  return s;
}

// What easy_sdp does, without its initparams (which reads ./param.csdp and
// defaults to printing every iteration): the workspace, the constraints'
// cross links and fill structure, then sdp(). Returns CSDP's code.
int run_sdp(Csdp& q, const paramstruc& params, double* pobj, double* dobj) {
  const int n = q.dim, k = q.k;
  constexpr int kPrintLevel = 0;
  struct Mats {
    std::vector<blockmatrix> full, packed;
    ~Mats() {
      for (blockmatrix& b : full) free_mat(b);
      for (blockmatrix& b : packed) free_mat_packed(b);
    }
  } mats;
  const auto full = [&] {
    blockmatrix b{};
    alloc_mat(q.C, &b);
    mats.full.push_back(b);
    return b;
  };
  const auto packed = [&] {
    blockmatrix b{};
    alloc_mat_packed(q.C, &b);
    mats.packed.push_back(b);
    return b;
  };
  blockmatrix work1 = full(), work2 = full(), work3 = full(), Zi = full(), dZ = full(), dX = full();
  blockmatrix bestx = packed(), bestz = packed(), cholxinv = packed(), cholzinv = packed();
  const std::size_t nk = static_cast<std::size_t>(std::max(n, k)) + 1, k1 = static_cast<std::size_t>(k) + 1;
  std::vector<std::vector<double>> wv(9, std::vector<double>(nk));  // workvec1..8, diagO
  std::vector<double> besty(k1), rhs(k1), dy(k1), dy1(k1), Fp(k1);
  const std::size_t ldam = k % 2 == 0 ? k + 1 : k;
  std::vector<double> O(ldam * ldam);

  // Every constraint block is sparse (at most 10 entries of an (n+1)-square
  // block, or one of a diagonal one); link the blocks of each block number
  // across constraints, in constraint order.
  std::vector<sparseblock*> byblocks(static_cast<std::size_t>(q.C.nblocks) + 1, nullptr), last = byblocks;
  for (int i = 1; i <= k; ++i)
    for (sparseblock* p = q.constraints[i].blocks; p != nullptr; p = p->next) {
      p->issparse = 1;
      p->nextbyblock = nullptr;
      if (last[p->blocknum] != nullptr)
        last[p->blocknum]->nextbyblock = p;
      else
        byblocks[p->blocknum] = p;
      last[p->blocknum] = p;
    }
  constraintmatrix fill{};
  makefill(k, q.C, q.constraints, &fill, work1, kPrintLevel);
  sort_entries(k, q.C, q.constraints);
  const int ret = sdp(n, k, q.C, q.a, 0.0, q.constraints, byblocks.data(), fill, q.X, q.y, q.Z, cholxinv, cholzinv,
                      pobj, dobj, work1, work2, work3, wv[0].data(), wv[1].data(), wv[2].data(), wv[3].data(),
                      wv[4].data(), wv[5].data(), wv[6].data(), wv[7].data(), wv[8].data(), bestx, besty.data(), bestz,
                      Zi, O.data(), rhs.data(), dZ, dX, dy.data(), dy1.data(), Fp.data(), kPrintLevel, params);
  for (sparseblock* p = fill.blocks; p != nullptr;) {
    sparseblock* next = p->next;
    std::free(p->entries), std::free(p->iindices), std::free(p->jindices), std::free(p);
    p = next;
  }
  return ret;
}

// The Lagrangian lower bound of the QCQP for multipliers μ_hi, μ_lo ≥ 0 of
// the upper and lower length bounds:
//   min_x f(x) + Σ μ_hi,e (‖D_e x‖² − hi_e) + Σ μ_lo,e (lo_e − ‖D_e x‖²) ≤ f(x)
// for every x that meets the bounds. In δ = x − x0 it is a quadratic
// f(x0) + k + bᵀδ + δᵀMδ, M = S0 + Σ (μ_hi − μ_lo) E_e, whose minimum is
// k + f(x0) − ¼ bᵀM⁻¹b when M is positive definite, else −∞ (NaN here).
// With the relaxation's optimal multipliers it is the relaxation's
// optimum (Shor's relaxation is the Lagrangian dual); computed here from
// CSDP's multipliers it holds whatever their accuracy.
double lagrangian_bound(const SnapbackProblem& p, const std::vector<double>& x0, const std::vector<double>& mu_hi,
                        const std::vector<double>& mu_lo) {
  const int n = p.n;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> S0(p.S0.data(), n, n);
  const Eigen::Map<const VectorXd> s0(p.s0.data(), n), origin(x0.data(), n);
  MatrixXd M = S0;
  VectorXd b = 2.0 * (S0 * origin) + s0;
  double k = p.objective(x0);
  for (std::size_t e = 0; e < p.edges.size(); ++e) {
    const auto [i, j] = p.edges[e];
    const double w = mu_hi[e] - mu_lo[e];
    const double dx = x0[2 * j] - x0[2 * i], dy = x0[2 * j + 1] - x0[2 * i + 1], d2 = dx * dx + dy * dy;
    k += mu_hi[e] * (d2 - p.hi[e]) + mu_lo[e] * (p.lo[e] - d2);
    for (int c = 0; c < 2; ++c) {
      const int a = 2 * i + c, z = 2 * j + c;
      M(a, a) += w, M(z, z) += w, M(a, z) -= w, M(z, a) -= w;
      const double g = 2 * w * (c == 0 ? dx : dy);  // ∂/∂δ of w·2dᵀ(δ_j − δ_i)
      b[z] += g, b[a] -= g;
    }
  }
  const Eigen::LLT<MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const VectorXd delta = -0.5 * llt.solve(b);
  // The Lagrangian at its minimiser, evaluated rather than taken from the
  // formula: a rounding error then only raises it by a second-order term.
  return k + b.dot(delta) + delta.dot(M * delta);
}

const char* csdp_failure(int code) {
  switch (code) {
    case 8:
      return "a singular matrix (X, Z or the Schur complement)";
    case 9:
      return "a NaN or infinite value";
    default:
      return "an unexpected stop";
  }
}

}  // namespace

SnapbackSdpSolution solve_snapback_sdp(const SnapbackProblem& p, const std::vector<double>& x0,
                                       const SnapbackSdpOptions& o) {
  check_snapback_problem(p, x0, "snapback sdp");
  const int n = p.n, N = n / 2, E = static_cast<int>(p.edges.size());
  if (N > kMaxSdpVertices || E > kMaxSdpEdges)
    throw base::Error("snapback sdp: the cage has " + std::to_string(N) + " vertices and " + std::to_string(E) +
                      " edges; the SDP relaxation takes at most " + std::to_string(kMaxSdpVertices) + " and " +
                      std::to_string(kMaxSdpEdges) + " (the admm algorithm takes any size)");
  if (E == 0) throw base::Error("snapback sdp: the problem has no edge");
  if (!(o.tolerance > 0 && o.tolerance < 0.1)) throw base::Error("snapback sdp: tolerance must be in (0, 0.1)");
  if (o.max_iterations < 1 || o.max_iterations > 10000)
    throw base::Error("snapback sdp: max_iterations must be from 1 to 10000");
  if (o.samples < 0 || o.samples > 10000) throw base::Error("snapback sdp: samples must be from 0 to 10000");

  // The variables x' of x = x0 + L·x' (L about two rest edge lengths) and
  // f − f(x0) scaled by σ to about 1: CSDP stops when its duality gap is
  // below 1e-8·(1 + |objective|), so the change from x0 that snapback costs
  // must be of order 1 for its solution and multipliers to be accurate to
  // 1e-8 of that change, on any scene, wherever and however large. The
  // change is estimated by the feasibility pass from x0.
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> S0(p.S0.data(), n, n);
  const Eigen::Map<const VectorXd> s0(p.s0.data(), n), origin(x0.data(), n);
  double mean_hi = 0;
  for (double h : p.hi) mean_hi += h / E;
  const double L2 = mean_hi, L = std::sqrt(L2);
  const double f_origin = p.objective(x0);
  std::vector<double> feasible = x0;
  meet_length_bounds(p, feasible, o.tolerance);
  const double change = std::abs(p.objective(feasible) - f_origin);
  const double diag = S0.diagonal().cwiseAbs().maxCoeff();
  const double sigma = change > 1e-12 * (1 + std::abs(f_origin)) ? 1.0 / change : diag > 0 ? 1.0 / (L2 * diag) : 1.0;
  const MatrixXd Sq = (sigma * L2) * S0;
  const VectorXd s = (sigma * L) * (2.0 * (S0 * origin) + s0);

  Csdp q;
  build(q, p, x0, Sq, s, L);
  initsoln(q.dim, q.k, q.C, q.a, q.constraints, &q.X, &q.y, &q.Z);
  q.started = true;
  double pobj = 0, dobj = 0;
  const int ret = run_sdp(q, csdp_parameters(o.max_iterations), &pobj, &dobj);
  if (ret == 1)
    throw base::Error(
        "snapback sdp: the relaxation is infeasible: no placement of the vertices meets every length "
        "bound");
  if (ret == 2)
    throw base::Error(
        "snapback sdp: the relaxation is unbounded (the objective's matrix S0 is not positive "
        "semi-definite)");
  if (ret >= 8)
    throw base::Error("snapback sdp: CSDP failed (return code " + std::to_string(ret) + ": " + csdp_failure(ret) + ")");

  SnapbackSdpSolution sol;
  sol.status = ret;
  const bool solved = ret == 0 || ret == 3;
  sol.relaxation_objective = f_origin - pobj / sigma;
  sol.relaxation_dual = f_origin - dobj / sigma;
  // The lower bound from CSDP's multipliers (y of the lower-bound rows is
  // ≤ 0, of the upper-bound rows ≥ 0), in the problem's own units. A
  // slightly inaccurate dual can leave M just short of positive definite:
  // the multipliers are then scaled down a little, which keeps the bound
  // valid, only weaker.
  sol.lower_bound = std::numeric_limits<double>::quiet_NaN();
  if (solved) {
    std::vector<double> mu_hi(static_cast<std::size_t>(E)), mu_lo(static_cast<std::size_t>(E));
    for (int e = 0; e < E; ++e) {
      mu_lo[e] = std::max(0.0, -q.y[2 + 2 * e]) / (sigma * L2);
      mu_hi[e] = std::max(0.0, q.y[3 + 2 * e]) / (sigma * L2);
    }
    for (const double t : {1.0, 1 - 1e-9, 1 - 1e-7, 1 - 1e-5, 1 - 1e-3}) {
      std::vector<double> hi = mu_hi, lo = mu_lo;
      for (int e = 0; e < E; ++e) hi[e] *= t, lo[e] *= t;
      const double bound = lagrangian_bound(p, x0, hi, lo);
      if (std::isfinite(bound) && !(bound <= sol.lower_bound)) sol.lower_bound = bound;
    }
  }

  // Y, and the candidates: its last column and its leading eigenvector.
  const int m = n + 1;
  MatrixXd Y(m, m);
  const double* ym = q.X.blocks[1].data.mat;
  for (int j = 1; j <= m; ++j)
    for (int i = 1; i <= m; ++i) Y(i - 1, j - 1) = ym[ijtok(i, j, m)];
  Y = 0.5 * (Y + Y.transpose()).eval();
  const auto unscale = [&](const VectorXd& xs) {
    std::vector<double> x(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) x[i] = x0[i] + L * xs[i];
    return x;
  };
  struct Candidate {
    const char* name;
    std::vector<double> x;
  };
  std::vector<Candidate> candidates;
  const double corner = Y(n, n);
  if (std::abs(corner) > 1e-12) candidates.push_back({"last column", unscale(Y.col(n).head(n) / corner)});
  sol.relaxed_violation =
      candidates.empty() ? std::numeric_limits<double>::infinity() : std::max(0.0, p.max_violation(candidates[0].x));
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(Y);
  if (eig.info() == Eigen::Success) {
    const VectorXd& lambda = eig.eigenvalues();  // ascending
    sol.rank_one_ratio = lambda[m - 1] > 0 ? std::max(0.0, lambda[m - 2]) / lambda[m - 1] : 1.0;
    const VectorXd v = eig.eigenvectors().col(m - 1);
    if (std::abs(v[n]) > 1e-12) candidates.push_back({"leading eigenvector", unscale(v.head(n) / v[n])});
  }
  if (candidates.empty()) throw base::Error("snapback sdp: CSDP's solution has no usable placement (Y's corner is 0)");
  // A relaxation that is not tight (Y of higher rank) spreads the answer
  // over several placements: Gaussian samples x ~ N(x̄, X − x̄x̄ᵀ), the
  // randomised rounding of Goemans and Williamson, with a fixed seed.
  if (o.samples > 0 && sol.rank_one_ratio > 1e-6 && std::abs(corner) > 1e-12) {
    const VectorXd mean = Y.col(n).head(n) / corner;
    const MatrixXd cov = Y.topLeftCorner(n, n) / corner - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<MatrixXd> ce(cov);
    if (ce.info() == Eigen::Success) {
      const MatrixXd root = ce.eigenvectors() * ce.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
      std::mt19937 rng(20140621u);
      const auto gauss = [&] {  // Box–Muller on the engine's raw output (portable)
        const double u1 = (static_cast<double>(rng()) + 1.0) / 4294967297.0,
                     u2 = static_cast<double>(rng()) / 4294967296.0;
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
      };
      for (int k = 0; k < o.samples; ++k) {
        VectorXd g(n);
        for (int i = 0; i < n; ++i) g[i] = gauss();
        candidates.push_back({"Gaussian sample", unscale(mean + root * g)});
      }
    }
  }

  // Each through the feasibility pass; the better that meets the bounds.
  bool have = false;
  for (Candidate& c : candidates) {
    const double violation = meet_length_bounds(p, c.x, o.tolerance, 1000);
    const double f = p.objective(c.x);
    const bool ok = violation <= o.tolerance, best_ok = sol.max_violation <= o.tolerance;
    if (!have || (ok && !best_ok) || (ok == best_ok && (ok ? f < sol.objective : violation < sol.max_violation))) {
      have = true;
      sol.x = c.x;
      sol.objective = f;
      sol.max_violation = violation;
      sol.rounding = c.name;
    }
  }
  return sol;
}

}  // namespace troupe::crowd
