// Grouped bar charts as PNG: one bar per category and series, grouped by
// category along x, from 0 to the value on a linear y axis; a white
// background, a title, a y label, a legend of the named series and one
// Okabe-Ito colour per series (series_colour). Crowded category labels are
// rotated (45° or 90°), shrunk, thinned or cut with "…". Text is drawn with
// a sans font; bytes that are not UTF-8 are shown as \xNN.
//
// Errors (all base::Error, the message names the chart): no series, no
// categories or no finite value, a series whose value count differs from the
// category count, an image size outside 100..8000 pixels.
#pragma once

#include <string>
#include <vector>

namespace troupe::viz {

struct BarSeries {
  std::string name;
  std::vector<double> values;  // one value per category; non-finite values leave a gap
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> categories;  // x-axis labels; rotated, shrunk or cut with "…" when crowded
  std::vector<BarSeries> series;        // grouped bars, one colour per series, legend when named
  bool value_labels = false;            // print each value above (below, if negative) its bar when it fits
};

// PNG bytes of the chart; width and height in pixels, each 100..8000.
std::string render_bar_chart_png(const BarChart& chart, int width = 960, int height = 540);

// The same, written to `path` atomically (base::write_file_atomic).
void write_bar_chart_png(const BarChart& chart, const std::string& path, int width = 960, int height = 540);

}  // namespace troupe::viz
