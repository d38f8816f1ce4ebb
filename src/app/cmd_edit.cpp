// `troupe edit SCENE`: the interactive crowd editor (src/gui).
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <memory>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/snapback_cli.h"
#include "crowd/edit_ops.h"
#include "gui/crowd_editor_app.h"

namespace troupe::app {

void register_edit(CLI::App& app) {
  auto o = std::make_shared<gui::EditorAppOptions>();
  auto recover = std::make_shared<bool>(false);
  auto no_recover = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("edit", "The interactive crowd editor: cages, drags, snapback, undo, playback.");
  cmd->add_option("scene", o->scene_path, "Scene file (troupe crowd import/generate writes them)")->required();
  cmd->add_option("--script", o->script, "UI script to play (mouse, keys, commands; see docs/gui.md); closes after it");
  cmd->add_option("--screenshot", o->screenshot, "PNG of the window when the run ends");
  cmd->add_option("--frames", o->frames, "Close after this many frames (after the script, if any)")
      ->check(between(0, 1e7, "a number of frames"));
  cmd->add_flag("--bench", o->bench, "Print frame-time and edit-update statistics at the end");
  cmd->add_option("--out", o->out, "Save the scene here when the run ends");
  cmd->add_option("--edit-script", o->edit_script,
                  "Write the session's edit ops here when the run ends (troupe crowd edit replays them)");
  add_window_size_options(*cmd, o->width, o->height);
  cmd->add_flag("--recover", *recover, "Load the autosave (SCENE.autosave.json) when it is newer than the scene");
  cmd->add_flag("--no-recover", *no_recover, "Ignore an autosave without asking");
  add_number(*cmd, "--autosave", o->autosave_s, "Seconds between autosaves to SCENE.autosave.json (0: off)",
             between(0, 86400, "seconds between autosaves"));
  add_number(*cmd, "--margin", o->margin, "Cage margin, metres", above(0, crowd::kMaxMargin, "a margin in metres"));
  add_number(*cmd, "--max-vertices", o->max_vertices, "Cage vertices at most",
             between(4, crowd::kMaxCageVertices, "a number of vertices"));
  add_number(*cmd, "--radius", o->collision_radius, "Collision radius, metres",
             above(0, crowd::kMaxCollisionRadius, "a radius in metres"));
  cmd->add_option("--data", o->data,
                  "Data folder with mocap/ for the full-body export (default: $TROUPE_DATA, then ../shared/data)");
  cmd->add_option("--threads", o->session.threads, "Threads for the path update (0: all cores)")
      ->check(between(0, 1024, "a number of threads"));
  add_snapback_option(*cmd, o->session.snapback);
  cmd->footer(
      "Examples:\n"
      "  troupe edit students03.json\n"
      "  xvfb-run -a troupe edit students03.json --script session.json --screenshot shot.png --out edited.json");
  cmd->callback([o, recover, no_recover] {
    if (*recover) o->recover = gui::EditorAppOptions::Recover::yes;
    if (*no_recover) o->recover = gui::EditorAppOptions::Recover::no;
    const int code = gui::run_crowd_editor(*o);
    if (code != 0) std::exit(code);
  });
}

}  // namespace troupe::app
