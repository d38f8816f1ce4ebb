// Snapback (thesis §4.4.1, eq. 4.8): after a drag, bring every cage edge's
// length back within [τ_min, τ_max] of its rest length while staying as
// close as possible to the edit's energy. The thesis relaxed this
// non-convex QCQP to an SDP; here it is solved directly by ADMM on the
// edge vectors (x-step: a back-substitution; z-step: clamp each edge
// vector's length into its bounds; see snapback.cpp), followed by a
// feasibility pass, so the result satisfies every bound.
// Tests compare its objective with the SDP relaxation's lower bound.
#pragma once

#include <array>
#include <vector>

namespace troupe::crowd {

// Minimise xᵀS0x + s0ᵀx + c0 over x = (x_0, y_0, x_1, y_1, …) (#n = 2N)
// subject to lo_e ≤ ‖x_j − x_i‖² ≤ hi_e for every edge e = (i, j).
struct SnapbackProblem {
  int n = 0;               // 2N unknowns
  std::vector<double> S0;  // n × n row-major, symmetric positive semi-definite
  std::vector<double> s0;  // n
  double c0 = 0;
  std::vector<std::array<int, 2>> edges;  // vertex pairs (vertex i is x[2i], x[2i+1])
  std::vector<double> lo, hi;             // squared length bounds per edge (0 < lo ≤ hi)
  double objective(const std::vector<double>& x) const;
  // max over edges of the relative violation of the length bounds (0 = feasible).
  double max_violation(const std::vector<double>& x) const;
};

struct SnapbackSolveOptions {
  int max_iterations = 1000;
  double tolerance = 1e-5;  // accepted relative violation of a length bound
};

struct SnapbackSolution {
  std::vector<double> x;  // #n
  int iterations = 0;
  double objective = 0;
  double max_violation = 0;  // relative, ≤ tolerance
};

// Throws base::Error on inconsistent sizes, non-finite data or bounds
// with lo > hi or lo ≤ 0.
SnapbackSolution solve_snapback(const SnapbackProblem& problem, const std::vector<double>& x0,
                                const SnapbackSolveOptions& options = {});

}  // namespace troupe::crowd
