// troupe crowd bench: thesis table 4.2 (solve, multiply, snapback and the
// Laplacian baseline on the four generated scene sizes), with
// --collisions the fig. 4.8 collision-avoidance scene, and with
// --snapback-compare the two snapback solvers (ADMM and the SDP relaxation
// by CSDP) on 40-vertex cages over real crowds. The measuring is
// crowd/bench.h; this file has the options and the printing.
#include <fmt/core.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/snapback_cli.h"
#include "base/stats.h"
#include "crowd/bench.h"
#include "crowd/scene_json.h"
#include "motion/data_folder.h"

namespace troupe::app {
namespace {

struct BenchCliOptions {
  bool json = false, collisions = false, snapback_compare = false;
  std::string scene, out;  // --scene SCRIPT, --out SCENE
  int repeats = 20;
  int threads = 0;
  crowd::SnapbackAlgorithm snapback = crowd::SnapbackAlgorithm::admm;
  int problems = 20;
  std::string data;
  bool repeats_given = false;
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
    rows.push_back(crowd::bench_cage_editor(k, {o.repeats, o.threads, o.snapback}));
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
                   {"snapback_algorithm", crowd::snapback_algorithm_name(o.snapback)},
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
  fmt::print("{:>6} {:>9} {:>5} {:>7} {:>9} {:>9} {:>15} {:>10} {:>9} {:>8} {:>9}\n", "chars", "path pts", "cage",
             "solve", "multiply", "(1 thr.)", fmt::format("snapback ({})", crowd::snapback_algorithm_name(o.snapback)),
             "Laplacian", "per move", "bind", "precomp.");
  for (const crowd::CageBenchRow& r : rows)
    fmt::print("{:>6} {:>9} {:>5} {:>7.3f} {:>9.3f} {:>9.3f} {:>15.3f} {:>10.3f} {:>8.1f}x {:>8.1f} {:>9.1f}\n",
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
      "Thesis (i7 2014, snapback by its SDP relaxation in MATLAB), 600 characters: solve 3, multiply 42,\n"
      "snapback 621, Laplacian 7,324 ms.\n");
}

// The spread of a sample: "median M (p10 A, p90 B; min C, max D)", each
// `digits` after the point, times `scale`.
std::string spread_text(const std::vector<double>& v, int digits, double scale = 1) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const auto f = [&](double x) {
    const double y = scale * x;
    return fmt::format("{:.{}f}", std::abs(y) < 0.5 * std::pow(10.0, -digits) ? 0.0 : y, digits);  // no "-0.00"
  };
  return fmt::format("median {} (p10 {}, p90 {}; min {}, max {})", f(base::median(v)), f(base::percentile(v, 0.1)),
                     f(base::percentile(v, 0.9)), f(*lo), f(*hi));
}

// A gap in percent; below the printed resolution it is 0 (a result that
// meets the bounds only to the tolerance can lie a hair below the bound).
std::string gap_text(double gap) {
  const double pct = 100 * gap;
  return fmt::format("{:.4f}%", std::abs(pct) < 5e-5 ? 0.0 : pct);
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void run_snapback_compare(const BenchCliOptions& o) {
  const motion::DataFolder data = motion::locate_data_folder(o.data);
  crowd::SnapbackCompareOptions so;
  so.data_dir = data.path;
  so.problems = o.problems;
  so.repeats = o.repeats_given ? o.repeats : 3;
  const bool tty = ::isatty(2) != 0;
  if (!o.json) fmt::print(stderr, "snapback compare: importing students03 and zara01 from {} ...\n", data.path);
  const crowd::SnapbackCompare c = crowd::bench_snapback_compare(so, [&](int done, int total) {
    if (tty) fmt::print(stderr, "\rsnapback compare: problem {}/{}{}", done, total, done == total ? "\n" : "");
  });
  const double tol = c.tolerance;
  std::vector<double> admm_ms, sdp_ms, admm_gap, sdp_gap;
  int admm_met = 0, sdp_met = 0, tight = 0, solved = 0;
  for (const crowd::SnapbackCompareRow& r : c.rows) {
    admm_ms.push_back(r.admm_ms), sdp_ms.push_back(r.sdp_ms);
    admm_met += r.admm_violation <= tol, sdp_met += r.sdp_violation <= tol;
    tight += r.rank_one_ratio < 1e-4;
    if (std::isfinite(r.lower_bound)) {
      ++solved;
      admm_gap.push_back(r.admm_gap()), sdp_gap.push_back(r.sdp_gap());
    }
  }
  const int n = static_cast<int>(c.rows.size());
  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const crowd::SnapbackCompareRow& r : c.rows)
      rows.push_back({{"scene", r.scene},
                      {"drag", r.drag},
                      {"boundary_vertices", r.boundary_vertices},
                      {"interior_vertices", r.interior_vertices},
                      {"edges", r.edges},
                      {"enclosed_points", r.enclosed_points},
                      {"interactions", r.interactions},
                      {"violated_edges", r.violated_edges},
                      {"min_ratio_before", r.min_ratio_before},
                      {"max_ratio_before", r.max_ratio_before},
                      {"admm_objective", r.admm_objective},
                      {"sdp_objective", r.sdp_objective},
                      {"sdp_lower_bound", number_or_null(r.lower_bound)},
                      {"admm_gap", number_or_null(r.admm_gap())},
                      {"sdp_gap", number_or_null(r.sdp_gap())},
                      {"admm_max_violation", r.admm_violation},
                      {"sdp_max_violation", r.sdp_violation},
                      {"admm_ms", r.admm_ms},
                      {"sdp_ms", r.sdp_ms},
                      {"admm_iterations", r.admm_iterations},
                      {"sdp_status", r.sdp_status},
                      {"sdp_rounding", r.sdp_rounding},
                      {"sdp_rank_one_ratio", r.rank_one_ratio},
                      {"sdp_relaxed_violation", r.relaxed_violation}});
    const auto summary = [](const std::vector<double>& v) {
      if (v.empty()) return nlohmann::json(nullptr);
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      return nlohmann::json{{"median", base::median(v)},
                            {"p10", base::percentile(v, 0.1)},
                            {"p90", base::percentile(v, 0.9)},
                            {"min", *lo},
                            {"max", *hi}};
    };
    fmt::print("{}\n", nlohmann::json{{"problems", n},
                                      {"repeats", so.repeats},
                                      {"tolerance", tol},
                                      {"import_s", c.import_s},
                                      {"admm_bounds_met", admm_met},
                                      {"sdp_bounds_met", sdp_met},
                                      {"sdp_solved", solved},
                                      {"relaxation_tight", tight},
                                      {"admm_ms", summary(admm_ms)},
                                      {"sdp_ms", summary(sdp_ms)},
                                      {"admm_gap", summary(admm_gap)},
                                      {"sdp_gap", summary(sdp_gap)},
                                      {"thesis_sdp_matlab_ms", {176, 621}},
                                      {"rows", rows}}
                           .dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print(
      "snapback, ADMM against the SDP relaxation (CSDP), on {} cages over students03 and zara01\n"
      "(objective: eq. 4.8a at each result; bound: the relaxation's optimum, a lower bound on any result;\n"
      "gap: (result - bound) / |bound|; viol.: the largest relative violation of a length bound; times: each\n"
      "solver alone on the same problem, the median of {} solves)\n",
      n, so.repeats);
  fmt::print("{:>3} {:<10} {:<7} {:>9} {:>5} {:>11} {:>12} {:>12} {:>12} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10}\n", "#",
             "scene", "drag", "vertices", "edges", "ratios", "ADMM obj.", "SDP obj.", "SDP bound", "ADMM gap",
             "SDP gap", "ADMM viol", "SDP viol", "ADMM ms", "SDP ms");
  int k = 0;
  for (const crowd::SnapbackCompareRow& r : c.rows)
    fmt::print(
        "{:>3} {:<10} {:<7} {:>9} {:>5} {:>11} {:>12.6g} {:>12.6g} {:>12.6g} {:>9} {:>9} {:>9.1e} {:>9.1e} "
        "{:>10.2f} {:>10.1f}\n",
        ++k, r.scene, r.drag, fmt::format("{}+{}", r.boundary_vertices, r.interior_vertices), r.edges,
        fmt::format("{:.2f}-{:.2f}", r.min_ratio_before, r.max_ratio_before), r.admm_objective, r.sdp_objective,
        r.lower_bound, gap_text(r.admm_gap()), gap_text(r.sdp_gap()), r.admm_violation, r.sdp_violation, r.admm_ms,
        r.sdp_ms);
  fmt::print(
      "\nbounds met (violation <= {:g}): ADMM {}/{}, SDP {}/{}; relaxation solved {}/{}, tight (rank one) {}/{}\n", tol,
      admm_met, n, sdp_met, n, solved, n, tight, n);
  if (!admm_gap.empty()) {
    fmt::print("gap to the bound, %: ADMM {}\n                    SDP  {}\n", spread_text(admm_gap, 4, 100),
               spread_text(sdp_gap, 4, 100));
    int admm_better = 0, sdp_better = 0;
    for (const crowd::SnapbackCompareRow& r : c.rows) {
      const double d = (r.admm_objective - r.sdp_objective) / std::abs(r.lower_bound);
      admm_better += d<-1e-5, sdp_better += d> 1e-5;
    }
    fmt::print("lower objective (by more than 0.001% of the bound): ADMM {}, SDP {}, the same {}\n", admm_better,
               sdp_better, n - admm_better - sdp_better);
  }
  fmt::print("time, ms:           ADMM {}\n                    SDP  {}\n", spread_text(admm_ms, 2),
             spread_text(sdp_ms, 0));
  fmt::print(
      "thesis (table 4.2; snapback by its SDP relaxation in MATLAB, i7 3.4 GHz, 2014): 176 ms (15-vertex cages), "
      "387 ms (30), 621 ms (40)\n");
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
  auto* cmd = crowd.add_subcommand(
      "bench",
      "Time the cage editor against the thesis's table 4.2, collision avoidance, or the two snapback solvers.");
  auto* collisions =
      cmd->add_flag("--collisions", o->collisions, "Run the fig. 4.8 scene (100 characters crossing) instead");
  auto* compare = cmd->add_flag(
      "--snapback-compare", o->snapback_compare,
      "Compare the snapback solvers instead: ADMM and the SDP relaxation (CSDP) on the same problems, 40-vertex "
      "cages with interior vertices over the real crowds students03 and zara01, dragged until edges leave [0.5, 2]: "
      "objectives, the relaxation's lower bound, gaps, bound violations and times of each");
  compare->excludes(collisions);
  auto* repeats = add_number(*cmd, "--repeats", o->repeats,
                             "Measurements averaged per figure (with --snapback-compare: solves per solver and "
                             "problem, the median kept; default 3 there)",
                             between(1, 1000, "a number of repeats"));
  auto* scene = cmd->add_option(
      "--scene", o->scene, "Build a scene from a script (examples/crowd/small-town.json) op by op and time every op");
  scene->excludes(collisions)->excludes(compare);
  cmd->add_option("--out", o->out, "With --scene: also save the scene it built");
  cmd->add_option("--threads", o->threads, "Threads for the path update (0 = all cores)")->capture_default_str();
  add_snapback_option(*cmd, o->snapback, std::string(kSnapbackHelp) + ". The table's snapback column times this one")
      ->excludes(compare);
  add_number(*cmd, "--problems", o->problems, "With --snapback-compare: how many problems",
             between(1, 1000, "a number of problems"));
  cmd->add_option("--data", o->data,
                  "With --snapback-compare: the data folder with crowd/ucy/students03 and zara01 (default: "
                  "$TROUPE_DATA, then ../shared/data)");
  cmd->add_flag("--json", o->json, "Print JSON: {\"rows\": [...]} (or the collision or snapback figures)");
  cmd->footer(
      "Examples:\n  troupe crowd bench\n  troupe crowd bench --snapback sdp\n  troupe crowd bench --collisions --json\n"
      "  troupe crowd bench --snapback-compare --problems 20\n"
      "  troupe crowd bench --scene examples/crowd/small-town.json --json");
  cmd->callback([o, repeats, cmd] {
    o->repeats_given = repeats->count() > 0;
    if (!o->snapback_compare && (cmd->count("--problems") > 0 || cmd->count("--data") > 0))
      throw CLI::ValidationError("--problems and --data", "apply to --snapback-compare only");
    if (!o->scene.empty())
      run_scene(*o);
    else if (o->collisions)
      run_collisions(*o);
    else if (o->snapback_compare)
      run_snapback_compare(*o);
    else
      run_table(*o);
  });
}

}  // namespace troupe::app
