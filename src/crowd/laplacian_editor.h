// The Laplacian curve editing baseline (Kim et al. 2009, "Synchronized
// multi-character motion editing"; thesis table 4.2, last column): one
// sparse linear system over every path point of every character in the
// scene plus the spatial interactions, solved on every drag. It is what the
// cage editor is compared against, behind the same drag interface.
//
// Unknowns: all path points p̂ of all characters (#P by 2, metres), solved as
// displacements from the scene at begin_drag. Energy, two steps per update
// (docs/crowd.md, "Laplacian baseline"):
//
//   step 1 (similarity-invariant shape, eq. of Kim et al.):
//     Σ_paths Σ_i ‖p̂_i − (p̂_{i−1}+p̂_{i+1})/2 − (a_i·t̂_i + b_i·R90·t̂_i)‖²
//     + w_m² Σ_interactions ‖eq. 4.1 residual‖² + w_c² Σ_handles ‖p̂_k − q_k‖²
//   with t̂_i = p̂_{i+1} − p̂_{i−1} and (a_i, b_i) measured on the path at
//   begin_drag, so every row is linear in p̂;
//   step 2 (scale compensation): Σ_edges ‖(p̂_{k+1} − p̂_k) − R_k·e_k‖² + the
//   same interaction and handle terms, e_k = p_{k+1} − p_k at begin_drag and
//   R_k the rotation of that edge in the step 1 result.
// Where a character stands (nearly) still (a frame under 1 mm) its row keeps
// δ_i in the world frame instead, and an interaction row whose offsets
// exceed 100 tangents (a partner nearly standing) is down-weighted.
//
// Both system matrices depend only on the scene and the handle set, never on
// the targets: begin_drag assembles and factorizes both (sparse LDLᵀ), each
// drag update is two pairs of triangular solves plus O(#P) work. Nothing is
// re-factorized while the handle set stays the same.
//
// Characters are tied into groups by their spatial interactions (eq. 4.1
// both ways fixes their relative position, rotation and scale). The shape
// energy is invariant to a similarity (a translation, where a character
// stands still) of a group, so a group with fewer than two handle points
// gets gauge handles on all its points: with no handle they stay where they
// are, with one they follow its translation. That is an exact minimizer of
// the energy (the group is left in place or translated rigidly by its one
// handle), so the answer is the same while the system stays definite and
// far better conditioned (a long path held at two points only is close to
// singular in double precision: its softest bend costs ~(π/#F)⁴).
#pragma once

#include <memory>
#include <vector>

#include "crowd/scene.h"

namespace troupe::crowd {

// A handle: a path point and where it should be (metres; a soft
// constraint with weight w_c). A pinned point is a handle whose target is
// where the point is. As in the cage editor (spatial_editor.h), drag()
// gives every handle a new target.
struct LaplacianHandle {
  PointRef point;
  Vec2 target;
  friend bool operator==(const LaplacianHandle&, const LaplacianHandle&) = default;
};

struct LaplacianWeights {
  double handle = 100;      // w_c (squared in the energy)
  double interaction = 20;  // w_m (squared in the energy)
};

// What begin_drag did and how long it took (milliseconds, wall clock).
struct LaplacianSetup {
  double assemble_ms = 0;         // validation, Laplacian coordinates, both normal matrices and constant parts
  double factorize_ms = 0;        // ordering (AMD) and numeric LDLᵀ of both matrices
  long long unknowns = 0;         // 2·#P
  long long matrix_nonzeros = 0;  // stored lower-triangle entries of the step 1 matrix
  long long factor_nonzeros = 0;  // entries of both factors L
  int groups = 0;                 // characters tied together by interactions
  int gauge_handles = 0;          // points held by groups with fewer than two handle points
};

// One drag update (milliseconds, metres).
struct LaplacianDragResult {
  double solve_ms = 0;                    // right-hand sides, step 1 solve, rotations, step 2 solve
  double total_ms = 0;                    // solve_ms plus the residual measurements and writing the paths
  double max_handle_error_m = 0;          // max ‖p̂_k − q_k‖ over the handles
  double max_interaction_residual_m = 0;  // max eq. 4.1 residual (both forms) over the interactions
  double max_edge_length_change = 0;      // max |‖ê‖/‖e‖ − 1| over the edges of at least 1 mm
};

struct LaplacianSystem;  // the assembled and factorized systems of one drag (laplacian_editor.cpp)

class LaplacianEditor {
 public:
  explicit LaplacianEditor(LaplacianWeights weights = {});
  ~LaplacianEditor();
  LaplacianEditor(LaplacianEditor&&) noexcept;
  LaplacianEditor& operator=(LaplacianEditor&&) noexcept;
  LaplacianEditor(const LaplacianEditor&) = delete;
  LaplacianEditor& operator=(const LaplacianEditor&) = delete;

  // Assembles and factorizes the two systems for this scene and handle set
  // (the scene is copied as needed; it may change or die afterwards; the
  // handles' targets are only checked here, drag() solves). Throws
  // base::Error for an invalid scene (validate()), a handle naming a
  // character or point that does not exist, the same point twice, a
  // non-finite target, or a system that is numerically singular (e.g. two
  // handles at the same place on one path); the editor then keeps its
  // previous drag, if any.
  LaplacianSetup begin_drag(const Scene& scene, const std::vector<LaplacianHandle>& handles);

  // Solves for new targets of the handles of begin_drag (#handles, in their
  // order, metres) and writes the new paths into `out`, which must have the
  // characters and path sizes of the begin_drag scene (only the paths are
  // written). Throws base::Error
  // without touching `out` when no drag was begun, the number of targets is
  // wrong, a target is not finite, `out` has another shape or the solution
  // is not finite.
  LaplacianDragResult drag(const std::vector<Vec2>& targets, Scene& out);

  bool dragging() const;
  const LaplacianSetup& setup() const;  // of the current drag (zeros when none)

 private:
  LaplacianWeights weights_;
  std::unique_ptr<LaplacianSystem> state_;
};

}  // namespace troupe::crowd
