#include "crowd/bench.h"

#include <algorithm>
#include <vector>

#include "base/clock.h"
#include "base/error.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/edit_session.h"
#include "crowd/laplacian_editor.h"
#include "crowd/polygon.h"
#include "crowd/selection.h"
#include "crowd/spatial_editor.h"

namespace troupe::crowd {
namespace {

using base::Clock;
using base::ms_since;

// The thesis's cage sizes for the four scenes.
int thesis_cage_vertices(GeneratedKind k) {
  switch (k) {
    case GeneratedKind::table_4_2_a:
    case GeneratedKind::table_4_2_b:
      return 15;
    case GeneratedKind::table_4_2_c:
      return 30;
    default:
      return 40;
  }
}

}  // namespace

CageBenchRow bench_cage_editor(GeneratedKind kind, const CageBenchOptions& o) {
  const Scene scene = generate_scene(kind);
  CageBenchRow row;
  row.characters = static_cast<int>(scene.characters.size());
  row.path_points = scene.path_points();
  // One cage around the whole crowd, of the thesis's size.
  std::vector<PointRef> all;
  for (int c = 0; c < row.characters; ++c)
    for (int k = 0; k < static_cast<int>(scene.characters[c].path.size()); ++k) all.push_back({c, k});
  const CageShape shape = cage_around(scene, all, CageDomain::space, {2.0, thesis_cage_vertices(kind)});
  const auto bind_start = Clock::now();  // the cage's own setup: triangulation and coordinates
  const CageMesh mesh = triangulate_cage(shape.boundary);
  const CageBinding binding = bind_cage(
      scene,
      {CageDomain::space, mesh.vertices.size() > 0
                              ? std::vector<Vec2>(mesh.vertices.begin(), mesh.vertices.begin() + mesh.boundary_count)
                              : shape.boundary});
  row.bind_ms = ms_since(bind_start);
  const int m = mesh.boundary_count;
  row.cage_vertices = m;
  // The drag: pin vertex 0, pull the opposite vertex away from the centre.
  const int far = m / 2;
  Vec2 centre{0, 0};
  for (int i = 0; i < m; ++i) centre = centre + (1.0 / m) * mesh.vertices[i];
  Vec2 out = mesh.vertices[far] - centre;
  out = (1.0 / std::max(1e-9, norm(out))) * out;
  const std::vector<SpatialHandle> handles{{SpatialHandle::Kind::cage_vertex, 0, {}, mesh.vertices[0], true},
                                           {SpatialHandle::Kind::cage_vertex, far, {}, mesh.vertices[far], false}};
  std::vector<Vec2> disp(binding.points.size());
  const int n = std::max(1, o.repeats);
  SpatialOptions timed;
  timed.measure = false;  // the solve alone; residuals are diagnostics
  {
    SpatialEditor ed;
    auto t0 = Clock::now();
    ed.begin(scene, mesh, binding, handles, timed);
    row.precompute_ms = ms_since(t0);
    double solve = 0, mult = 0;
    for (int k = 1; k <= n; ++k) {  // n mouse moves of a 2 m drag
      const Vec2 target = mesh.vertices[far] + (2.0 * k / n) * out;
      t0 = Clock::now();
      ed.solve({mesh.vertices[0], target});
      solve += ms_since(t0);
      const auto v = ed.deformed_boundary();
      t0 = Clock::now();
      if (!CageDeformJob{&binding, v, disp, o.threads, {}}.Run()) throw base::Error("crowd bench: path update refused");
      mult += ms_since(t0);
    }
    row.solve_ms = solve / n;
    row.multiply_ms = mult / n;
    // The same path update on one thread, for the ratio.
    const auto v = ed.deformed_boundary();
    mult = 0;
    for (int k = 0; k < n; ++k) {
      t0 = Clock::now();
      if (!CageDeformJob{&binding, v, disp, 1, {}}.Run()) throw base::Error("crowd bench: path update refused");
      mult += ms_since(t0);
    }
    row.multiply_1t_ms = mult / n;
  }
  {
    // Snapback: a drag far enough to stretch edges beyond 2×, then release.
    double total = 0;
    const double size = norm(mesh.vertices[far] - mesh.vertices[0]);
    for (int k = 0; k < n; ++k) {
      SpatialEditor ed;
      ed.begin(scene, mesh, binding, handles, timed);
      ed.solve({mesh.vertices[0], mesh.vertices[far] + (3.0 * size) * out});
      const auto t0 = Clock::now();
      const SnapbackStats st = ed.release();
      total += ms_since(t0);
      row.snapback_violations = st.violated_edges;
      row.snapback_max_ratio = st.max_ratio_after;
    }
    row.snapback_ms = total / n;
  }
  {
    // The Laplacian baseline on the same drag: the path points nearest the
    // two cage vertices as its handles.
    const auto nearest = [&](Vec2 q) {
      PointRef best{};
      double d = 1e300;
      for (const PointRef& p : all) {
        const double e = norm(scene.characters[p.character].path[p.index] - q);
        if (e < d) d = e, best = p;
      }
      return best;
    };
    const PointRef a = nearest(mesh.vertices[0]), b = nearest(mesh.vertices[far]);
    const Vec2 pa = scene.characters[a.character].path[a.index], pb = scene.characters[b.character].path[b.index];
    LaplacianEditor lap;
    const LaplacianSetup setup = lap.begin_drag(scene, {{a, pa}, {b, pb}});
    row.laplacian_setup_ms = setup.assemble_ms + setup.factorize_ms;
    Scene outscene = scene;
    double total = 0;
    for (int k = 1; k <= n; ++k) {
      const auto t0 = Clock::now();
      lap.drag({pa, pb + (2.0 * k / n) * out}, outscene);
      total += ms_since(t0);
    }
    row.laplacian_ms = total / n;
  }
  return row;
}

CollisionBench bench_collisions() {
  Scene scene = generate_scene(GeneratedKind::crossing);
  const CollisionOptions co;
  CollisionBench b;
  b.stats = resolve_collisions(scene, co);
  b.characters = static_cast<int>(scene.characters.size());
  b.radius_m = co.radius;
  return b;
}

SceneScriptBench bench_scene_script(const std::vector<ScriptOp>& ops, double fps, int threads,
                                    const std::function<void(std::size_t, std::size_t)>& progress) {
  Scene empty;
  empty.fps = fps;
  SessionOptions so;
  so.threads = threads;
  EditSession session(std::move(empty), so);
  SceneScriptBench b;
  const auto all = Clock::now();
  for (std::size_t n = 0; n < ops.size(); ++n) {
    const auto t0 = Clock::now();
    try {
      session.apply(ops[n].op);
    } catch (const base::Error& e) {
      throw base::Error("op " + std::to_string(n) + " (" + op_name(ops[n].op) + ", line " +
                        std::to_string(ops[n].line) + "): " + e.what());
    }
    const Scene& s = session.scene();
    b.ops.push_back(
        {op_name(ops[n].op), ops[n].line, ms_since(t0), static_cast<int>(s.characters.size()), s.path_points()});
    if (progress) progress(n + 1, ops.size());
  }
  b.total_ms = ms_since(all);
  b.scene = session.scene();
  b.characters = static_cast<int>(b.scene.characters.size());
  b.frames = b.scene.path_points();
  b.cages = static_cast<int>(b.scene.cages.size());
  b.obstacles = static_cast<int>(b.scene.obstacles.size());
  return b;
}

}  // namespace troupe::crowd
