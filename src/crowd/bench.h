// The crowd engine's measurements (`troupe crowd bench`): thesis table 4.2,
// the cage editor against the Laplacian baseline on the four generated
// scene sizes, and the fig. 4.8 collision-avoidance scene. Times are
// wall-clock milliseconds (seconds where the name says so), each the mean of
// `repeats` measurements; the caller prints them.
#pragma once

#include <array>

#include <functional>
#include <string>
#include <vector>

#include "crowd/collision_avoidance.h"
#include "crowd/edit_ops.h"
#include "crowd/generate.h"

namespace troupe::crowd {

// The scenes of table 4.2, smallest first.
inline constexpr std::array<GeneratedKind, 4> kTable42Scenes{GeneratedKind::table_4_2_a, GeneratedKind::table_4_2_b,
                                                             GeneratedKind::table_4_2_c, GeneratedKind::table_4_2_d};

struct CageBenchOptions {
  int repeats = 20;  // mouse moves (and snapback releases) averaged per figure; below 1 counts as 1
  int threads = 0;   // threads for the path update (0 = all cores)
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
  int snapback_violations = 0;    // edges still beyond the ratio after snapback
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

}  // namespace troupe::crowd
