// troupe crowd bench: thesis table 4.2 (solve, multiply, snapback and the
// Laplacian baseline on the four generated scene sizes) and, with
// --collisions, the fig. 4.8 collision-avoidance scene.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "base/clock.h"
#include "app/cli_checks.h"
#include "app/commands.h"
#include "crowd/cage.h"
#include "crowd/cage_binding.h"
#include "crowd/collision.h"
#include "crowd/collision_avoidance.h"
#include "crowd/generate.h"
#include "crowd/laplacian_editor.h"
#include "crowd/polygon.h"
#include "crowd/selection.h"
#include "crowd/spatial_editor.h"

namespace troupe::app {
namespace {

using base::Clock;
using base::ms_since;

struct BenchCliOptions {
  bool json = false, collisions = false;
  int repeats = 20;
  int threads = 0;
};

struct Row {
  int characters = 0;
  long long path_points = 0;
  int cage_vertices = 0;
  double solve_ms = 0, multiply_ms = 0, multiply_1t_ms = 0, snapback_ms = 0, laplacian_ms = 0, laplacian_setup_ms = 0,
         precompute_ms = 0;
  int snapback_violations = 0;
  double snapback_max_ratio = 0;
};

// The thesis's cage sizes for the four scenes.
int thesis_cage_vertices(crowd::GeneratedKind k) {
  switch (k) {
    case crowd::GeneratedKind::table_4_2_a:
    case crowd::GeneratedKind::table_4_2_b: return 15;
    case crowd::GeneratedKind::table_4_2_c: return 30;
    default: return 40;
  }
}

Row bench_scene(crowd::GeneratedKind kind, const BenchCliOptions& o) {
  using namespace crowd;
  const Scene scene = generate_scene(kind);
  Row row;
  row.characters = static_cast<int>(scene.characters.size());
  row.path_points = scene.path_points();
  // One cage around the whole crowd, of the thesis's size.
  std::vector<PointRef> all;
  for (int c = 0; c < row.characters; ++c)
    for (int k = 0; k < static_cast<int>(scene.characters[c].path.size()); ++k) all.push_back({c, k});
  const CageShape shape = cage_around(scene, all, CageDomain::space, {2.0, thesis_cage_vertices(kind)});
  const CageMesh mesh = triangulate_cage(shape.boundary);
  const CageBinding binding = bind_cage(scene, {CageDomain::space, mesh.vertices.size() > 0
                                                                       ? std::vector<Vec2>(mesh.vertices.begin(), mesh.vertices.begin() + mesh.boundary_count)
                                                                       : shape.boundary});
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
      CageDeformJob{&binding, v.data(), disp.data(), o.threads}.Run();
      mult += ms_since(t0);
    }
    row.solve_ms = solve / n;
    row.multiply_ms = mult / n;
    // The same path update on one thread, for the ratio.
    const auto v = ed.deformed_boundary();
    mult = 0;
    for (int k = 0; k < n; ++k) {
      t0 = Clock::now();
      CageDeformJob{&binding, v.data(), disp.data(), 1}.Run();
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

void run_table(const BenchCliOptions& o) {
  using crowd::GeneratedKind;
  std::vector<Row> rows;
  for (GeneratedKind k : {GeneratedKind::table_4_2_a, GeneratedKind::table_4_2_b, GeneratedKind::table_4_2_c,
                          GeneratedKind::table_4_2_d}) {
    if (!o.json) fmt::print(stderr, "bench: {} ...\n", crowd::generated_kind_name(k));
    rows.push_back(bench_scene(k, o));
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const Row& r : rows)
      j.push_back({{"characters", r.characters},
                   {"path_points", r.path_points},
                   {"cage_vertices", r.cage_vertices},
                   {"solve_ms", r.solve_ms},
                   {"multiply_ms", r.multiply_ms},
                   {"multiply_one_thread_ms", r.multiply_1t_ms},
                   {"snapback_ms", r.snapback_ms},
                   {"laplacian_ms", r.laplacian_ms},
                   {"laplacian_setup_ms", r.laplacian_setup_ms},
                   {"laplacian_full_ms", r.laplacian_setup_ms + r.laplacian_ms},
                   {"precompute_ms", r.precompute_ms},
                   {"speedup_vs_laplacian", r.laplacian_ms / (r.solve_ms + r.multiply_ms)},
                   {"speedup_vs_laplacian_full", (r.laplacian_setup_ms + r.laplacian_ms) / (r.solve_ms + r.multiply_ms)},
                   {"snapback_violated_edges", r.snapback_violations},
                   {"snapback_max_ratio", r.snapback_max_ratio}});
    fmt::print("{}\n", nlohmann::json{{"repeats", o.repeats}, {"rows", j}}.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("thesis table 4.2 (each figure the mean of {}; ms per mouse move unless said)\n", o.repeats);
  fmt::print("{:>6} {:>9} {:>5} {:>7} {:>9} {:>9} {:>9} {:>10} {:>8} {:>11} {:>8} {:>9}\n", "chars", "path pts", "cage",
             "solve", "multiply", "(1 thr.)", "snapback", "Laplacian", "speedup", "Lap. + fact", "speedup", "precomp.");
  for (const Row& r : rows) {
    const double update = r.solve_ms + r.multiply_ms, full = r.laplacian_setup_ms + r.laplacian_ms;
    fmt::print("{:>6} {:>9} {:>5} {:>7.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>10.3f} {:>7.1f}x {:>11.1f} {:>7.0f}x {:>9.1f}\n",
               r.characters, r.path_points, r.cage_vertices, r.solve_ms, r.multiply_ms, r.multiply_1t_ms, r.snapback_ms,
               r.laplacian_ms, r.laplacian_ms / update, full, full / update, r.precompute_ms);
  }
  fmt::print(
      "solve: the local/global iterations of one mouse move; multiply: the path update p̂ = Λ·v̂ (all threads, then one);\n"
      "Laplacian: the baseline's update with its factorization reused; Lap. + fact: with the assembly and\n"
      "factorization of its system (what re-solving the whole system costs); speedup: over our update\n"
      "(solve + multiply); precomp.: the cage editor's factorization at a drag start.\n"
      "Thesis (i7 2014), 600 characters: solve 3, multiply 42, snapback 621, Laplacian 7,324 ms.\n");
}

void run_collisions(const BenchCliOptions& o) {
  using namespace crowd;
  Scene scene = generate_scene(GeneratedKind::crossing);
  CollisionOptions co;
  const CollisionStats st = resolve_collisions(scene, co);
  if (o.json) {
    fmt::print("{}\n", nlohmann::json{{"scene", "crossing"},
                                      {"characters", scene.characters.size()},
                                      {"seconds", st.seconds},
                                      {"collisions_before", st.collisions_before},
                                      {"collisions_after", st.collisions_after},
                                      {"mean_deviation_m", st.mean_deviation_m},
                                      {"max_deviation_m", st.max_deviation_m},
                                      {"iterations", st.iterations},
                                      {"converged", st.converged}}
                                .dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("fig. 4.8 scene: {} characters crossing from four directions, r = {} m\n", scene.characters.size(),
             co.radius);
  fmt::print("resolved in {:.3f} s ({} iterations): collisions {} -> {} (per frame), mean deviation {:.3f} m, max {:.3f} m\n",
             st.seconds, st.iterations, st.collisions_before, st.collisions_after, st.mean_deviation_m,
             st.max_deviation_m);
  fmt::print("thesis: 4 s (Kwon et al.: 240 s)\n");
}

}  // namespace

void register_crowd_bench(CLI::App& crowd) {
  auto o = std::make_shared<BenchCliOptions>();
  auto* cmd = crowd.add_subcommand("bench", "Time the cage editor against the thesis's table 4.2, or collision avoidance.");
  cmd->add_flag("--collisions", o->collisions, "Run the fig. 4.8 scene (100 characters crossing) instead");
  cmd->add_option("--repeats", o->repeats, "Measurements averaged per figure")->capture_default_str()->check(between(1, 1000, "a number of repeats"));
  cmd->add_option("--threads", o->threads, "Threads for the path update (0 = all cores)")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON: {\"rows\": [...]} (or the collision figures)");
  cmd->footer("Examples:\n  troupe crowd bench\n  troupe crowd bench --collisions --json");
  cmd->callback([o] { o->collisions ? run_collisions(*o) : run_table(*o); });
}

}  // namespace troupe::app
