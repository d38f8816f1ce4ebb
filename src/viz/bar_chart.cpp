#include "viz/bar_chart.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "base/file_io.h"
#include "base/math.h"
#include "viz/axes.h"
#include "viz/canvas.h"
#include "viz/legend.h"

namespace troupe::viz {

namespace {

using base::kPi;

void check_bars(const BarChart& c) {
  const std::string name = chart_name("bar chart", c.title);
  if (c.series.empty()) throw base::Error(name + ": nothing to plot (no series)");
  if (c.categories.empty()) throw base::Error(name + ": nothing to plot (no categories)");
  bool any = false;
  for (const BarSeries& s : c.series) {
    if (s.values.size() != c.categories.size())
      throw base::Error(name + ": series '" + printable(s.name) + "' has " + std::to_string(s.values.size()) +
                        " values for " + std::to_string(c.categories.size()) + " categories");
    any = any || std::any_of(s.values.begin(), s.values.end(), [](double v) { return std::isfinite(v); });
  }
  if (!any) throw base::Error(name + ": nothing to plot (no finite value)");
}

// A bar's value: about three significant digits, no exponent below a million.
std::string format_value(double v) {
  if (std::fabs(v) >= 1e6 || (v != 0 && std::fabs(v) < 1e-3)) return format_general(v, 3);
  if (std::fabs(v) >= 100) return format_fixed(v, 0);
  return format_general(v, 3);
}

// The value range of the bars, always including 0; headroom for value labels.
Extent bar_extent(const BarChart& c) {
  Extent e;
  e.y0 = 0, e.y1 = 0;
  for (const BarSeries& s : c.series)
    for (double v : s.values)
      if (std::isfinite(v)) e.y0 = std::min(e.y0, v), e.y1 = std::max(e.y1, v);
  if (c.value_labels) {
    const double room = 0.08 * (e.y1 - e.y0);
    if (e.y1 > 0) e.y1 += room;
    if (e.y0 < 0) e.y0 -= room;
  }
  return e;
}

Legend bar_legend(const BarChart& c) {
  Legend l;
  l.swatch = Swatch::box;
  for (std::size_t i = 0; i < c.series.size(); ++i)
    if (!c.series[i].name.empty()) l.entries.push_back({c.series[i].name, series_colour(i)});
  return l;
}

// How the category labels are drawn: font size, angle (0, 45° or 90°), labels
// (cut to fit), every how many to print, and the height they take below the plot.
struct CategoryLabels {
  double size = 12, angle = 0;
  std::vector<std::string> text;
  std::size_t stride = 1;
  double height = 0;
};

double widest(cairo_t* cr, const std::vector<std::string>& v) {
  double w = 0;
  for (const auto& s : v) w = std::max(w, text_width(cr, s));
  return w;
}

// Horizontal when they fit (shrinking the font a little), else 45°, else 90°
// (thinned when even that is too crowded). Rotated labels longer than max_len are cut.
CategoryLabels category_labels(cairo_t* cr, const std::vector<std::string>& cats, double group_w, double max_len,
                               const Style& st) {
  CategoryLabels l;
  for (double f = 1.0; f >= 0.8 - 1e-9; f -= 0.1) {
    set_font(cr, {st.tick.size * f});
    if (widest(cr, cats) <= group_w - 4 * st.s) {
      l.size = st.tick.size * f;
      l.text.assign(cats.begin(), cats.end());
      l.height = line_height(cr);
      return l;
    }
  }
  l.size = st.tick.size;
  set_font(cr, {l.size});
  const double diag = std::sin(kPi / 4);
  l.angle = line_height(cr) * 1.1 <= group_w * diag ? kPi / 4 : kPi / 2;
  const double spacing = l.angle == kPi / 2 ? group_w : group_w * diag;
  l.size = std::max(7 * st.s, std::min(l.size, l.size * spacing / (line_height(cr) * 1.1)));
  set_font(cr, {l.size});
  const double lh = line_height(cr);
  l.stride = lh * 1.05 <= spacing ? 1 : static_cast<std::size_t>(std::ceil(lh * 1.05 / std::max(spacing, 1e-9)));
  for (const auto& c : cats) l.text.push_back(fit_text(cr, c, max_len));
  l.height = widest(cr, l.text) * std::sin(l.angle) + lh * std::cos(l.angle);
  return l;
}

struct BarLayout {
  Frame frame;
  CategoryLabels labels;
  double group_w() const { return frame.plot.w() / static_cast<double>(labels.text.size()); }
};

// Margins depend on each other (y tick labels → plot width → category labels →
// plot height → y ticks), so settle them in a few passes.
BarLayout bar_layout(cairo_t* cr, const BarChart& c, double legend_w, double w, double h, const Style& st) {
  const Extent e = bar_extent(c);
  BarLayout b;
  Frame& f = b.frame;
  f.plot.y0 = st.pad + title_height(cr, c.title, st) + 0.25 * st.pad;
  f.plot.y1 = h - st.pad - 3 * line_height(cr, st.tick);
  f.plot.x1 = w - st.pad - (legend_w > 0 ? legend_w + st.pad : 0);
  f.x = Axis{0, static_cast<double>(c.categories.size()), {}, {}};
  double left_extra = 0;
  for (int pass = 0; pass < 3; ++pass) {
    f.y = linear_axis(e.y0, e.y1, tick_target(f.plot.h(), 50 * st.s));
    f.plot.x0 = std::max(y_axis_margin(cr, f.y, !c.y_label.empty(), st), left_extra);
    const double gw = f.plot.w() / static_cast<double>(c.categories.size());
    const double max_len = std::max(40 * st.s, 0.35 * h);
    b.labels = category_labels(cr, c.categories, gw, max_len, st);
    // A slanted first label reaches left of its category by about its length × cos 45°.
    if (b.labels.angle > 0 && b.labels.angle < kPi / 2) {
      set_font(cr, {b.labels.size});
      left_extra =
          std::min(0.3 * w, st.pad + text_width(cr, b.labels.text.front()) * std::cos(b.labels.angle) - gw / 2);
    }
    f.plot.y1 = h - st.pad - b.labels.height - st.tick_len - 2 * st.s;
  }
  return b;
}

void draw_category_labels(cairo_t* cr, const BarLayout& b, const Style& st) {
  set_font(cr, {b.labels.size});
  set_colour(cr, kText);
  const double y = b.frame.plot.y1 + st.tick_len;
  for (std::size_t i = 0; i < b.labels.text.size(); i += b.labels.stride) {
    const double x = b.frame.plot.x0 + b.group_w() * (static_cast<double>(i) + 0.5);
    if (b.labels.angle == 0)
      draw_text(cr, b.labels.text[i], x, y + 2 * st.s, 0.5, 0);
    else
      draw_text(cr, b.labels.text[i], x, y + 0.4 * line_height(cr) * std::cos(b.labels.angle), 1, 0.5, -b.labels.angle);
  }
}

void draw_value_label(cairo_t* cr, double v, double x_mid, double bar_w, double y_end, const Style& st) {
  set_font(cr, st.value);
  const std::string t = format_value(v);
  if (text_width(cr, t) > bar_w + 4 * st.s) return;
  set_colour(cr, kText);
  draw_text(cr, t, x_mid, v >= 0 ? y_end - 2 * st.s : y_end + 2 * st.s, 0.5, v >= 0 ? 1 : 0);
}

void draw_bars(cairo_t* cr, const BarLayout& b, const BarChart& c, const Style& st) {
  const Scale sy = b.frame.sy();
  const double gw = b.group_w(), bar_w = 0.8 * gw / static_cast<double>(c.series.size());
  const double gap = bar_w > 6 * st.s ? std::max(1.0, st.s) : 0;
  for (std::size_t k = 0; k < c.series.size(); ++k)
    for (std::size_t i = 0; i < c.categories.size(); ++i) {
      const double v = c.series[k].values[i];
      if (!std::isfinite(v)) continue;
      const double x = b.frame.plot.x0 + gw * (static_cast<double>(i) + 0.1) + bar_w * static_cast<double>(k);
      const double y0 = sy(0), y1 = sy(v);
      set_colour(cr, series_colour(k));
      cairo_rectangle(cr, x + gap / 2, std::min(y0, y1), bar_w - gap, std::fabs(y1 - y0));
      cairo_fill(cr);
      if (c.value_labels) draw_value_label(cr, v, x + bar_w / 2, bar_w - gap, y1, st);
    }
}

}  // namespace

std::string render_bar_chart_png(const BarChart& chart, int width, int height) {
  check_size(width, height, "bar chart");
  check_bars(chart);
  Canvas canvas(width, height, kWhite);
  cairo_t* cr = canvas.cr();
  const Style st = style_for(width, height, 960, 540);
  const Legend legend = bar_legend(chart);
  const double legend_w = legend_width(cr, legend, 0.3 * width, st);
  const BarLayout b = bar_layout(cr, chart, legend_w, width, height, st);
  draw_grid(cr, b.frame, false, st);
  draw_bars(cr, b, chart, st);
  draw_zero_line(cr, b.frame, st);
  draw_plot_border(cr, b.frame.plot, st);
  draw_y_ticks(cr, b.frame, st);
  draw_category_labels(cr, b, st);
  draw_y_label(cr, chart.y_label, b.frame.plot, st);
  draw_title(cr, chart.title, width / 2.0, width - 2 * st.pad, st);
  draw_legend_box(cr, legend, b.frame.plot.x1 + st.pad, b.frame.plot.y0, legend_w, st);
  return canvas.png();
}

void write_bar_chart_png(const BarChart& chart, const std::string& path, int width, int height) {
  base::write_file_atomic(path, render_bar_chart_png(chart, width, height));
}

}  // namespace troupe::viz
