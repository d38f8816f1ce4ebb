// The temporal cage editor (thesis §4.4.2, eq. 4.10–4.11; docs/crowd.md).
//
// A time cage lives in the time-track plane (x = reference time, seconds;
// y = track row) and its vertices move only in time. The unknowns are the
// times û (#m) of its boundary vertices; an enclosed time-track point then
// moves to t̂_k = t_k + Σ_i γ_k μ_ki (û_i − u_i) (cage_binding.h). The
// editor minimises
//   E_D′ + w_c′²E_C′ + w_m′²E_M′ (+ ε‖û − û_prev‖², which keeps the system
//   positive definite whatever the constraints)
//   E_D′ keeps the time differences of consecutive boundary vertices,
//        û_{i+1} − û_i = h_i = u_{i+1} − u_i around the cage (Hû = h);
//   E_C′ handles: a boundary vertex û_k = f_k or a time-track point
//        t̂_k = f_k (through its coordinates);
//   E_M′ synchronisation, eq. 4.2 t^a_i = t^b_j + g, for every temporal
//        interaction with an enclosed point (a partner outside the cage is
//        a constant); with `exact_sync` also equalities of the QP, so they
//        hold exactly whatever the drag (dropped for the rest of the drag,
//        leaving E_M′, if they contradict each other or the bounds);
// subject to monotone time (eq. 4.11): for consecutive boundary vertices
// whose rest times differ by more than `flat_edge_s`,
//   ratio_min ≤ (û_{i+1} − û_i) / (u_{i+1} − u_i) ≤ ratio_max,
// and every step of an enclosed time track keeping at least
// `track_min_ratio` of its rest duration (rows added only for the steps
// that would otherwise shrink below it), so every track stays strictly
// increasing. The QP is solved by a dense dual active-set method
// (dense_qp.h); begin() assembles and factorizes, solve() re-solves for new
// targets, release() is the temporal snapback.
#pragma once

#include <memory>
#include <vector>

#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/scene.h"

namespace troupe::crowd {

struct TemporalHandle {
  enum class Kind { cage_vertex, track_point };
  Kind kind = Kind::cage_vertex;
  int vertex = -1;    // cage_vertex: a boundary vertex index (0 ≤ vertex < #m)
  PointRef point;     // track_point: an enclosed time-track point
  double target = 0;  // the time it should be at, seconds
  friend bool operator==(const TemporalHandle&, const TemporalHandle&) = default;
};

struct TemporalOptions {
  double wc = 100, wm = 20;               // eq. 4.10 weights w_c′, w_m′ (as in space)
  double ratio_min = 0.3, ratio_max = 3;  // eq. 4.11 bounds on boundary time ratios
  double track_min_ratio = 0.1;           // an enclosed track step keeps ≥ this fraction of its rest duration
  double flat_edge_s = -1;             // boundary edges spanning less time are not ratio-bounded; < 0 = one scene frame
  double snapback_handle_weight = 10;  // the handles' w_c′ during snapback
  bool exact_sync = true;              // synchronisations as QP equalities, not only E_M′
};

struct TemporalSolveStats {
  double energy = 0;                    // E_D′ at the result (s²)
  double handle_residual_s = 0;         // max |handle − target|
  double sync_residual_s = 0;           // max |t̂^a_i − t̂^b_j − g| over the cage's synchronisations
  int interactions = 0;                 // synchronisations with an enclosed point
  bool exact_sync = false;              // they were solved as equalities (TemporalOptions::exact_sync)
  int active_constraints = 0;           // inequalities met with equality at the result
  int ratio_rows = 0;                   // boundary-ratio inequalities (2 per bounded edge)
  int track_rows = 0;                   // track-step inequalities added so far in this drag
  double min_ratio = 1, max_ratio = 1;  // over the bounded boundary edges
  double min_track_ratio = 1;  // smallest (t̂_{k+1} − t̂_k)/(t_{k+1} − t_k) over the enclosed tracks' steps
};

struct TemporalSnapbackStats {
  bool needed = false;  // the drag pressed against a monotonicity bound
  int active_before = 0;
  double min_ratio_before = 1, max_ratio_before = 1;
  TemporalSolveStats after;  // the state after release (== the drag's when not needed)
};

class TemporalEditor {
 public:
  TemporalEditor();
  ~TemporalEditor();
  TemporalEditor(TemporalEditor&&) noexcept;
  TemporalEditor& operator=(TemporalEditor&&) noexcept;

  // Precompute for one time cage and constraint set. `binding` must be a
  // time cage bound to `scene` (its rest = the mesh's boundary); `start`
  // (#m boundary times, optional) is where the boundary vertices are now
  // (default: rest) — the scene's tracks must then be the binding's
  // displaced by it. The editor reads `binding` until the next begin(), so
  // it must outlive the drag. Throws base::Error for a space cage, a mismatching
  // mesh, no handle, a handle on a vertex that is not a boundary vertex or
  // on a point the cage does not enclose, a non-finite target or option, or
  // ratio bounds not 0 < ratio_min ≤ 1 ≤ ratio_max; the editor is then
  // unchanged.
  void begin(const Scene& scene, const CageMesh& mesh, const CageBinding& binding,
             const std::vector<TemporalHandle>& handles, const TemporalOptions& options = {},
             const std::vector<double>& start = {});

  // New targets for the handles of begin() (#handles, seconds). Throws
  // base::Error on a size mismatch or a non-finite target (the state is
  // then unchanged).
  TemporalSolveStats solve(const std::vector<double>& targets);

  // Temporal snapback (eq. 4.11): when the last solve pressed against a
  // monotonicity bound, lower the handles' weight to
  // snapback_handle_weight and re-solve with the inequalities. The
  // deformation is then final.
  TemporalSnapbackStats release();

  // The boundary times û (#m, seconds).
  const std::vector<double>& times() const;
  // The boundary vertices in the time-track plane (#m; x = û, y = row).
  std::vector<Vec2> deformed_boundary() const;
  // All mesh vertices (#N, boundary first); interior ones follow the
  // boundary through their mean value coordinates.
  std::vector<Vec2> deformed() const;
  // The time shift of every enclosed point (#E, binding order) in x, 0 in
  // y: ready for apply_cage_displacements.
  std::vector<Vec2> displacements() const;
  bool active() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace troupe::crowd
