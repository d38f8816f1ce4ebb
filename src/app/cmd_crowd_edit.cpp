// troupe crowd edit: applies an edit script (docs/crowd.md, "Edit
// scripts") to a scene and reports, per op, what it did.
#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/snapback_cli.h"
#include "base/error.h"
#include "base/file_io.h"
#include "crowd/edit_session.h"
#include "crowd/scene_json.h"

namespace troupe::app {
namespace {

struct EditCliOptions {
  std::string scene, ops, out, history;
  double fps = 30;  // of the empty scene a script without a scene file starts from
  bool json = false;
  crowd::SessionOptions session;
};

std::string ratio_note(const crowd::OpReport& r) {
  if (!r.snapback) return "";
  const std::string bound = std::isfinite(r.snapback_lower_bound)
                                ? fmt::format(", relaxation bound {:.6g}", r.snapback_lower_bound)
                                : std::string();
  return fmt::format(
      ", snapback ({}): {} edge{} out of bounds -> ratios {:.3f}..{:.3f} ({:.2f} ms; objective {:.6g}{})",
      r.snapback_algorithm, r.violated_edges, r.violated_edges == 1 ? "" : "s", r.min_ratio, r.max_ratio, r.snapback_ms,
      r.snapback_objective, bound);
}

// A JSON number, or null for NaN (JSON has no NaN).
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string describe(const crowd::OpReport& r) {
  if (r.op == "drag" || r.op == "fit")
    return fmt::format(
        "{} points in a cage of {} vertices, {} interactions, eq. 4.1 residual {:.2f} cm, handle {:.2f} cm; "
        "per move: solve {:.3f} ms, multiply {:.3f} ms{}",
        r.enclosed_points, r.cage_vertices, r.interactions, 100 * r.interaction_residual_m, 100 * r.handle_residual,
        r.solve_ms, r.multiply_ms, ratio_note(r));
  if (r.op == "move" && r.time)
    return fmt::format("solve {:.3f} ms, handle {:.2f} ms, synchronisation residual {:.2f} ms", r.solve_ms,
                       1000 * r.handle_residual, 1000 * r.sync_residual_s);
  if (r.op == "move")
    return fmt::format("solve {:.3f} ms, multiply {:.3f} ms, handle {:.2f} cm, eq. 4.1 residual {:.2f} cm", r.solve_ms,
                       r.multiply_ms, 100 * r.handle_residual, 100 * r.interaction_residual_m);
  if (r.op == "time_drag")
    return fmt::format(
        "{} track points in a cage of {} vertices, {} synchronisations, residual {:.2f} ms, handle {:.2f} ms; "
        "per move: solve {:.3f} ms; time ratios {:.2f}..{:.2f}{}",
        r.enclosed_points, r.cage_vertices, r.interactions, 1000 * r.sync_residual_s, 1000 * r.handle_residual,
        r.solve_ms, r.min_ratio, r.max_ratio, r.snapback ? ", monotone snapback" : "");
  if (r.op == "resolve_collisions")
    return fmt::format(
        "collisions {} -> {}, mean deviation {:.3f} m; interacting pairs' distances changed by "
        "{:.2f} cm at most, eq. 4.1 residual {:.2f} cm",
        r.collisions_before, r.collisions_after, r.mean_deviation_m, 100 * r.partner_distance_change_m,
        100 * r.interaction_residual_m);
  if (r.op == "copy") return fmt::format("{} characters on the clipboard", r.clipboard_characters);
  if (r.op == "paste" || r.op == "duplicate_with_variation" || r.op == "generate")
    return fmt::format("{} characters added, eq. 4.1 residual {:.2f} cm; {} cages in the scene", r.characters_added,
                       100 * r.interaction_residual_m, r.cages);
  if (r.op == "slow_region") return fmt::format("{} characters slowed", r.slowed_characters);
  if (r.op == "untie") return fmt::format("{} interactions removed", r.interactions_removed);
  if (r.op == "transform") return fmt::format("eq. 4.1 residual {:.2f} cm", 100 * r.interaction_residual_m);
  if (r.op == "stitch")
    return fmt::format(
        "{} pairs joined ({} characters fewer), starts {:.2f} cm from their targets, transitions at most {:.2f} m/s, "
        "eq. 4.1 residual {:.2f} cm",
        r.stitched_pairs, r.characters_removed, 100 * r.handle_residual, r.transition_max_speed_m_s,
        100 * r.interaction_residual_m);
  return fmt::format("{} cage{} in the scene", r.cages, r.cages == 1 ? "" : "s");
}

void run_edit(const EditCliOptions& o) {
  crowd::Scene scene;
  if (o.scene.empty())
    scene.fps = o.fps;  // the script builds the scene (generate, add_obstacle, …)
  else
    scene = crowd::load_scene(o.scene);
  const std::vector<crowd::ScriptOp> ops = crowd::load_ops(o.ops);  // all ops parse before any runs
  crowd::EditSession session(std::move(scene), o.session);
  nlohmann::json reports = nlohmann::json::array();
  for (std::size_t n = 0; n < ops.size(); ++n) {
    const std::string name = crowd::op_name(ops[n].op);
    crowd::OpReport r;
    try {
      r = session.apply(ops[n].op);
    } catch (const base::Error& e) {
      throw base::Error(fmt::format("{}:{}: op {} ({}): {} (nothing written)", o.ops, ops[n].line, n, name, e.what()));
    }
    if (o.json) {
      reports.push_back({{"op", r.op},
                         {"line", ops[n].line},
                         {"ms", r.ms},
                         {"moved_points", r.moved_points},
                         {"cages", r.cages},
                         {"enclosed_points", r.enclosed_points},
                         {"cage_vertices", r.cage_vertices},
                         {"interactions", r.interactions},
                         {"interaction_residual_m", r.interaction_residual_m},
                         {"handle_residual", r.handle_residual},
                         {"sync_residual_s", r.sync_residual_s},
                         {"solve_ms", r.solve_ms},
                         {"multiply_ms", r.multiply_ms},
                         {"snapback", r.snapback},
                         {"violated_edges", r.violated_edges},
                         {"min_ratio", r.min_ratio},
                         {"max_ratio", r.max_ratio},
                         {"snapback_ms", r.snapback_ms},
                         {"snapback_algorithm", r.snapback_algorithm.empty() ? nlohmann::json(nullptr)
                                                                             : nlohmann::json(r.snapback_algorithm)},
                         {"snapback_objective", r.snapback_algorithm.empty() ? nlohmann::json(nullptr)
                                                                             : nlohmann::json(r.snapback_objective)},
                         {"snapback_lower_bound", number_or_null(r.snapback_lower_bound)},
                         {"collisions_before", r.collisions_before},
                         {"collisions_after", r.collisions_after},
                         {"mean_deviation_m", r.mean_deviation_m},
                         {"partner_distance_change_m", r.partner_distance_change_m},
                         {"clipboard_characters", r.clipboard_characters},
                         {"characters_added", r.characters_added},
                         {"characters_removed", r.characters_removed},
                         {"stitched_pairs", r.stitched_pairs},
                         {"interactions_removed", r.interactions_removed},
                         {"slowed_characters", r.slowed_characters},
                         {"transition_max_speed_m_s", r.transition_max_speed_m_s},
                         {"note", r.note}});
    } else {
      fmt::print("op {} {} (line {}): {:.1f} ms, {} points changed; {}{}\n", n, r.op, ops[n].line, r.ms, r.moved_points,
                 describe(r), r.note.empty() ? "" : " (" + r.note + ")");
    }
  }
  if (session.drag_open())
    fmt::print(stderr, "warning: the script ends with a drag open; it is written as it stands\n");
  crowd::save_scene(session.scene(), o.out);
  if (!o.history.empty()) base::write_file_atomic(o.history, crowd::ops_to_json(session.history()));
  if (o.json) {
    fmt::print("{}\n", nlohmann::json{{"out", o.out}, {"ops", reports}}.dump(2, ' ', false,
                                                                             nlohmann::json::error_handler_t::replace));
    return;
  }
  fmt::print("wrote {}: {} characters, {} cages{}\n", o.out, session.scene().characters.size(),
             session.scene().cages.size(), o.history.empty() ? "" : fmt::format("; history in {}", o.history));
}

}  // namespace

void register_crowd_edit(CLI::App& crowd) {
  auto o = std::make_shared<EditCliOptions>();
  auto* cmd = crowd.add_subcommand(
      "edit", "Apply an edit script (cages, drags, cuts, time warps, copy/paste/stitch, collisions) to a scene.");
  cmd->add_option("scene", o->scene,
                  "Scene file (JSON); without it the script starts from an empty scene (and builds one with "
                  "\"generate\", \"add_obstacle\", …)");
  cmd->add_option("--fps", o->fps, "Frame rate of the empty scene a script without a scene file starts from")
      ->check(CLI::Range(1.0, crowd::kMaxSceneFps))
      ->capture_default_str();
  cmd->add_option("--ops", o->ops,
                  "Edit script: {\"format\": \"troupe-ops\", \"version\": 1, \"ops\": [...]} (docs/crowd.md)")
      ->required();
  cmd->add_option("--out", o->out, "Scene file to write")->required();
  cmd->add_option("--history", o->history, "Also write the ops applied (a script that replays the edit)");
  cmd->add_option("--padding", o->session.padding,
                  "Cage padding depth in metres (seconds for time cages); negative = half of each path's length")
      ->capture_default_str();
  cmd->add_option("--threads", o->session.threads, "Threads for the path update (0 = all cores)")
      ->capture_default_str();
  add_snapback_option(*cmd, o->session.snapback);
  cmd->add_flag("--json", o->json, "Print a JSON report per op");
  cmd->footer(
      "Each op's report: what it changed, the interaction residuals and snapback of drags (which algorithm ran,\n"
      "its objective and, for sdp, the relaxation's lower bound), the time of its solve and path update per\n"
      "mouse move. If an op fails, nothing is written.\n"
      "Examples:\n  troupe crowd edit students03.json --ops edit.json --out edited.json\n"
      "  troupe crowd edit students03.json --ops edit.json --out edited.json --snapback sdp\n"
      "  troupe crowd edit --ops examples/crowd/small-town.json --out small-town.json");
  cmd->callback([o] { run_edit(*o); });
}

}  // namespace troupe::app
