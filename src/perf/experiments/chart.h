// The charts of an experiment, described as data: which table, which columns,
// the titles. The app draws them (PNG, app/plot.h); this library has no
// drawing code.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "motion/vec.h"

namespace troupe::perf::experiments {

// One series of a chart: the values of column `y` (and, in a line chart, the
// x of each point from column `x`, or the row index when x is empty).
struct ChartSeries {
  std::string name;  // legend entry; no legend when every name is empty
  std::string x, y;  // column names of the chart's table
};

// Stick figures at a few frames (ground truth and reconstructions overlaid).
struct PoseStrip {
  std::vector<std::string> legend;  // names of figure 0 (the truth), 1, ...
  std::vector<int> parents;         // per joint, its parent joint (-1: the root)
  struct Panel {
    std::string label;                               // under the panel ("frame 12")
    std::vector<std::vector<motion::Vec3>> figures;  // per figure, the joint positions (cm, y up)
  };
  std::vector<Panel> panels;
};

struct Chart {
  enum class Kind {
    bar,    // one category per row (its label), one bar series per `series` (their y)
    line,   // one line per `series` over the rows
    poses,  // `poses` (no table)
  };
  Kind kind = Kind::bar;
  std::string file;       // PNG file name in the output folder
  std::size_t table = 0;  // index into Outcome::tables
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  std::string sort_by;        // Bar: categories in ascending order of this column (stable); "" as the rows
  bool value_labels = false;  // Bar: each value printed above its bar
  bool log_x = false, log_y = false, points = false;  // Line
  int width = 960, height = 540;  // pixels of a Bar or Line chart (a Poses strip: 220 per panel × 420)
  PoseStrip poses;
};

// The usual chart of an experiment: a bar per row of table 0, its mean joint
// angle error (mjae_deg, °), the value printed above.
inline Chart angle_bar_chart(std::string file, std::string title) {
  Chart c;
  c.file = std::move(file);
  c.title = std::move(title);
  c.y_label = "mean joint angle error (°)";
  c.series = {{"", "", "mjae_deg"}};
  c.value_labels = true;
  return c;
}

}  // namespace troupe::perf::experiments
