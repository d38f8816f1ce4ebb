// An editing session on a scene: applies edit ops
// (edit_ops.h) — the same calls an interactive editor makes — keeps the
// history of ops and an undo/redo stack of whole scenes. Deterministic:
// replaying the same ops on the same scene gives the same scene bit for
// bit. An op that fails throws base::Error and leaves the scene as it
// was before the op.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "crowd/edit_ops.h"
#include "crowd/scene.h"
#include "crowd/snapback.h"

namespace troupe::crowd {

struct SessionOptions {
  double padding = -1;     // cage padding depth (cage_binding.h BindOptions): < 0 = the thesis's half path length
  int history_limit = 64;  // undo states kept …
  double history_bytes = 1.0 * (1 << 30);  // … and no more than fit in this many bytes (at least one to undo)
  int threads = 0;                         // for the path update p̂ = Λ·v̂ (0 = all cores)
  bool measure_moves = true;  // eq. 4.1 residual after every "move" (an editor may leave it to the release)
  // How a space drag's release solves snapback (eq. 4.8): ADMM, or the
  // thesis's SDP relaxation by CSDP (crowd/snapback_sdp.h).
  SnapbackAlgorithm snapback = SnapbackAlgorithm::admm;
};

// What one op did, for the command line's report and for tests.
struct OpReport {
  std::string op;              // op_name
  double ms = 0;               // wall-clock time of the op
  int cages = 0;               // cages in the scene after it
  long long moved_points = 0;  // path points (or time-track points) the op changed
  // drags
  bool time = false;  // the drag (or move) is on a time cage
  int enclosed_points = 0;
  int cage_vertices = 0;
  int interactions = 0;                  // interactions inside the cage
  double interaction_residual_m = 0;     // max eq. 4.1 residual after the op (drags in space, collision resolution)
  double partner_distance_change_m = 0;  // max change of an interacting pair's distance (collision resolution)
  double handle_residual = 0;            // max handle residual (metres or seconds)
  double sync_residual_s = 0;            // max eq. 4.2 residual (time drags)
  double solve_ms = 0;                   // mean per mouse move: local/global solve …
  double multiply_ms = 0;                // … and path update p̂ = Λ·v̂
  bool snapback = false;                 // snapback ran at release
  int violated_edges = 0;                // edges outside the ratio bounds before it
  double min_ratio = 1, max_ratio = 1;   // edge (space) or time (time) ratios after the op
  double snapback_ms = 0;
  // A space snapback: the algorithm that ran ("admm" or "sdp"; "" when none
  // ran or the drag was in time, whose snapback is the temporal QP), eq.
  // 4.8a at its result and, for sdp, the relaxation's lower bound (else NaN).
  std::string snapback_algorithm;
  double snapback_objective = 0;
  double snapback_lower_bound = std::numeric_limits<double>::quiet_NaN();
  // collision resolution
  long long collisions_before = 0, collisions_after = 0;
  double mean_deviation_m = 0;
  // clip operations
  int clipboard_characters = 0;  // copy: characters on the clipboard (paste: pasted)
  int characters_added = 0;      // paste, duplicate_with_variation
  int characters_removed = 0;    // stitch: the starts joined to their ends
  int stitched_pairs = 0;
  int interactions_removed = 0;         // untie
  int slowed_characters = 0;            // slow_region
  double transition_max_speed_m_s = 0;  // stitch: fastest walk across a transition
  std::string note;                     // e.g. "drag open: release to finish"
};

class EditSession {
 public:
  explicit EditSession(Scene scene, SessionOptions options = {});
  ~EditSession();
  EditSession(EditSession&&) noexcept;
  EditSession& operator=(EditSession&&) noexcept;

  // Applies one op. Throws base::Error naming the problem (bad cage
  // index, unknown character, empty selection, non-finite result, …); the
  // scene is then unchanged.
  OpReport apply(const EditOp& op);

  const Scene& scene() const;
  // The ops applied so far, in order (undo and redo included): replaying
  // them on the initial scene reproduces scene().
  const std::vector<EditOp>& history() const;
  bool can_undo() const;
  bool can_redo() const;
  bool drag_open() const;
  // What "copy" put on the clipboard (empty before any copy).
  const GroupClip& clipboard() const;
  // The pins of the current state: (cage index, where), in the order made.
  std::vector<std::pair<int, HandleSpec>> pins() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace troupe::crowd
