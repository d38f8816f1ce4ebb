#include "viz/figure_strip.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/error.h"
#include "base/file_io.h"
#include "viz/canvas.h"
#include "viz/legend.h"

namespace troupe::viz {

namespace {

constexpr long long kMaxStripWidth = 32000;  // pixels
constexpr base::Rgb kGround{0xC8, 0xC8, 0xC8};
constexpr base::Rgb kSeparator{0xEE, 0xEE, 0xEE};

std::string figure_name(std::size_t panel, const std::string& label, std::size_t figure) {
  return "figure strip panel " + std::to_string(panel + 1) + (label.empty() ? "" : " ('" + printable(label) + "')") +
         " figure " + std::to_string(figure);
}

void check_strip(const FigureStrip& s) {
  const std::string name = chart_name("figure strip", s.title);
  if (s.panels.empty()) throw base::Error(name + ": nothing to plot (no panels)");
  bool any = false;
  for (std::size_t p = 0; p < s.panels.size(); ++p)
    for (std::size_t k = 0; k < s.panels[p].figures.size(); ++k) {
      const StickFigure& f = s.panels[p].figures[k];
      check_figure(f, figure_name(p, s.panels[p].label, k));
      any = any || has_finite_joint(f);
    }
  if (!any) throw base::Error(name + ": nothing to plot (no finite joint position)");
}

// Over the finite joints of a panel (cm): lowest and highest v, widest |h - centre|.
struct PanelExtent {
  double ground = std::numeric_limits<double>::infinity(), top = -ground, half_w = 0;
  bool empty() const { return ground > top; }
};

PanelExtent panel_extent(const FigurePanel& p, View view) {
  PanelExtent e;
  for (const StickFigure& f : p.figures) {
    if (!has_finite_joint(f)) continue;
    const double c = figure_centre(f, view);
    for (const auto& j : f.joints) {
      if (!motion::is_finite(j)) continue;
      const Flat q = project(j, view);
      e.ground = std::min(e.ground, q.v), e.top = std::max(e.top, q.v);
      e.half_w = std::max(e.half_w, std::fabs(q.h - c));
    }
  }
  return e;
}

// Pixels per cm so that the largest figure of any panel fits its area.
double strip_scale(const std::vector<PanelExtent>& ext, double area_w, double area_h) {
  double half_w = 0, tall = 0;
  for (const auto& e : ext)
    if (!e.empty()) half_w = std::max(half_w, e.half_w), tall = std::max(tall, e.top - e.ground);
  const double inf = std::numeric_limits<double>::infinity();
  const double s = std::min(half_w > 0 ? area_w / (2 * half_w) : inf, tall > 0 ? area_h / tall : inf);
  return std::isfinite(s) ? s : 1.0;
}

void draw_ground(cairo_t* cr, double x0, double x1, double y, const Style& st) {
  set_colour(cr, kGround);
  cairo_set_line_width(cr, 1.5 * st.s);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_stroke(cr);
}

void draw_panel_separator(cairo_t* cr, double x, double y0, double y1, const Style& st) {
  set_colour(cr, kSeparator);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  cairo_move_to(cr, crisp(x), y0);
  cairo_line_to(cr, crisp(x), y1);
  cairo_stroke(cr);
}

// Where the parts of the strip go (pixels).
struct StripLayout {
  double panel_w, legend_y, area_top, area_bottom, margin, label_y;
};

StripLayout strip_layout(cairo_t* cr, const FigureStrip& s, double panel_w, double h, const Style& st) {
  StripLayout l{};
  l.panel_w = panel_w;
  l.legend_y = st.pad + title_height(cr, s.title, st);
  l.area_top = l.legend_y + (s.legend.empty() ? 0 : line_height(cr, st.legend) + st.pad);
  l.label_y = h - st.pad;
  l.area_bottom = l.label_y - line_height(cr, st.label) - st.pad;
  l.margin = 10 * st.s;
  return l;
}

void draw_panel(cairo_t* cr, const FigureStrip& s, std::size_t i, const PanelExtent& e, double scale,
                const StripLayout& l, const Style& st) {
  const FigurePanel& p = s.panels[i];
  const double x0 = l.panel_w * static_cast<double>(i), x_mid = x0 + l.panel_w / 2;
  if (i > 0) draw_panel_separator(cr, x0, l.area_top, l.area_bottom + l.margin, st);
  if (!e.empty()) {
    const double y_ground = l.area_bottom;
    draw_ground(cr, x0 + l.margin, x0 + l.panel_w - l.margin, y_ground, st);
    for (std::size_t k = 0; k < p.figures.size(); ++k) {
      const StickFigure& f = p.figures[k];
      if (!has_finite_joint(f)) continue;
      draw_figure(cr, f, {x_mid, y_ground, e.ground, scale, figure_centre(f, s.view), s.view}, k, st);
    }
  }
  set_colour(cr, kText);
  const std::string label = fit_font(cr, p.label, st.label, l.panel_w - 2 * st.s * 4);
  draw_text(cr, label, x_mid, l.label_y, 0.5, 1);
}

Legend strip_legend(const FigureStrip& s) {
  Legend l;
  for (std::size_t k = 0; k < s.legend.size(); ++k) l.entries.push_back({s.legend[k], figure_colour(k)});
  return l;
}

}  // namespace

std::string render_figure_strip_png(const FigureStrip& strip, int panel_width, int height) {
  check_size(panel_width, height, "figure strip panel");
  const long long total = static_cast<long long>(panel_width) * static_cast<long long>(strip.panels.size());
  if (total > kMaxStripWidth)
    throw base::Error("figure strip of " + std::to_string(strip.panels.size()) + " panels would be " +
                      std::to_string(total) + " pixels wide, more than " + std::to_string(kMaxStripWidth));
  check_strip(strip);
  const int width = static_cast<int>(total);
  Canvas canvas(width, height, kWhite);
  cairo_t* cr = canvas.cr();
  const Style st = style_for(panel_width, height, 220, 420);
  const StripLayout l = strip_layout(cr, strip, panel_width, height, st);
  std::vector<PanelExtent> ext;
  for (const auto& p : strip.panels) ext.push_back(panel_extent(p, strip.view));
  const double scale = strip_scale(ext, panel_width - 2 * l.margin, l.area_bottom - l.area_top - l.margin);
  for (std::size_t i = 0; i < strip.panels.size(); ++i) draw_panel(cr, strip, i, ext[i], scale, l, st);
  draw_title(cr, strip.title, width / 2.0, width - 2 * st.pad, st);
  draw_legend_row(cr, strip_legend(strip), width / 2.0, l.legend_y, width - 2 * st.pad, st);
  return canvas.png();
}

void write_figure_strip_png(const FigureStrip& strip, const std::string& path, int panel_width, int height) {
  base::write_file_atomic(path, render_figure_strip_png(strip, panel_width, height));
}

}  // namespace troupe::viz
