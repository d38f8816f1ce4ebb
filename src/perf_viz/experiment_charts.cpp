#include "perf_viz/experiment_charts.h"

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "base/error.h"
#include "viz/bar_chart.h"
#include "viz/figure_strip.h"
#include "viz/line_chart.h"

namespace troupe::perf_viz {

namespace ex = perf::experiments;

namespace {

// The rows of the chart's table in the order it shows them.
std::vector<std::size_t> row_order(const ex::Table& t, const ex::Chart& c) {
  std::vector<std::size_t> order(t.rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (!c.sort_by.empty())
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return t.real(a, c.sort_by) < t.real(b, c.sort_by); });
  return order;
}

// The values of column `name` of the rows in that order; the row indices when name is empty.
std::vector<double> values(const ex::Table& t, const std::vector<std::size_t>& order, const std::string& name) {
  std::vector<double> v;
  for (std::size_t r : order) v.push_back(name.empty() ? static_cast<double>(r) : t.real(r, name));
  return v;
}

viz::BarChart bar_chart(const ex::Table& t, const ex::Chart& c) {
  const auto order = row_order(t, c);
  viz::BarChart b{c.title, c.y_label, {}, {}, c.value_labels};
  for (std::size_t r : order) b.categories.push_back(t.rows[r].label);
  for (const auto& s : c.series) b.series.push_back({s.name, values(t, order, s.y)});
  return b;
}

viz::LineChart line_chart(const ex::Table& t, const ex::Chart& c) {
  const auto order = row_order(t, c);
  viz::LineChart l{c.title, c.x_label, c.y_label, {}, c.log_x, c.log_y, c.points};
  for (const auto& s : c.series) l.series.push_back({s.name, values(t, order, s.x), values(t, order, s.y)});
  return l;
}

viz::FigureStrip figure_strip(const ex::Chart& c) {
  viz::FigureStrip strip;
  strip.title = c.title;
  strip.legend = c.poses.legend;
  for (const auto& p : c.poses.panels) {
    viz::FigurePanel panel;
    panel.label = p.label;
    for (const auto& joints : p.figures) panel.figures.push_back({joints, c.poses.parents});
    strip.panels.push_back(std::move(panel));
  }
  return strip;
}

}  // namespace

void write_experiment_charts(const ex::Outcome& o, const std::string& dir) {
  for (const ex::Chart& c : o.charts) {
    const std::string path = (std::filesystem::path(dir) / c.file).string();
    if (c.kind == ex::Chart::Kind::poses) {
      viz::write_figure_strip_png(figure_strip(c), path);
      continue;
    }
    if (c.table >= o.tables.size()) throw base::Error(c.file + ": no table " + std::to_string(c.table));
    const ex::Table& t = o.tables[c.table];
    if (c.kind == ex::Chart::Kind::bar)
      viz::write_bar_chart_png(bar_chart(t, c), path, c.width, c.height);
    else
      viz::write_line_chart_png(line_chart(t, c), path, c.width, c.height);
  }
}

}  // namespace troupe::perf_viz
