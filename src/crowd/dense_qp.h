// A small dense convex quadratic program with linear equalities and
// inequalities, solved by the dual active-set method of Goldfarb & Idnani
// (1983):
//   minimise ½ xᵀGx + gᵀx   subject to   E x = e,   A x ≥ a
// with G symmetric positive definite (#n by #n). Used by the temporal
// editor's monotone-time QP (thesis eq. 4.11), whose unknowns are the time
// cage's #m boundary vertices (a few dozen), so everything here is dense
// and O(#n³) per active-set change at worst.
//
// Precompute/solve split: factorize(G) once per constraint set (a drag
// start), solve(g, constraints) per update. The dual method starts from
// the unconstrained minimum −G⁻¹g, so a solve whose inequalities all hold
// there costs one back-substitution plus one pass over the rows.
#pragma once

#include <memory>
#include <vector>

namespace troupe::crowd {

// Linear constraints over #n unknowns, rows stored row-major.
struct QPConstraints {
  int n = 0;
  std::vector<double> eq, eq_rhs;  // #e × #n, #e: eq·x = eq_rhs
  std::vector<double> ge, ge_rhs;  // #g × #n, #g: ge·x ≥ ge_rhs

  int eq_count() const { return static_cast<int>(eq_rhs.size()); }
  int ge_count() const { return static_cast<int>(ge_rhs.size()); }
  // Appends a zeroed row and returns it (#n coefficients to fill).
  double* add_eq(double rhs);
  double* add_ge(double rhs);
  const double* ge_row(int k) const { return ge.data() + static_cast<std::size_t>(k) * n; }
  const double* eq_row(int k) const { return eq.data() + static_cast<std::size_t>(k) * n; }
};

struct QPOptions {
  // An inequality counts as violated when its row's value is below its
  // right-hand side by more than tolerance·(1 + |rhs|).
  double tolerance = 1e-10;
  int max_iterations = 0;  // active-set changes; 0 = 20·(#n + #e + #g) + 100
};

struct QPResult {
  std::vector<double> x;    // #n
  std::vector<int> active;  // the inequalities in the final active set (met with equality), ascending
  int iterations = 0;       // active-set changes
  double objective = 0;     // ½ xᵀGx + gᵀx
};

class DenseQP {
 public:
  DenseQP();
  ~DenseQP();
  DenseQP(DenseQP&&) noexcept;
  DenseQP& operator=(DenseQP&&) noexcept;

  // G: #n × #n row-major, symmetric positive definite. Throws
  // base::Error when #n < 1, G has a non-finite entry or is not
  // positive definite.
  void factorize(int n, const std::vector<double>& G);
  int size() const;

  // g: #n. Throws base::Error on a size mismatch or non-finite data,
  // contradictory equalities, infeasible constraints, or when the
  // iteration limit is reached. Linearly dependent but consistent
  // equalities are accepted.
  QPResult solve(const std::vector<double>& g, const QPConstraints& constraints, const QPOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace troupe::crowd
