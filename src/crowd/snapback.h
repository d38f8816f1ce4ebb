// Snapback (thesis §4.4.1, eq. 4.8): after a drag, bring every cage edge's
// length back within [τ_min, τ_max] of its rest length while staying as
// close as possible to the edit's energy. The thesis relaxed this
// non-convex QCQP to an SDP; here it is solved directly by ADMM on the
// edge vectors (x-step: a back-substitution; z-step: clamp each edge
// vector's length into its bounds; see snapback.cpp), followed by a
// feasibility pass, so the result satisfies every bound. The thesis's way,
// the SDP relaxation solved by CSDP, is snapback_sdp.h; SnapbackAlgorithm
// chooses between the two.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace troupe::crowd {

// How snapback solves eq. 4.8: ADMM on the QCQP (solve_snapback, the
// default: a few milliseconds), or the thesis's SDP relaxation solved by
// CSDP and rounded (solve_snapback_sdp in snapback_sdp.h: it also gives a
// lower bound on the optimum; hundreds of milliseconds on a 40-vertex cage).
enum class SnapbackAlgorithm { admm, sdp };

const char* snapback_algorithm_name(SnapbackAlgorithm a);  // "admm", "sdp"
// "admm" or "sdp"; throws base::Error naming the value and the choices.
SnapbackAlgorithm parse_snapback_algorithm(const std::string& name);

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

// The checks solve_snapback makes: sizes consistent with n (x0 of #n),
// edges between two different existing vertices, finite data, S0
// symmetric, 0 < lo ≤ hi. Throws base::Error naming the first problem,
// prefixed with `who` ("snapback", "snapback sdp").
void check_snapback_problem(const SnapbackProblem& problem, const std::vector<double>& x0, const std::string& who);

// The feasibility pass both solvers end with: edge ends moved apart or
// together (Gauss–Seidel, half each way) until every length is within its
// bounds to `tolerance` (relative), at most `max_passes` sweeps. Returns
// the max violation left (problem.max_violation, ≥ 0). `x` has #n entries.
double meet_length_bounds(const SnapbackProblem& problem, std::vector<double>& x, double tolerance,
                          int max_passes = 200);

}  // namespace troupe::crowd
