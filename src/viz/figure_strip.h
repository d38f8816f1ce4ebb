// Strips of stick figures as PNG (skeleton.h): panels side by side, each a
// few figures overlaid (ground truth and reconstructions) standing on a
// ground line, with a label under the panel, a title and a legend row.
// Text is drawn with a sans font; bytes that are not UTF-8 are shown as \xNN.
//
// Errors (all base::Error, the message names the strip, panel and figure at
// fault): no panels or no finite joint position, a stick figure whose parent
// list is not one index in -1..joints-1 per joint or has no root, a panel
// size outside 100..8000 pixels, a strip wider than 32000 pixels.
#pragma once

#include <string>
#include <vector>

#include "viz/skeleton.h"

namespace troupe::viz {

// One panel: figures drawn overlaid; figure 0 in grey ("truth"), figure k >= 1
// in series_colour(k - 1).
struct FigurePanel {
  std::string label;  // printed under the panel
  std::vector<StickFigure> figures;
};

// Panels side by side, left to right, all at one scale (the largest figure
// fits its panel). Each figure is centred in its panel on its root's
// horizontal coordinate and stands on a ground line at the panel's lowest y.
struct FigureStrip {
  using View = viz::View;
  std::string title;
  std::vector<std::string> legend;  // names of figure 0, 1, ... (e.g. "ground truth", "kcca")
  std::vector<FigurePanel> panels;
  View view = View::front;  // front: x right, y up; side: z right, y up
};

// PNG bytes of the strip: panel_width × panels wide (at most 32000 pixels),
// `height` high; panel_width and height each 100..8000 pixels.
std::string render_figure_strip_png(const FigureStrip& strip, int panel_width = 220, int height = 420);

// The same, written to `path` atomically (base::write_file_atomic).
void write_figure_strip_png(const FigureStrip& strip, const std::string& path, int panel_width = 220, int height = 420);

}  // namespace troupe::viz
