// `troupe edit SCENE`: the crowd editor's window (GLFW + Dear ImGui +
// OpenGL 3.3 core) over CrowdEditor. Runs interactively, or headless from a
// UI script for tests, pictures and benchmarks (under Xvfb with Mesa).
#pragma once

#include <string>

#include "crowd/edit_session.h"

namespace troupe::gui {

struct EditorAppOptions {
  std::string scene_path;
  std::string script;              // UI script to play (ui_script.h); the editor closes after it
  std::string screenshot;          // PNG of the window when the run ends
  int frames = 0;                  // > 0: close after this many frames (after the script, if any)
  bool bench = false;              // print frame and edit-update statistics at the end
  int width = 1280, height = 800;  // window size, pixels
  enum class Recover { ask, yes, no } recover = Recover::ask;  // an autosave newer than the scene
  std::string out;                                             // save the scene here when the run ends ("" : not)
  std::string edit_script;  // write the session's ops here when the run ends ("" : not)
  double autosave_s = 30;   // autosave interval (≤ 0: off)
  double margin = 0.5;      // cage margin, metres
  int max_vertices = 30;
  double collision_radius = 0.5;
  std::string data;  // --data: folder with mocap/ for the full-body export ("" : $TROUPE_DATA, ../shared/data)
  crowd::SessionOptions session;
};

// Runs the editor until its window closes or the scripted run ends.
// Throws base::Error for an unreadable scene or script, no display, or
// no OpenGL 3.3; returns the process exit code otherwise.
int run_crowd_editor(const EditorAppOptions& options);

}  // namespace troupe::gui
