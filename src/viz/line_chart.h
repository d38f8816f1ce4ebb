// Line charts as PNG: series of (x, y) points joined by lines, on linear or
// log10 axes, with a white background, a title, axis labels, a legend of the
// named series and one Okabe-Ito colour per series (series_colour).
//
// Values that are not finite (and values <= 0 on a log axis) are skipped:
// they are never drawn, a line is broken where one is skipped, and a series
// of only such values counts as empty. Text is drawn with a sans font; bytes
// that are not UTF-8 are shown as \xNN.
//
// Errors (all base::Error, the message names the chart): an empty chart (no
// series, or no finite point), x and y of a series of different sizes, an
// image size outside 100..8000 pixels.
#pragma once

#include <string>
#include <vector>

namespace troupe::viz {

// A line chart series: points (x[i], y[i]) joined in the order given.
struct Series {
  std::string name;          // legend entry; no legend when every name is empty
  std::vector<double> x, y;  // x.size() == y.size()
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool log_x = false, log_y = false;  // log10 axes; points with a value <= 0 on a log axis are skipped
  bool points = false;                // draw a marker at each point as well as the lines
};

// PNG bytes of the chart; width and height in pixels, each 100..8000.
std::string render_line_chart_png(const LineChart& chart, int width = 960, int height = 540);

// The same, written to `path` atomically (base::write_file_atomic).
void write_line_chart_png(const LineChart& chart, const std::string& path, int width = 960, int height = 540);

}  // namespace troupe::viz
