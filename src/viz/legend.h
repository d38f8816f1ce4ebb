// Chart legends: a vertical list in a white box beside the plot (line and
// bar charts) or one centred row (figure strips). Each entry is a swatch in
// its colour and a name; names that do not fit are cut with "…". Positions
// and widths in pixels.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "base/colour.h"
#include "viz/style.h"

namespace troupe::viz {

enum class Swatch { line, line_and_marker, box };

struct LegendEntry {
  std::string name;
  base::Rgb colour;
};

struct Legend {
  std::vector<LegendEntry> entries;  // no legend when empty
  Swatch swatch = Swatch::line;
  double swatch_w(const Style& st) const { return (swatch == Swatch::box ? 12 : 24) * st.s; }
};

// Width of the legend box, at most max_w; 0 when there is no legend.
double legend_width(cairo_t* cr, const Legend& l, double max_w, const Style& st);

// A swatch `w` wide starting at x, centred vertically on y_mid.
void draw_swatch(cairo_t* cr, Swatch kind, base::Rgb c, double x, double y_mid, double w, const Style& st);

// A vertical legend in a white box w wide whose top-left corner is (x, y).
void draw_legend_box(cairo_t* cr, const Legend& l, double x, double y, double w, const Style& st);

// A horizontal legend row centred on centre_x, with its top at y; fonts shrink and names are cut to fit max_w.
void draw_legend_row(cairo_t* cr, const Legend& l, double centre_x, double y, double max_w, const Style& st);

}  // namespace troupe::viz
