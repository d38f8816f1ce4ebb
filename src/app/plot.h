// PNG charts for reports and experiments: line charts, grouped bar charts and
// strips of stick figures (ground truth overlaid with a reconstruction).
//
// Every chart has a white background, a title, axis labels, a legend and the
// Okabe-Ito colour-blind-friendly palette (series_colour). Values that are not
// finite are skipped: they are never drawn, a line is broken where one is
// skipped, and a series of only such values counts as empty. Text is drawn
// with a sans font; bytes that are not UTF-8 are shown as \xNN.
//
// Errors (all base::Error, the message names the chart part at fault): an
// empty chart (no series, or no finite point), x and y of a series of
// different sizes, a bar series whose value count differs from the category
// count, an image size outside 100..8000 pixels, and a stick figure whose
// parent list is not one index in -1..joints-1 per joint or has no root.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "motion/vec.h"

namespace troupe::app::plot {

// A line chart series: points (x[i], y[i]) joined in the order given.
struct Series {
  std::string name;             // legend entry; no legend when every name is empty
  std::vector<double> x, y;     // x.size() == y.size()
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool log_x = false, log_y = false;  // log10 axes; points with a value <= 0 on a log axis are skipped
  bool points = false;                // draw a marker at each point as well as the lines
};

// One bar per category and series.
struct BarSeries {
  std::string name;
  std::vector<double> values;   // one value per category; non-finite values leave a gap
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> categories;  // x-axis labels; rotated, shrunk or cut with "…" when crowded
  std::vector<BarSeries> series;        // grouped bars, one colour per series, legend when named
  bool value_labels = false;            // print each value above (below, if negative) its bar when it fits
};

// A stick figure: joint positions (cm, y up) and, per joint, the index of its
// parent joint (-1 for the root). Bones join each joint to its parent.
struct StickFigure {
  std::vector<motion::Vec3> joints;
  std::vector<int> parents;     // parents.size() == joints.size()
};

// One panel: figures drawn overlaid; figure 0 in grey ("truth"), figure k >= 1
// in series_colour(k - 1).
struct FigurePanel {
  std::string label;            // printed under the panel
  std::vector<StickFigure> figures;
};

// Panels side by side, left to right, all at one scale (the largest figure
// fits its panel). Each figure is centred in its panel on its root's
// horizontal coordinate and stands on a ground line at the panel's lowest y.
struct FigureStrip {
  std::string title;
  std::vector<std::string> legend;  // names of figure 0, 1, ... (e.g. "ground truth", "kcca")
  std::vector<FigurePanel> panels;
  enum class View { Front, Side } view = View::Front;  // Front: x right, y up; Side: z right, y up
};

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// The colour of series i (Okabe-Ito: blue, vermillion, bluish green, orange,
// reddish purple, sky blue, black, yellow), repeating after 8.
Rgb series_colour(std::size_t i);

// The grey of figure 0 in a figure strip.
Rgb truth_colour();

// "Nice" tick positions covering [lo, hi]: multiples of a step 1, 2 or 5 × 10^k
// chosen to give about `target` intervals; the first tick is <= lo and the last
// >= hi (target is clamped to 1..500). A degenerate range (lo == hi) is widened
// around lo. Throws base::Error when lo or hi is not finite, lo > hi, or a
// tick would not be a finite double (a range reaching near ±1.8e308).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// PNG bytes of the chart; width and height in pixels, each 100..8000.
std::string render_line_chart_png(const LineChart& chart, int width = 960, int height = 540);
std::string render_bar_chart_png(const BarChart& chart, int width = 960, int height = 540);
// The strip is panel_width × panels wide (at most 32000 pixels).
std::string render_figure_strip_png(const FigureStrip& strip, int panel_width = 220, int height = 420);

// The same, written to `path` atomically (base::write_file_atomic).
void write_line_chart_png(const LineChart& chart, const std::string& path, int width = 960, int height = 540);
void write_bar_chart_png(const BarChart& chart, const std::string& path, int width = 960, int height = 540);
void write_figure_strip_png(const FigureStrip& strip, const std::string& path, int panel_width = 220,
                            int height = 420);

// Frees the process-wide caches cairo and fontconfig keep (fonts, the
// parsed font configuration), so LeakSanitizer reports only real leaks.
// Call it when done drawing; drawing again afterwards is allowed.
void free_caches();

}  // namespace troupe::app::plot
