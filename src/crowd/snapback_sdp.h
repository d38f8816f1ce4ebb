// Snapback the thesis's way (§4.4.1, eq. 4.9): the QCQP of eq. 4.8 (see
// SnapbackProblem) relaxed to a semidefinite program (Shor's relaxation)
// and solved by CSDP at run time, then rounded to a placement that meets
// every length bound.
//
// The relaxation replaces xxᵀ by a matrix X and asks only
//   Y = [[X, x], [xᵀ, 1]] ⪰ 0,   lo_e ≤ Tr(E_e X) ≤ hi_e   (E_e: ‖x_j − x_i‖² = Tr(E_e xxᵀ)),
// minimising Tr(S0 X) + s0ᵀx + c0. Every feasible x gives the feasible
// Y = [x; 1][x; 1]ᵀ with the same objective, so the relaxation's optimum is
// a lower bound on every snapback result. The rounded x is the best of
// Y's last column, its leading eigenvector (scaled so that the corner is
// 1) and, when Y is not of rank one, Gaussian samples of N(x̄, X − x̄x̄ᵀ),
// each through the feasibility pass the ADMM solver ends with
// (meet_length_bounds). When the relaxation is tight (Y of rank one) the
// first two are the global optimum.
//
// CSDP (Debian libsdp-dev) is called with its print level 0 and its
// parameters set here: it prints nothing, reads no param.csdp and writes
// no file. Its headers stay in snapback_sdp.cpp.
#pragma once

#include <string>
#include <vector>

#include "crowd/snapback.h"

namespace troupe::crowd {

// The relaxation's size grows as (#vertices)² in memory and about
// (#edges)³ in time; these limits keep one solve within seconds and
// ~100 MB (a 40-vertex cage with its interior vertices has ~120 vertices
// and ~330 edges).
inline constexpr int kMaxSdpVertices = 300;
inline constexpr int kMaxSdpEdges = 1000;

struct SnapbackSdpOptions {
  double tolerance = 1e-5;   // accepted relative violation of a length bound after rounding
  int max_iterations = 100;  // CSDP's interior-point iterations (its maxiter)
  int samples = 32;          // Gaussian samples rounded when the relaxation is not tight (0: none)
};

struct SnapbackSdpSolution {
  std::vector<double> x;     // #n: the rounded placement, every bound met to `tolerance`
  double objective = 0;      // f(x), eq. 4.8a
  double max_violation = 0;  // relative, ≤ tolerance
  // No placement meeting the bounds has a lower f: the Lagrangian bound of
  // eq. 4.8 for CSDP's multipliers (the relaxation's dual), computed here,
  // so it holds however accurate they are; equal to the relaxation's
  // optimum when they are exact. NaN when CSDP stopped short.
  double lower_bound = 0;
  double relaxation_objective = 0;  // the relaxation's primal objective at CSDP's solution
  double relaxation_dual = 0;       // CSDP's own dual objective (its duality gap and feasibility are relative 1e-8)
  int status = 0;                   // CSDP's return code: 0 solved, 3 reduced accuracy, 4–7 stopped short
  std::string rounding;          // the candidate x came from: "last column", "leading eigenvector", "Gaussian sample"
  double relaxed_violation = 0;  // max violation of Y's last column before the feasibility pass
  double rank_one_ratio = 0;     // λ₂/λ₁ of Y: 0 when the relaxation is tight (Y of rank one)
};

// Solves the relaxation of `problem` and rounds it. `x0` (#n, where the
// vertices are now) is the origin of the variables CSDP works in (the
// relaxation, and so the answer, does not depend on it; its accuracy is
// relative to f's change from x0). Throws
// base::Error for the problems solve_snapback refuses, for more than
// kMaxSdpVertices vertices or kMaxSdpEdges edges, when the relaxation is
// infeasible (no placement meets every bound), unbounded (S0 not positive
// semi-definite) or CSDP fails numerically.
SnapbackSdpSolution solve_snapback_sdp(const SnapbackProblem& problem, const std::vector<double>& x0,
                                       const SnapbackSdpOptions& options = {});

}  // namespace troupe::crowd
