// The frame of a crowd picture, shared by the top view and the time view:
// sizes that grow with the image, the layout (a title band on top, the plot
// area below it with the axis labels left and below), the header (title,
// counts line, legend of marks), the axes with their grid, the plot frame
// and the scale bar. Positions and sizes in pixels; view points (metres, or
// seconds and track rows) map to pixels through CrowdPicture.
// Internal to troupe_crowd_viz.
#pragma once

#include <cairo.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "base/colour.h"
#include "base/vec2.h"
#include "crowd/scene.h"
#include "crowd_viz/render.h"
#include "viz/style.h"
#include "viz/text.h"

namespace troupe::crowd_viz {

inline constexpr base::Rgb kSubtext{0x55, 0x55, 0x55};  // counts, legend, tick labels
inline constexpr double kCageFillAlpha = 0.12;

// A bounding box of view points (empty: +inf .. -inf).
struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(base::Vec2 p) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

// Throws base::Error when `b` reaches beyond ±1e9 (metres or seconds): too large to draw.
void check_box(const Box& b, const char* what);

// Sizes in pixels for one image; `s` grows them with the image (1 at 1200 × 900).
struct Style {
  Style(int width, int height) : s(viz::style_scale(width, height, 1200, 900)) {}
  double s;
  double pad() const { return 14 * s; }
  viz::Font title_font() const { return {16 * s, true}; }
  viz::Font text_font() const { return {12 * s}; }
  viz::Font tick_font() const { return {11 * s}; }
};

// The picture's parts: the title band at the top, the plot area below it
// (axis labels left and below).
struct Layout {
  double title_y = 0, counts_y = 0, legend_y = 0;  // text tops
  bool legend_own_line = false;
  double left = 0, top = 0, right = 0, bottom = 0;  // plot area, pixels
  double w() const { return right - left; }
  double h() const { return bottom - top; }
};

// A legend entry: its mark and its words.
enum class Mark { paths, start, before, obstacle, cage, collision, track };
struct LegendEntry {
  Mark mark;
  std::string text;
};

// Throws base::Error when the image is too small for the picture.
Layout make_layout(cairo_t* cr, int width, int height, const std::string& title, const std::vector<LegendEntry>& legend,
                   const Style& st);

// The title and the counts line at the top left, the legend at the top right.
void draw_header(cairo_t* cr, const Layout& l, const std::string& title, const std::string& counts,
                 const std::vector<LegendEntry>& legend, int width, const Style& st);

// A round tick step for [lo, hi] drawn over `pixels`, ticks at least min_gap_px apart.
double tick_step(double lo, double hi, double pixels, double min_gap_px);

// The grid, the tick labels and the axis names of a plot area showing
// [x0, x1] × [y0, y1] through `pic`'s mapping, ticks every xstep and ystep.
void draw_axes(cairo_t* cr, const Layout& l, const CrowdPicture& pic, double x0, double x1, double xstep, double y0,
               double y1, double ystep, const std::string& x_name, const std::string& y_name, const Style& st);

// The frame around the plot area.
void draw_frame(cairo_t* cr, const Layout& l);

// Restricts drawing to the plot area.
void clip_to(cairo_t* cr, const Layout& l);

// A scale bar of a round length, about a sixth of the plot wide, under the
// plot's bottom-left corner (beside the x axis name), labelled on its right.
void draw_scale_bar(cairo_t* cr, const Layout& l, double px_per_m, const Style& st);

// The counts line: characters, path points, interactions, what was drawn, and the collisions when `collisions`.
std::string counts_line(const crowd::Scene& s, const crowd::Scene* before, const CrowdPicture& pic, bool collisions,
                        double radius);

}  // namespace troupe::crowd_viz
