#include "viz/line_chart.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "base/error.h"
#include "base/file_io.h"
#include "base/math.h"
#include "viz/axes.h"
#include "viz/canvas.h"
#include "viz/legend.h"

namespace troupe::viz {

namespace {

using base::kPi;

struct Point {
  double x, y;
};
using Run = std::vector<Point>;  // consecutive drawable points, in axis units

std::optional<double> axis_value(double v, bool log) {
  if (!std::isfinite(v) || (log && v <= 0)) return std::nullopt;
  return log ? std::log10(v) : v;
}

// The drawable runs of a series: lines break wherever a point is skipped.
std::vector<Run> series_runs(const Series& s, bool log_x, bool log_y) {
  std::vector<Run> runs(1);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const auto x = axis_value(s.x[i], log_x), y = axis_value(s.y[i], log_y);
    if (x && y)
      runs.back().push_back({*x, *y});
    else if (!runs.back().empty())
      runs.emplace_back();
  }
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

// The runs of every series, after checking the chart has something to draw.
std::vector<std::vector<Run>> chart_runs(const LineChart& c) {
  const std::string name = chart_name("line chart", c.title);
  if (c.series.empty()) throw base::Error(name + ": nothing to plot (no series)");
  std::vector<std::vector<Run>> all;
  bool any = false;
  for (const Series& s : c.series) {
    if (s.x.size() != s.y.size())
      throw base::Error(name + ": series '" + printable(s.name) + "' has " + std::to_string(s.x.size()) +
                        " x values but " + std::to_string(s.y.size()) + " y values");
    all.push_back(series_runs(s, c.log_x, c.log_y));
    any = any || !all.back().empty();
  }
  if (!any)
    throw base::Error(name + ": nothing to plot (no finite point" +
                      std::string(c.log_x || c.log_y ? ", or none > 0 on the log axes)" : ")"));
  return all;
}

Extent runs_extent(const std::vector<std::vector<Run>>& all) {
  Extent e;
  for (const auto& runs : all)
    for (const Run& r : runs)
      for (const Point& p : r) {
        e.x0 = std::min(e.x0, p.x), e.x1 = std::max(e.x1, p.x);
        e.y0 = std::min(e.y0, p.y), e.y1 = std::max(e.y1, p.y);
      }
  return e;
}

Legend line_legend(const LineChart& c) {
  Legend l;
  l.swatch = c.points ? Swatch::line_and_marker : Swatch::line;
  for (std::size_t i = 0; i < c.series.size(); ++i)
    if (!c.series[i].name.empty()) l.entries.push_back({c.series[i].name, series_colour(i)});
  return l;
}

// Plot area and axes: vertical margins first, then the y axis, whose labels set the left margin.
Frame line_frame(cairo_t* cr, const LineChart& c, const Extent& e, double legend_w, double w, double h,
                 const Style& st) {
  Frame f;
  f.plot.y0 = st.pad + title_height(cr, c.title, st) + 0.25 * st.pad;
  f.plot.y1 = h - st.pad - (c.x_label.empty() ? 0 : line_height(cr, st.label) + 0.5 * st.pad) -
              line_height(cr, st.tick) - st.tick_len - 2 * st.s;
  f.y = make_axis(e.y0, e.y1, c.log_y, tick_target(f.plot.h(), 50 * st.s));
  f.plot.x0 = y_axis_margin(cr, f.y, !c.y_label.empty(), st);
  f.plot.x1 = w - st.pad - (legend_w > 0 ? legend_w + st.pad : 0);
  f.x = make_axis(e.x0, e.x1, c.log_x, tick_target(f.plot.w(), 90 * st.s));
  set_font(cr, st.tick);
  if (legend_w <= 0) f.plot.x1 = std::min(f.plot.x1, w - 2 * st.s - text_width(cr, f.x.major.back().label) / 2);
  return f;
}

void draw_runs(cairo_t* cr, const Frame& f, const std::vector<Run>& runs, bool points, base::Rgb colour,
               const Style& st) {
  const Scale sx = f.sx(), sy = f.sy();
  set_colour(cr, colour);
  cairo_set_line_width(cr, st.line_w);
  for (const Run& r : runs) {
    for (const Point& p : r) cairo_line_to(cr, sx(p.x), sy(p.y));
    cairo_stroke(cr);
    if (!points && r.size() != 1) continue;  // a lone point would be invisible without a marker
    for (const Point& p : r) {
      cairo_arc(cr, sx(p.x), sy(p.y), st.marker_r, 0, 2 * kPi);
      cairo_fill(cr);
    }
  }
}

void draw_all_runs(cairo_t* cr, const Frame& f, const std::vector<std::vector<Run>>& all, bool points,
                   const Style& st) {
  cairo_save(cr);
  const double m = st.marker_r + st.line_w;
  cairo_rectangle(cr, f.plot.x0 - m, f.plot.y0 - m, f.plot.w() + 2 * m, f.plot.h() + 2 * m);
  cairo_clip(cr);
  for (std::size_t i = 0; i < all.size(); ++i) draw_runs(cr, f, all[i], points, series_colour(i), st);
  cairo_restore(cr);
}

}  // namespace

std::string render_line_chart_png(const LineChart& chart, int width, int height) {
  check_size(width, height, "line chart");
  const auto runs = chart_runs(chart);
  Canvas canvas(width, height, kWhite);
  cairo_t* cr = canvas.cr();
  const Style st = style_for(width, height, 960, 540);
  const Legend legend = line_legend(chart);
  const double legend_w = legend_width(cr, legend, 0.3 * width, st);
  const Frame f = line_frame(cr, chart, runs_extent(runs), legend_w, width, height, st);
  draw_grid(cr, f, true, st);
  draw_all_runs(cr, f, runs, chart.points, st);
  draw_plot_border(cr, f.plot, st);
  draw_x_ticks(cr, f, st);
  draw_y_ticks(cr, f, st);
  draw_x_label(cr, chart.x_label, f.plot, height, st);
  draw_y_label(cr, chart.y_label, f.plot, st);
  draw_title(cr, chart.title, width / 2.0, width - 2 * st.pad, st);
  draw_legend_box(cr, legend, f.plot.x1 + st.pad, f.plot.y0, legend_w, st);
  return canvas.png();
}

void write_line_chart_png(const LineChart& chart, const std::string& path, int width, int height) {
  base::write_file_atomic(path, render_line_chart_png(chart, width, height));
}

}  // namespace troupe::viz
