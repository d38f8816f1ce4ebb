// The crowd engine's measurements (`troupe crowd bench`): thesis table 4.2,
// the cage editor against the Laplacian baseline on the four generated
// scene sizes, the fig. 4.8 collision-avoidance scene, and the two snapback
// solvers (ADMM and the SDP relaxation by CSDP) on cages over real crowds.
// Times are
// wall-clock milliseconds (seconds where the name says so), each the mean of
// `repeats` measurements; the caller prints them.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <functional>
#include <string>
#include <vector>

#include "crowd/collision_avoidance.h"
#include "crowd/edit_ops.h"
#include "crowd/generate.h"
#include "crowd/snapback.h"

namespace troupe::crowd {

// The scenes of table 4.2, smallest first.
inline constexpr std::array<GeneratedKind, 4> kTable42Scenes{GeneratedKind::table_4_2_a, GeneratedKind::table_4_2_b,
                                                             GeneratedKind::table_4_2_c, GeneratedKind::table_4_2_d};

struct CageBenchOptions {
  int repeats = 20;  // mouse moves (and snapback releases) averaged per figure; below 1 counts as 1
  int threads = 0;   // threads for the path update (0 = all cores)
  SnapbackAlgorithm snapback = SnapbackAlgorithm::admm;  // the solver the snapback figure times
};

// One row of table 4.2: one cage of the thesis's size around the whole
// crowd, a 2 m drag of its far vertex with vertex 0 pinned.
struct CageBenchRow {
  int characters = 0;
  long long path_points = 0;
  int cage_vertices = 0;          // boundary vertices of the triangulated cage
  double solve_ms = 0;            // the local/global iterations of one mouse move
  double multiply_ms = 0;         // the path update p̂ = Λ·v̂ on `threads` threads
  double multiply_1t_ms = 0;      // the same on one thread
  double snapback_ms = 0;         // the release after a drag stretching edges beyond 2×
  double laplacian_ms = 0;        // the baseline's update, its factorization reused
  double laplacian_setup_ms = 0;  // the baseline's assembly and factorization at a drag start
  double precompute_ms = 0;       // the cage editor's factorization at a drag start
  double bind_ms = 0;             // the cage's triangulation and the enclosed points' coordinates (once per cage)
  int snapback_violations = 0;    // edges beyond the ratio bounds before snapback (the drag broke them)
  double snapback_max_ratio = 0;  // the largest edge ratio after snapback

  // Our update per mouse move (solve + multiply), ms.
  double update_ms() const { return solve_ms + multiply_ms; }
  // The baseline re-solving its whole system (setup + update), ms: the
  // thesis's framing (its Laplacian times are whole solves).
  double laplacian_full_ms() const { return laplacian_setup_ms + laplacian_ms; }
  // Per mouse move, both reusing their factorization: the like-for-like ratio.
  double speedup_per_move() const { return laplacian_ms / update_ms(); }
  // A whole drag of n mouse moves from nothing, ms: the cage bound and
  // factorized, then n updates; against the baseline assembled and
  // factorized, then n updates.
  double cage_drag_ms(int n) const { return bind_ms + precompute_ms + n * update_ms(); }
  double laplacian_drag_ms(int n) const { return laplacian_setup_ms + n * laplacian_ms; }
};

// Generates the scene of `kind` and measures its row. Throws base::Error
// when the path update refuses its inputs.
CageBenchRow bench_cage_editor(GeneratedKind kind, const CageBenchOptions& options);

// The fig. 4.8 scene (100 characters crossing from four directions) resolved
// with the default collision options.
struct CollisionBench {
  int characters = 0;
  double radius_m = 0;  // the characters' radius
  CollisionStats stats;
};
CollisionBench bench_collisions();

// A scene script (edit_ops.h; the thesis's Small Town, examples/crowd/)
// run op by op from an empty scene at `fps` through an edit session, each
// op timed.
struct SceneOpTime {
  std::string name;    // op_name
  long line = 0;       // in the script
  double ms = 0;       // wall-clock time of EditSession::apply
  int characters = 0;  // in the scene after it
  long long frames = 0;
};
struct SceneScriptBench {
  int characters = 0;
  long long frames = 0;  // total animation frames of all characters (Σ path points)
  int cages = 0, obstacles = 0;
  double total_ms = 0;
  std::vector<SceneOpTime> ops;
  Scene scene;  // the scene the script built
};
// `progress` (optional) is called after every op with (ops done, ops in all).
// Throws base::Error naming the op and its line when an op fails.
SceneScriptBench bench_scene_script(const std::vector<ScriptOp>& ops, double fps, int threads = 0,
                                    const std::function<void(std::size_t, std::size_t)>& progress = {});

// Snapback, ADMM against the thesis's SDP relaxation (snapback_sdp.h), on
// realistic problems: cages of `cage_vertices` boundary vertices (the
// editor's margin, 0.5 m) around a square lasso of 5–10 m over the real
// crowds students03 and zara01 (imported as `troupe crowd import` does,
// with their groups' interactions), triangulated with the automatic grid
// of interior vertices, and dragged in 10 mouse moves far enough that edges
// leave [0.5, 2]: a vertex pulled out (stretch), pushed towards a pinned
// one (squeeze), or two vertices pulled apart sideways (shear), in turn.
// Both solvers get the same problem (SpatialEditor::snapback_problem) and
// start; deterministic but for the times.
struct SnapbackCompareOptions {
  std::string data_dir;    // the data folder with crowd/ucy/students03 and crowd/ucy/zara01
  int problems = 20;       // 1 to 1000
  int repeats = 3;         // solves per solver and problem, the median time kept (1 to 100)
  int cage_vertices = 40;  // boundary vertices of each cage (4 to 100)
};

struct SnapbackCompareRow {
  std::string scene;  // "students03" or "zara01"
  std::string drag;   // "stretch", "squeeze" or "shear"
  int boundary_vertices = 0, interior_vertices = 0, edges = 0;
  int enclosed_points = 0, interactions = 0;
  int violated_edges = 0;  // outside [0.5, 2] before snapback
  double min_ratio_before = 1, max_ratio_before = 1;
  double admm_objective = 0, sdp_objective = 0;  // eq. 4.8a at each result
  double lower_bound = 0;                        // the relaxation's (NaN when CSDP stopped short)
  double admm_violation = 0, sdp_violation = 0;  // max relative violation of a length bound
  double admm_ms = 0, sdp_ms = 0;                // median of the repeats, the solver alone
  int admm_iterations = 0;
  int sdp_status = 0;            // CSDP's return code
  std::string sdp_rounding;      // the candidate the SDP solver kept
  double rank_one_ratio = 0;     // λ₂/λ₁ of the relaxation's Y (0: tight)
  double relaxed_violation = 0;  // Y's last column's violation before the feasibility pass
  double admm_gap() const;       // (ADMM − bound) / |bound|
  double sdp_gap() const;        // (SDP − bound) / |bound|
};

struct SnapbackCompare {
  std::vector<SnapbackCompareRow> rows;
  double import_s = 0;   // importing the two scenes
  double tolerance = 0;  // the bound violation both solvers accept (relative)
};

// Throws base::Error for bad options, a data folder without the two
// scenes, or when no cage of the size can be made. `progress(done, total)`
// is called after each problem.
SnapbackCompare bench_snapback_compare(const SnapbackCompareOptions& options,
                                       const std::function<void(int, int)>& progress = {});

}  // namespace troupe::crowd
