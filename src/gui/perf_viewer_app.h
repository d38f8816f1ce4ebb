// `troupe view`: the performance viewer's window (GLFW + Dear ImGui +
// OpenGL 3.3 core) over PerfViewer: a 3D orbit view of the reconstruction
// beside the ground truth with the sensors drawn as small frames, and a
// side panel with the method switch, the timeline, playback and the live
// per-frame numbers. Runs interactively, or headless from a view script
// for tests, pictures and benchmarks (under Xvfb with Mesa).
#pragma once

#include <string>

#include "gui/perf_viewer.h"

namespace troupe::gui {

struct ViewerAppOptions {
  PerfViewerFiles files;           // database, input, performer, pipeline
  std::string script;              // view script to play (perf_viewer.h); the viewer closes after it
  std::string screenshot;          // PNG of the window when the run ends (a run with it closes by itself)
  int frames = 0;                  // > 0: close after this many drawn frames (after the script, if any)
  int frame = 0;                   // the frame to start at (after the calibration hold)
  bool bench = false;              // print frame-time and pipeline-latency statistics at the end
  int width = 1280, height = 800;  // window size, pixels
};

// Runs the viewer until its window closes or the headless run ends.
// Throws base::Error for an unreadable database, input or script, a
// frame out of range, no display, or no OpenGL 3.3; returns the process
// exit code otherwise.
int run_perf_viewer(const ViewerAppOptions& options);

}  // namespace troupe::gui
