// The dense dual active-set QP (crowd/dense_qp.h): the unconstrained
// minimum, a hand-solved projection, agreement with brute force over every
// active set on random problems, equalities (dependent ones accepted,
// contradictory ones refused), infeasible constraints and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "base/error.h"
#include "crowd/dense_qp.h"

namespace troupe::crowd {
namespace {

using Mat = std::vector<std::vector<double>>;
using Vec = std::vector<double>;

std::vector<double> flat(const Mat& m) {
  std::vector<double> out;
  for (const auto& row : m) out.insert(out.end(), row.begin(), row.end());
  return out;
}

double dotv(const Vec& a, const Vec& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

Vec mul(const Mat& m, const Vec& x) {
  Vec y;
  for (const auto& row : m) y.push_back(dotv(row, x));
  return y;
}

// Solves K z = r by Gaussian elimination with partial pivoting; false when
// K is singular.
bool solve_linear(Mat K, Vec r, Vec* z) {
  const std::size_t n = K.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t i = c + 1; i < n; ++i)
      if (std::abs(K[i][c]) > std::abs(K[p][c])) p = i;
    if (std::abs(K[p][c]) < 1e-10) return false;
    std::swap(K[p], K[c]);
    std::swap(r[p], r[c]);
    for (std::size_t i = c + 1; i < n; ++i) {
      const double f = K[i][c] / K[c][c];
      for (std::size_t j = c; j < n; ++j) K[i][j] -= f * K[c][j];
      r[i] -= f * r[c];
    }
  }
  z->assign(n, 0);
  for (std::size_t i = n; i-- > 0;) {
    double s = r[i];
    for (std::size_t j = i + 1; j < n; ++j) s -= K[i][j] * (*z)[j];
    (*z)[i] = s / K[i][i];
  }
  return true;
}

TEST(DenseQP, UnconstrainedMinimumIsMinusGInverseG) {
  DenseQP qp;
  qp.factorize(2, {4, 1, 1, 3});
  const QPResult r = qp.solve({-1, -2}, QPConstraints{2, {}, {}, {}, {}});
  // G x = −g: 4x + y = 1, x + 3y = 2 → x = 1/11, y = 7/11.
  EXPECT_NEAR(r.x[0], 1.0 / 11, 1e-14);
  EXPECT_NEAR(r.x[1], 7.0 / 11, 1e-14);
  EXPECT_TRUE(r.active.empty());
}

TEST(DenseQP, ProjectsOntoAHalfPlane) {
  // min (x−1)² + (y−2)² s.t. x + y ≤ 2 → (0.5, 1.5), the constraint active.
  DenseQP qp;
  qp.factorize(2, {2, 0, 0, 2});
  QPConstraints c;
  c.n = 2;
  double* row = c.add_ge(-2);
  row[0] = -1, row[1] = -1;
  double* loose = c.add_ge(-10);  // x ≥ −10, inactive
  loose[0] = 1;
  const QPResult r = qp.solve({-2, -4}, c);
  EXPECT_NEAR(r.x[0], 0.5, 1e-12);
  EXPECT_NEAR(r.x[1], 1.5, 1e-12);
  ASSERT_EQ(r.active.size(), 1u);
  EXPECT_EQ(r.active[0], 0);
  EXPECT_NEAR(r.objective, 0.25 + 0.25 - 1 - 4, 1e-12);  // ½xᵀGx + gᵀx = (x−1)² + (y−2)² − 5
}

// The best feasible point over all active sets, each solved as an
// equality-constrained QP by its KKT system.
Vec brute_force(const Mat& G, const Vec& g, const Mat& A, const Vec& a, double* best_f) {
  const int n = static_cast<int>(G.size()), k = static_cast<int>(A.size());
  double best = std::numeric_limits<double>::infinity();
  Vec best_x;
  for (int mask = 0; mask < (1 << k); ++mask) {
    std::vector<int> act;
    for (int j = 0; j < k; ++j)
      if (mask & (1 << j)) act.push_back(j);
    if (static_cast<int>(act.size()) > n) continue;
    const int q = static_cast<int>(act.size());
    Mat K(static_cast<std::size_t>(n + q), Vec(static_cast<std::size_t>(n + q), 0.0));
    Vec rhs(static_cast<std::size_t>(n + q));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) K[i][j] = G[i][j];
      rhs[i] = -g[i];
    }
    for (int j = 0; j < q; ++j) {
      for (int i = 0; i < n; ++i) K[i][n + j] = K[n + j][i] = A[act[j]][i];
      rhs[n + j] = a[act[j]];
    }
    Vec z;
    if (!solve_linear(K, rhs, &z)) continue;
    const Vec x(z.begin(), z.begin() + n);
    bool feasible = true;
    for (int j = 0; j < k; ++j) feasible = feasible && dotv(A[j], x) - a[j] >= -1e-9;
    if (!feasible) continue;
    const double f = 0.5 * dotv(x, mul(G, x)) + dotv(g, x);
    if (f < best) best = f, best_x = x;
  }
  *best_f = best;
  return best_x;
}

TEST(DenseQP, MatchesBruteForceOnRandomProblems) {
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 3, k = 6;
    Mat M(n, Vec(n)), G(n, Vec(n, 0.0)), A(k, Vec(n));
    for (auto& row : M)
      for (double& v : row) v = N(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        for (int l = 0; l < n; ++l) G[i][j] += M[i][l] * M[j][l];
        if (i == j) G[i][j] += 0.1;
      }
    Vec g(n), a(k);
    for (double& v : g) v = 3 * N(rng);
    for (int j = 0; j < k; ++j) {
      for (double& v : A[j]) v = N(rng);
      a[j] = -std::abs(N(rng));  // x = 0 is feasible
    }
    double best_f = 0;
    const Vec expect = brute_force(G, g, A, a, &best_f);
    ASSERT_EQ(expect.size(), static_cast<std::size_t>(n));
    DenseQP qp;
    qp.factorize(n, flat(G));
    QPConstraints c;
    c.n = n;
    for (int j = 0; j < k; ++j) {
      double* row = c.add_ge(a[j]);
      for (int i = 0; i < n; ++i) row[i] = A[j][i];
    }
    const QPResult r = qp.solve(g, c);
    double err = 0;
    for (int i = 0; i < n; ++i) err = std::max(err, std::abs(r.x[i] - expect[i]));
    EXPECT_LT(err, 1e-7) << "trial " << trial;
    EXPECT_NEAR(r.objective, best_f, 1e-8 * (1 + std::abs(best_f))) << "trial " << trial;
    for (int j = 0; j < k; ++j) EXPECT_GE(dotv(A[j], r.x) - a[j], -1e-9) << "trial " << trial;
    for (int j : r.active) EXPECT_NEAR(dotv(A[j], r.x), a[j], 1e-8) << "trial " << trial;
  }
}

TEST(DenseQP, EqualitiesHoldAndDependentOnesAreAccepted) {
  // min ‖x − (1, 2, 3)‖² s.t. x0 + x1 + x2 = 3 (given twice, once scaled), x2 ≤ 0.5.
  DenseQP qp;
  qp.factorize(3, {2, 0, 0, 0, 2, 0, 0, 0, 2});
  QPConstraints c;
  c.n = 3;
  double* e1 = c.add_eq(3);
  e1[0] = e1[1] = e1[2] = 1;
  double* e2 = c.add_eq(6);
  e2[0] = e2[1] = e2[2] = 2;
  double* in = c.add_ge(-0.5);
  in[2] = -1;
  const QPResult r = qp.solve({-2, -4, -6}, c);
  EXPECT_NEAR(r.x[0] + r.x[1] + r.x[2], 3, 1e-12);
  EXPECT_NEAR(r.x[2], 0.5, 1e-12);
  // Remaining: min (x0−1)² + (x1−2)² s.t. x0 + x1 = 2.5 → x0 = 0.75, x1 = 1.75.
  EXPECT_NEAR(r.x[0], 0.75, 1e-12);
  EXPECT_NEAR(r.x[1], 1.75, 1e-12);
}

TEST(DenseQP, RefusesContradictionsInfeasibilityAndBadInput) {
  DenseQP qp;
  qp.factorize(1, {2});
  QPConstraints eqs;
  eqs.n = 1;
  eqs.add_eq(1)[0] = 1;
  eqs.add_eq(2)[0] = 1;
  try {
    qp.solve({0}, eqs);
    FAIL() << "contradictory equalities accepted";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("contradicts"), std::string::npos) << e.what();
  }
  QPConstraints ge;
  ge.n = 1;
  ge.add_ge(1)[0] = 1;   // x ≥ 1
  ge.add_ge(0)[0] = -1;  // x ≤ 0
  try {
    qp.solve({0}, ge);
    FAIL() << "infeasible constraints accepted";
  } catch (const troupe::base::Error& e) {
    EXPECT_NE(std::string(e.what()).find("infeasible"), std::string::npos) << e.what();
  }
  EXPECT_THROW(qp.solve({std::nan("")}, QPConstraints{1, {}, {}, {}, {}}), troupe::base::Error);
  EXPECT_THROW(qp.solve({0, 0}, QPConstraints{1, {}, {}, {}, {}}), troupe::base::Error);
  DenseQP bad;
  EXPECT_THROW(bad.factorize(2, {1, 2, 2, 1}), troupe::base::Error);  // indefinite
  EXPECT_THROW(bad.factorize(2, {1, 0, 0}), troupe::base::Error);
  EXPECT_THROW(bad.solve({0, 0}, QPConstraints{}), troupe::base::Error);  // not factorized
  // The first QP still works after the refused calls.
  EXPECT_NEAR(qp.solve({-4}, QPConstraints{1, {}, {}, {}, {}}).x[0], 2, 1e-14);
}

}  // namespace
}  // namespace troupe::crowd
