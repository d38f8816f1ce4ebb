// The spatial cage editor (thesis §4.4.1, eq. 4.5–4.8; docs/crowd.md).
//
// Minimises E_D + w_c²E_C + w_m²E_M + w_b²E_B over the cage mesh's vertex
// positions v̂ (#N by 2, metres; the #m boundary vertices first):
//   E_D  ARAP energy of the cage triangles with cotangent weights (eq. 4.6),
//        rotations by alternating local (best rotation) / global steps;
//   E_C  handles: dragged or pinned cage vertices or enclosed path points
//        (through their mean value coordinates), and the path points whose
//        interaction partner lies outside the cage, fixed with their two
//        neighbours;
//   E_M  the spatial interactions between enclosed points (eq. 4.1 with the
//        coordinates substituted);
//   E_B  from the second iteration on, the interacting pairs' distances
//        (eq. 4.7), their targets taken from the paths at the start of each
//        update (the previous mouse move's result).
// libigl style: begin() factorizes for one constraint set (a drag start),
// solve() runs a few local/global iterations per new handle targets (a
// mouse move) with back-substitution only; release() runs snapback.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/scene.h"
#include "crowd/snapback.h"

namespace troupe::crowd {

struct SpatialHandle {
  enum class Kind { cage_vertex, path_point };
  Kind kind = Kind::cage_vertex;
  int vertex = -1;      // cage_vertex: a boundary vertex index (0 ≤ vertex < #m)
  PointRef point;       // path_point: an enclosed path point
  Vec2 target;          // where it should be, metres
  bool pinned = false;  // a pin keeps its full weight in snapback; dragged handles are lowered
  friend bool operator==(const SpatialHandle&, const SpatialHandle&) = default;
};

struct SpatialOptions {
  // Eq. 4.5 weights. The thesis used w_m = 20; with our cages in metres
  // that leaves eq. 4.1 residuals of ~3 cm after a 1.8 m drag of an 8 m
  // cage's corner; w_m = 100 keeps them under 1 cm
  // (tests/test_spatial_editor.cpp).
  double wc = 100, wm = 100, wb = 20;
  int iterations = 4;                  // local/global iterations per solve()
  double tau_min = 0.5, tau_max = 2;   // snapback edge-ratio bounds (eq. 4.8)
  double snapback_handle_weight = 10;  // the released handles' w_c during snapback
  // How release() solves eq. 4.8: ADMM (default) or the thesis's SDP
  // relaxation by CSDP (snapback_sdp.h), which also gives a lower bound.
  SnapbackAlgorithm snapback_algorithm = SnapbackAlgorithm::admm;
  bool measure = true;               // fill SpatialSolveStats' handle residual and energy
  bool measure_interactions = true;  // and its interaction residual (costs one pass over E_M)
};

struct SpatialSolveStats {
  double energy_arap = 0;             // E_D after the solve (m²)
  double handle_residual_m = 0;       // max ‖handle − target‖ (handles and fixed points)
  double interaction_residual_m = 0;  // max eq. 4.1 residual over the cage's interactions
  int interactions = 0;               // spatial interactions inside the cage
  int fixed_points = 0;               // points fixed because their partner is outside
};

struct SnapbackStats {
  bool needed = false;     // some edge ratio was outside [τ_min, τ_max]
  int violated_edges = 0;  // before snapback
  double min_ratio_before = 1, max_ratio_before = 1;
  double min_ratio_after = 1, max_ratio_after = 1;
  SnapbackAlgorithm algorithm = SnapbackAlgorithm::admm;  // the solver that ran (when needed)
  int iterations = 0;                                     // ADMM's iterations (0 for sdp)
  double objective = 0;                                   // eq. 4.8a at the result (see SnapbackProblem)
  // sdp: the relaxation's lower bound on eq. 4.8a (NaN for admm, or when
  // CSDP stopped short).
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
};

class SpatialEditor {
 public:
  SpatialEditor();
  ~SpatialEditor();
  SpatialEditor(SpatialEditor&&) noexcept;
  SpatialEditor& operator=(SpatialEditor&&) noexcept;

  // Precompute for one cage and constraint set. `binding` must be a space
  // cage bound to `scene` (its rest = the mesh's boundary); `start` (#N,
  // optional) is where the mesh vertices are now (default: rest). Throws
  // base::Error for no handle, a handle on a vertex that is not a
  // boundary vertex, on a point the cage does not enclose, or a non-finite
  // target.
  void begin(const Scene& scene, const CageMesh& mesh, const CageBinding& binding,
             const std::vector<SpatialHandle>& handles, const SpatialOptions& options = {},
             const std::vector<Vec2>& start = {});

  // New targets for the handles of begin() (#handles, metres), then
  // `iterations` local/global steps. Throws base::Error on a size
  // mismatch or a non-finite target (the state is then unchanged).
  SpatialSolveStats solve(const std::vector<Vec2>& targets);

  // Snapback on release (eq. 4.8): if any edge ratio left [τ_min, τ_max],
  // lower the handles' weight and solve the QCQP so every edge is within
  // bounds. The deformation is then final.
  SnapbackStats release();

  // The snapback QCQP for the current state (the handles at the lowered
  // weight, rotations of the last local step).
  SnapbackProblem snapback_problem() const;

  const std::vector<Vec2>& deformed() const;    // #N mesh vertices, boundary first
  std::vector<Vec2> deformed_boundary() const;  // #m
  bool active() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace troupe::crowd
