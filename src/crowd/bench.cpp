#include "crowd/bench.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include "base/clock.h"
#include "base/error.h"
#include "base/stats.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/edit_session.h"
#include "crowd/import.h"
#include "crowd/laplacian_editor.h"
#include "crowd/polygon.h"
#include "crowd/selection.h"
#include "crowd/snapback_sdp.h"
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
    SpatialOptions snap = timed;
    snap.snapback_algorithm = o.snapback;
    for (int k = 0; k < n; ++k) {
      SpatialEditor ed;
      ed.begin(scene, mesh, binding, handles, snap);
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

double SnapbackCompareRow::admm_gap() const { return (admm_objective - lower_bound) / std::abs(lower_bound); }
double SnapbackCompareRow::sdp_gap() const { return (sdp_objective - lower_bound) / std::abs(lower_bound); }

namespace {

// A uniform number in [0, 1) from the generator's raw output (the standard
// distributions differ between libraries; the engine's output does not).
double uniform(std::mt19937& rng) { return static_cast<double>(rng()) / 4294967296.0; }

struct CompareScene {
  const char* name;
  Scene scene;
  std::vector<PointRef> points;  // every path point, to pick lasso centres from
};

CompareScene import_compare_scene(const std::string& data_dir, const char* name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(data_dir) / "crowd" / "ucy" / name;
  const fs::path obsmat = dir / "obsmat.txt";
  std::error_code ec;
  if (!fs::is_regular_file(obsmat, ec))
    throw base::Error("snapback compare: " + obsmat.string() + " not found (the shared data's crowd/ucy/" + name + ")");
  ImportOptions io;
  if (fs::is_regular_file(dir / "groups.txt", ec)) io.groups_path = (dir / "groups.txt").string();
  CompareScene c{name, import_trajectories(obsmat.string(), io), {}};
  for (int ch = 0; ch < static_cast<int>(c.scene.characters.size()); ++ch)
    for (int k = 0; k < static_cast<int>(c.scene.characters[ch].path.size()); ++k) c.points.push_back({ch, k});
  return c;
}

// The drag of problem `index` on a cage mesh: its handles (pins first) and
// their targets, `reach` times the base displacement.
struct Drag {
  const char* name;
  std::vector<SpatialHandle> handles;
  std::vector<Vec2> targets;
};

Drag make_drag(int index, const CageMesh& mesh, double u, double reach) {
  const int m = mesh.boundary_count;
  Vec2 centre{0, 0};
  for (int i = 0; i < m; ++i) centre = centre + (1.0 / m) * mesh.vertices[i];
  const auto vertex = [&](int i, Vec2 target, bool pinned) {
    return SpatialHandle{SpatialHandle::Kind::cage_vertex, i, {}, target, pinned};
  };
  const Vec2 v0 = mesh.vertices[0];
  Drag d{};
  switch (index % 3) {
    case 0: {  // stretch: vertex 0 pinned, the opposite one pulled outwards
      const int far = m / 2;
      const Vec2 far_v = mesh.vertices[far];
      const double size = norm(far_v - v0);
      const Vec2 out = (1.0 / std::max(1e-9, norm(far_v - centre))) * (far_v - centre);
      d.name = "stretch";
      d.handles = {vertex(0, v0, true), vertex(far, far_v, false)};
      d.targets = {v0, far_v + (reach * (0.15 + 0.2 * u) * size) * out};
      break;
    }
    case 1: {  // squeeze: vertices 0 and 1 pinned, the opposite one pushed towards them
      const int far = m / 2;
      const Vec2 far_v = mesh.vertices[far], v1 = mesh.vertices[1];
      const double f = std::min(0.95, reach * (0.45 + 0.15 * u));
      d.name = "squeeze";
      d.handles = {vertex(0, v0, true), vertex(1, v1, true), vertex(far, far_v, false)};
      d.targets = {v0, v1, far_v + f * (v0 - far_v)};
      break;
    }
    default: {  // shear: vertex 0 pinned, the quarter vertices pulled apart sideways
      const int a = m / 4, b = (3 * m) / 4;
      const Vec2 va = mesh.vertices[a], vb = mesh.vertices[b];
      const double size = norm(vb - va);
      const Vec2 along = (1.0 / std::max(1e-9, size)) * (vb - va), side{-along.y, along.x};
      const double s = reach * (0.12 + 0.12 * u) * size;
      d.name = "shear";
      d.handles = {vertex(0, v0, true), vertex(a, va, false), vertex(b, vb, false)};
      d.targets = {v0, va + s * side, vb - s * side};
      break;
    }
  }
  return d;
}

}  // namespace

SnapbackCompare bench_snapback_compare(const SnapbackCompareOptions& o, const std::function<void(int, int)>& progress) {
  if (o.problems < 1 || o.problems > 1000) throw base::Error("snapback compare: problems must be from 1 to 1000");
  if (o.repeats < 1 || o.repeats > 100) throw base::Error("snapback compare: repeats must be from 1 to 100");
  if (o.cage_vertices < 4 || o.cage_vertices > 100)
    throw base::Error("snapback compare: cage vertices must be from 4 to 100");
  SnapbackCompare out;
  out.tolerance = SnapbackSolveOptions{}.tolerance;
  const auto t_import = Clock::now();
  std::vector<CompareScene> scenes;
  for (const char* name : {"students03", "zara01"}) scenes.push_back(import_compare_scene(o.data_dir, name));
  out.import_s = ms_since(t_import) / 1000;

  std::mt19937 rng(20140621u);
  const int max_attempts = 50 * o.problems;
  for (int attempt = 0; attempt < max_attempts && static_cast<int>(out.rows.size()) < o.problems; ++attempt) {
    const int index = static_cast<int>(out.rows.size());
    const CompareScene& cs = scenes[static_cast<std::size_t>(index) % scenes.size()];
    const Scene& scene = cs.scene;
    // A square lasso of 5–10 m around a random path point.
    const PointRef at = cs.points[static_cast<std::size_t>(uniform(rng) * static_cast<double>(cs.points.size()))];
    const Vec2 q = scene.characters[at.character].path[at.index];
    const double half = 2.5 + 2.5 * uniform(rng), u = uniform(rng);
    const std::vector<Vec2> lasso{
        {q.x - half, q.y - half}, {q.x + half, q.y - half}, {q.x + half, q.y + half}, {q.x - half, q.y + half}};
    const std::vector<PointRef> inside = points_inside(scene, lasso, CageDomain::space);
    if (inside.size() < 500) continue;  // a realistic cage holds a part of the crowd
    CageShape shape;
    CageMesh mesh;
    try {
      shape = cage_around(scene, inside, CageDomain::space, {0.5, o.cage_vertices});
      if (static_cast<int>(shape.boundary.size()) != o.cage_vertices) continue;
      mesh = triangulate_cage(shape.boundary, TriangulateOptions{0});
    } catch (const base::Error&) {
      continue;
    }
    if (static_cast<int>(mesh.vertices.size()) <= mesh.boundary_count) continue;  // no interior vertex
    const CageBinding binding = bind_cage(
        scene,
        {CageDomain::space, std::vector<Vec2>(mesh.vertices.begin(), mesh.vertices.begin() + mesh.boundary_count)});
    // The drag, in 10 mouse moves; made longer until some edge leaves [0.5, 2].
    SpatialOptions so;
    so.measure_interactions = false;
    SpatialEditor ed;
    Drag drag{};
    SpatialSolveStats solved;
    bool out_of_bounds = false;
    for (const double reach : {1.0, 1.25, 1.5, 2.0}) {
      drag = make_drag(index, mesh, u, reach);
      ed.begin(scene, mesh, binding, drag.handles, so);
      constexpr int kMoves = 10;
      for (int k = 1; k <= kMoves; ++k) {
        std::vector<Vec2> t(drag.targets.size());
        for (std::size_t h = 0; h < t.size(); ++h)
          t[h] =
              drag.handles[h].target + (static_cast<double>(k) / kMoves) * (drag.targets[h] - drag.handles[h].target);
        solved = ed.solve(t);
      }
      const std::vector<double> ratios = edge_ratios(mesh, ed.deformed());
      out_of_bounds =
          std::any_of(ratios.begin(), ratios.end(), [&](double r) { return r < so.tau_min || r > so.tau_max; });
      if (out_of_bounds) break;
    }
    if (!out_of_bounds) continue;

    SnapbackCompareRow row;
    row.scene = cs.name;
    row.drag = drag.name;
    row.boundary_vertices = mesh.boundary_count;
    row.interior_vertices = static_cast<int>(mesh.vertices.size()) - mesh.boundary_count;
    row.edges = static_cast<int>(mesh.edges.size());
    row.enclosed_points = binding.enclosed();
    row.interactions = solved.interactions;
    const std::vector<double> ratios = edge_ratios(mesh, ed.deformed());
    row.min_ratio_before = *std::min_element(ratios.begin(), ratios.end());
    row.max_ratio_before = *std::max_element(ratios.begin(), ratios.end());
    row.violated_edges = static_cast<int>(
        std::count_if(ratios.begin(), ratios.end(), [&](double r) { return r < so.tau_min || r > so.tau_max; }));
    const SnapbackProblem problem = ed.snapback_problem();
    std::vector<double> x0;
    for (const Vec2& v : ed.deformed()) x0.push_back(v.x), x0.push_back(v.y);

    std::vector<double> admm_ms, sdp_ms;
    SnapbackSolution admm;
    SnapbackSdpSolution sdp;
    for (int r = 0; r < o.repeats; ++r) {
      auto t0 = Clock::now();
      admm = solve_snapback(problem, x0);
      admm_ms.push_back(ms_since(t0));
      t0 = Clock::now();
      sdp = solve_snapback_sdp(problem, x0);
      sdp_ms.push_back(ms_since(t0));
    }
    row.admm_ms = base::median(admm_ms);
    row.sdp_ms = base::median(sdp_ms);
    row.admm_objective = admm.objective;
    row.admm_violation = admm.max_violation;
    row.admm_iterations = admm.iterations;
    row.sdp_objective = sdp.objective;
    row.sdp_violation = sdp.max_violation;
    row.lower_bound = sdp.lower_bound;
    row.sdp_status = sdp.status;
    row.sdp_rounding = sdp.rounding;
    row.rank_one_ratio = sdp.rank_one_ratio;
    row.relaxed_violation = sdp.relaxed_violation;
    out.rows.push_back(row);
    if (progress) progress(static_cast<int>(out.rows.size()), o.problems);
  }
  if (static_cast<int>(out.rows.size()) < o.problems)
    throw base::Error("snapback compare: made only " + std::to_string(out.rows.size()) + " of " +
                      std::to_string(o.problems) + " problems with " + std::to_string(o.cage_vertices) +
                      "-vertex cages in " + std::to_string(max_attempts) + " attempts");
  return out;
}

}  // namespace troupe::crowd
