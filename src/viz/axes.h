// Chart axes: "nice" tick positions, linear and log10 axes with labelled
// major and unlabelled minor ticks, the mapping from axis units to pixels,
// and drawing the grid, the plot border, the ticks and the axis labels.
// Axis units are the data's values (their log10 on a log axis); pixels have
// (0, 0) at the top-left corner, y down.
#pragma once

#include <cairo.h>

#include <limits>
#include <string>
#include <vector>

#include "viz/style.h"

namespace troupe::viz {

// "Nice" tick positions covering [lo, hi]: multiples of a step 1, 2 or 5 × 10^k
// chosen to give about `target` intervals; the first tick is <= lo and the last
// >= hi (target is clamped to 1..500). A degenerate range (lo == hi) is widened
// around lo. Throws base::Error when lo or hi is not finite, lo > hi, or a
// tick would not be a finite double (a range reaching near ±1.8e308).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// A rectangle in pixels.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

// The range of the data in axis units (empty: +inf .. -inf).
struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
};

struct Tick {
  double at = 0;  // axis units (log10 of the value on a log axis)
  std::string label;
};

// An axis: its range in axis units, labelled ticks and unlabelled minor ticks.
struct Axis {
  double lo = 0, hi = 1;
  std::vector<Tick> major;
  std::vector<double> minor;
};

Axis linear_axis(double lo, double hi, int target);
// A log10 axis over whole decades; lo and hi are log10 of the values.
Axis log_axis(double lo, double hi, int target);
Axis make_axis(double lo, double hi, bool log, int target);

// About one tick per `per_tick` pixels, 2 to 10 intervals.
int tick_target(double length, double per_tick);

// The widest label of `a` in the current font, pixels.
double widest_label(cairo_t* cr, const Axis& a);

// Maps axis units to pixels.
struct Scale {
  double d0, d1, p0, p1;
  double operator()(double v) const { return p0 + (v - d0) * (p1 - p0) / (d1 - d0); }
};

// A plot area (pixels) and its two axes.
struct Frame {
  Rect plot;
  Axis x, y;
  Scale sx() const { return {x.lo, x.hi, plot.x0, plot.x1}; }
  Scale sy() const { return {y.lo, y.hi, plot.y1, plot.y0}; }
};

// Light lines at the y ticks (and at the x ticks when vertical_lines).
void draw_grid(cairo_t* cr, const Frame& f, bool vertical_lines, const Style& st);
void draw_plot_border(cairo_t* cr, const Rect& r, const Style& st);
// A line across the plot at y = 0.
void draw_zero_line(cairo_t* cr, const Frame& f, const Style& st);

// Ticks and their labels below (x) or left of (y) the plot; labels are
// thinned so that neighbours do not touch.
void draw_x_ticks(cairo_t* cr, const Frame& f, const Style& st);
void draw_y_ticks(cairo_t* cr, const Frame& f, const Style& st);

// The axis names: centred under the plot at the image's bottom (image_h
// pixels high), and turned up along the left edge.
void draw_x_label(cairo_t* cr, const std::string& label, const Rect& plot, double image_h, const Style& st);
void draw_y_label(cairo_t* cr, const std::string& label, const Rect& plot, const Style& st);

// Left margin for the y axis: label, tick labels, ticks (pixels).
double y_axis_margin(cairo_t* cr, const Axis& y, bool has_label, const Style& st);

}  // namespace troupe::viz
