// troupe crowd bench: thesis table 4.2 (solve, multiply, snapback and the
// Laplacian baseline on the four generated scene sizes) and, with
// --collisions, the fig. 4.8 collision-avoidance scene. The measuring is
// crowd/bench.h; this file has the options and the printing.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "base/stats.h"
#include "crowd/bench.h"
#include "crowd/scene_json.h"

namespace troupe::app {
namespace {

struct BenchCliOptions {
  bool json = false, collisions = false;
  std::string scene, out;  // --scene SCRIPT, --out SCENE
  int repeats = 20;
  int threads = 0;
};

// A whole drag of n = 1, 10 and 100 mouse moves, from nothing, both ways.
constexpr int kDragMoves[] = {1, 10, 100};
nlohmann::json drags(const crowd::CageBenchRow& r) {
  nlohmann::json out = nlohmann::json::array();
  for (const int n : kDragMoves)
    out.push_back({{"moves", n},
                   {"cage_ms", r.cage_drag_ms(n)},
                   {"laplacian_ms", r.laplacian_drag_ms(n)},
                   {"speedup", r.laplacian_drag_ms(n) / r.cage_drag_ms(n)}});
  return out;
}

void run_table(const BenchCliOptions& o) {
  std::vector<crowd::CageBenchRow> rows;
  for (crowd::GeneratedKind k : crowd::kTable42Scenes) {
    if (!o.json) fmt::print(stderr, "bench: {} ...\n", crowd::generated_kind_name(k));
    rows.push_back(crowd::bench_cage_editor(k, {o.repeats, o.threads}));
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const crowd::CageBenchRow& r : rows)
      j.push_back({{"characters", r.characters},
                   {"path_points", r.path_points},
                   {"cage_vertices", r.cage_vertices},
                   {"solve_ms", r.solve_ms},
                   {"multiply_ms", r.multiply_ms},
                   {"multiply_one_thread_ms", r.multiply_1t_ms},
                   {"snapback_ms", r.snapback_ms},
                   {"laplacian_ms", r.laplacian_ms},
                   {"laplacian_setup_ms", r.laplacian_setup_ms},
                   {"laplacian_full_ms", r.laplacian_full_ms()},
                   {"precompute_ms", r.precompute_ms},
                   {"bind_ms", r.bind_ms},
                   {"speedup_vs_laplacian", r.speedup_per_move()},
                   {"speedup_vs_laplacian_full", r.laplacian_full_ms() / r.update_ms()},
                   {"drags", drags(r)},
                   {"snapback_violated_edges", r.snapback_violations},
                   {"snapback_max_ratio", r.snapback_max_ratio}});
    fmt::print("{}\n", nlohmann::json{{"repeats", o.repeats}, {"rows", j}}.dump(
                           2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("thesis table 4.2 (each figure the mean of {}; ms per mouse move unless said)\n", o.repeats);
  fmt::print("{:>6} {:>9} {:>5} {:>7} {:>9} {:>9} {:>9} {:>10} {:>9} {:>8} {:>9}\n", "chars", "path pts", "cage",
             "solve", "multiply", "(1 thr.)", "snapback", "Laplacian", "per move", "bind", "precomp.");
  for (const crowd::CageBenchRow& r : rows)
    fmt::print("{:>6} {:>9} {:>5} {:>7.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>10.3f} {:>8.1f}x {:>8.1f} {:>9.1f}\n",
               r.characters, r.path_points, r.cage_vertices, r.solve_ms, r.multiply_ms, r.multiply_1t_ms, r.snapback_ms,
               r.laplacian_ms, r.speedup_per_move(), r.bind_ms, r.precompute_ms);
  fmt::print(
      "\nwhole drags from nothing (ms; cage: bind + precompute + n moves; Laplacian: assembly + factorization "
      "+ n moves)\n");
  fmt::print("{:>6}", "chars");
  for (const int n : kDragMoves) fmt::print(" {:>28}", fmt::format("n = {}: cage / Lap. (ratio)", n));
  fmt::print("   Lap. re-factorized each move (thesis)\n");
  for (const crowd::CageBenchRow& r : rows) {
    fmt::print("{:>6}", r.characters);
    for (const int n : kDragMoves)
      fmt::print(" {:>28}", fmt::format("{:.1f} / {:.1f} ({:.1f}x)", r.cage_drag_ms(n), r.laplacian_drag_ms(n),
                                        r.laplacian_drag_ms(n) / r.cage_drag_ms(n)));
    fmt::print("   {:.1f} ms, {:.0f}x\n", r.laplacian_full_ms(), r.laplacian_full_ms() / r.update_ms());
  }
  fmt::print(
      "solve: the local/global iterations of one mouse move; multiply: the path update p̂ = Λ·v̂ (all threads, then "
      "one);\n"
      "Laplacian: the baseline's update with its factorization reused; per move: its ratio to our update (solve +\n"
      "multiply), both reusing their factorization; bind: the cage's triangulation and the enclosed points'\n"
      "coordinates; precomp.: the cage editor's factorization at a drag start. The thesis's framing re-factorizes\n"
      "the baseline at every update (last column).\n"
      "Thesis (i7 2014), 600 characters: solve 3, multiply 42, snapback 621, Laplacian 7,324 ms.\n");
}

void run_collisions(const BenchCliOptions& o) {
  const crowd::CollisionBench b = crowd::bench_collisions();
  const crowd::CollisionStats& st = b.stats;
  if (o.json) {
    fmt::print("{}\n", nlohmann::json{{"scene", "crossing"},
                                      {"characters", b.characters},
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
  fmt::print("fig. 4.8 scene: {} characters crossing from four directions, r = {} m\n", b.characters, b.radius_m);
  fmt::print(
      "resolved in {:.3f} s ({} iterations): collisions {} -> {} (per frame), mean deviation {:.3f} m, max {:.3f} m\n",
      st.seconds, st.iterations, st.collisions_before, st.collisions_after, st.mean_deviation_m, st.max_deviation_m);
  fmt::print("thesis: 4 s (Kwon et al.: 240 s)\n");
}

// --scene: every op of a scene script timed, and what it built.
void run_scene(const BenchCliOptions& o) {
  const std::vector<crowd::ScriptOp> ops = crowd::load_ops(o.scene);
  const auto progress = [&](std::size_t done, std::size_t all) {
    if (!o.json && (done == all || done % 50 == 0)) fmt::print(stderr, "\rbench: {} / {} ops", done, all);
    if (!o.json && done == all) fmt::print(stderr, "\n");
  };
  const crowd::SceneScriptBench b = crowd::bench_scene_script(ops, 30, o.threads, progress);
  if (!o.out.empty()) crowd::save_scene(b.scene, o.out);
  // Per op name: count, total, median and max.
  std::map<std::string, std::vector<double>> by_name;
  for (const crowd::SceneOpTime& t : b.ops) by_name[t.name].push_back(t.ms);
  if (o.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const crowd::SceneOpTime& t : b.ops)
      list.push_back(
          {{"name", t.name}, {"line", t.line}, {"ms", t.ms}, {"characters", t.characters}, {"frames", t.frames}});
    fmt::print("{}\n", nlohmann::json{{"script", o.scene},
                                      {"characters", b.characters},
                                      {"frames", b.frames},
                                      {"cages", b.cages},
                                      {"obstacles", b.obstacles},
                                      {"total_ms", b.total_ms},
                                      {"ops", list}}
                           .dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print(
      "{}: {} ops built {} characters, {} frames (all characters' path points at 30 fps), {} cages, "
      "{} obstacles in {:.2f} s\n",
      o.scene, b.ops.size(), b.characters, b.frames, b.cages, b.obstacles, b.total_ms / 1000);
  fmt::print("{:<26} {:>6} {:>11} {:>11} {:>11}\n", "op", "count", "total ms", "median ms", "max ms");
  for (auto& [name, ms] : by_name) {
    double total = 0;
    for (double x : ms) total += x;
    fmt::print("{:<26} {:>6} {:>11.1f} {:>11.2f} {:>11.2f}\n", name, ms.size(), total, base::median(ms),
               *std::max_element(ms.begin(), ms.end()));
  }
}

}  // namespace

void register_crowd_bench(CLI::App& crowd) {
  auto o = std::make_shared<BenchCliOptions>();
  auto* cmd =
      crowd.add_subcommand("bench", "Time the cage editor against the thesis's table 4.2, or collision avoidance.");
  cmd->add_flag("--collisions", o->collisions, "Run the fig. 4.8 scene (100 characters crossing) instead");
  cmd->add_option("--scene", o->scene,
                  "Build a scene from a script (examples/crowd/small-town.json) op by op and time every op");
  cmd->add_option("--out", o->out, "With --scene: also save the scene it built");
  add_number(*cmd, "--repeats", o->repeats, "Measurements averaged per figure",
             between(1, 1000, "a number of repeats"));
  cmd->add_option("--threads", o->threads, "Threads for the path update (0 = all cores)")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON: {\"rows\": [...]} (or the collision figures)");
  cmd->footer(
      "Examples:\n  troupe crowd bench\n  troupe crowd bench --collisions --json\n"
      "  troupe crowd bench --scene examples/crowd/small-town.json --json");
  cmd->callback([o] {
    if (!o->scene.empty())
      run_scene(*o);
    else if (o->collisions)
      run_collisions(*o);
    else
      run_table(*o);
  });
}

}  // namespace troupe::app
