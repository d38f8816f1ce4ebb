#include "viz/legend.h"

#include <algorithm>
#include <cmath>

#include "base/math.h"
#include "viz/canvas.h"

namespace troupe::viz {

using base::kPi;

double legend_width(cairo_t* cr, const Legend& l, double max_w, const Style& st) {
  if (l.entries.empty()) return 0;
  set_font(cr, st.legend);
  double w = 0;
  for (const auto& e : l.entries) w = std::max(w, text_width(cr, e.name));
  return std::min(max_w, w + l.swatch_w(st) + 6 * st.s + 2 * st.pad * 0.75);
}

void draw_swatch(cairo_t* cr, Swatch kind, base::Rgb c, double x, double y_mid, double w, const Style& st) {
  set_colour(cr, c);
  if (kind == Swatch::box) {
    cairo_rectangle(cr, x, y_mid - w / 2, w, w);
    cairo_fill(cr);
    return;
  }
  cairo_set_line_width(cr, st.line_w);
  cairo_move_to(cr, x, y_mid);
  cairo_line_to(cr, x + w, y_mid);
  cairo_stroke(cr);
  if (kind == Swatch::line_and_marker) {
    cairo_arc(cr, x + w / 2, y_mid, st.marker_r, 0, 2 * kPi);
    cairo_fill(cr);
  }
}

void draw_legend_box(cairo_t* cr, const Legend& l, double x, double y, double w, const Style& st) {
  if (l.entries.empty()) return;
  set_font(cr, st.legend);
  const double row = line_height(cr) * 1.35, inner = 0.75 * st.pad;
  const double h = row * static_cast<double>(l.entries.size()) + 2 * inner - (row - line_height(cr));
  set_colour(cr, kWhite);
  cairo_rectangle(cr, crisp(x), crisp(y), std::round(w), std::round(h));
  cairo_fill_preserve(cr);
  set_colour(cr, kLegendBorder);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  cairo_stroke(cr);
  const double sw = l.swatch_w(st), text_x = x + inner + sw + 6 * st.s;
  for (std::size_t i = 0; i < l.entries.size(); ++i) {
    const double mid = y + inner + row * static_cast<double>(i) + line_height(cr) / 2;
    draw_swatch(cr, l.swatch, l.entries[i].colour, x + inner, mid, sw, st);
    set_font(cr, st.legend);
    set_colour(cr, kText);
    draw_text(cr, fit_text(cr, l.entries[i].name, x + w - inner - text_x), text_x, mid, 0, 0.5);
  }
}

void draw_legend_row(cairo_t* cr, const Legend& l, double centre_x, double y, double max_w, const Style& st) {
  if (l.entries.empty()) return;
  const double sw = 22 * st.s, gap = 6 * st.s, space = 18 * st.s;
  Font f = st.legend;
  set_font(cr, f);
  const double n = static_cast<double>(l.entries.size());
  double total = (sw + gap) * n + space * (n - 1);
  for (const auto& e : l.entries) total += text_width(cr, e.name);
  if (total > max_w) f.size *= std::max(0.7, max_w / total);
  set_font(cr, f);
  const double name_max = std::max(10.0, (max_w - space * (n - 1)) / n - sw - gap);
  std::vector<std::string> shown;
  double w = space * (n - 1);
  for (const auto& e : l.entries)
    shown.push_back(fit_text(cr, e.name, name_max)), w += sw + gap + text_width(cr, shown.back());
  double x = centre_x - w / 2;
  const double mid = y + line_height(cr) / 2;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    draw_swatch(cr, l.swatch, l.entries[k].colour, x, mid, sw, st);
    set_colour(cr, kText);
    draw_text(cr, shown[k], x + sw + gap, mid, 0, 0.5);
    x += sw + gap + text_width(cr, shown[k]) + space;
  }
}

}  // namespace troupe::viz
