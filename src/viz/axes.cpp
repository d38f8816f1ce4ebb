#include "viz/axes.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "base/math.h"
#include "viz/canvas.h"

namespace troupe::viz {

namespace {

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

// A tick label: as many decimals as the step needs, exponent form for very large or small numbers.
std::string format_tick(double v, double step) {
  if (std::fabs(v) < step * 1e-6) v = 0;
  const double mag = std::max(std::fabs(v), step);
  if (mag >= 1e6 || step < 1e-4) return format_general(v, 3);
  return format_fixed(v, std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))));
}

// m × 10^k as a label: plain decimals for 1e-4 .. 1e5, else like "2e-6".
std::string format_power(int m, int k) {
  if (k >= -4 && k <= 5) return format_fixed(m * std::pow(10.0, k), std::max(0, -k));
  return std::to_string(m) + "e" + std::to_string(k);
}

// Every how many labels to print so that neighbours do not touch.
std::size_t label_stride(cairo_t* cr, const Axis& a, const Scale& s, double gap) {
  if (a.major.size() < 2) return 1;
  const double spacing = std::fabs(s(a.major[1].at) - s(a.major[0].at));
  const double need = widest_label(cr, a) + gap;
  return spacing >= need ? 1 : static_cast<std::size_t>(std::ceil(need / std::max(spacing, 1e-9)));
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  const auto bad_range = [lo, hi] {
    return base::Error("cannot place ticks on the range " + format_general(lo, 6) + " .. " + format_general(hi, 6));
  };
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || !std::isfinite(hi - lo)) throw bad_range();
  if (hi - lo <= std::max(std::fabs(lo), std::fabs(hi)) * 1e-12) {  // one value, up to rounding
    const double mid = lo / 2 + hi / 2, d = mid == 0 ? 1 : std::fabs(mid) * 0.1;
    lo = mid - d, hi = mid + d;
  }
  // At most 500: about 750 intervals, so the 1000-tick cap below never cuts the range short.
  const double step = nice_step(hi - lo, std::clamp(target, 1, 500));
  const double k0 = std::floor(lo / step + 1e-9), k1 = std::ceil(hi / step - 1e-9);
  if (!std::isfinite(k0 * step) || !std::isfinite(k1 * step)) throw bad_range();  // ticks beyond the largest double
  std::vector<double> t;
  for (double k = k0; k <= k1 && t.size() < 1000; ++k) t.push_back(k * step == 0 ? 0 : k * step);
  if (t.size() < 2) t.push_back(t.back() + step);
  return t;
}

Axis linear_axis(double lo, double hi, int target) {
  const std::vector<double> t = nice_ticks(lo, hi, target);
  const double step = t[1] - t[0];
  Axis a{t.front(), t.back(), {}, {}};
  for (double v : t) a.major.push_back({v, format_tick(v, step)});
  return a;
}

Axis log_axis(double lo, double hi, int target) {
  double d0 = std::floor(lo), d1 = std::ceil(hi);
  if (d1 - d0 < 1) d0 -= 1, d1 += 1;
  const double step = d1 - d0 <= target ? 1 : std::ceil(nice_step(d1 - d0, target));
  d0 = std::floor(d0 / step) * step;
  d1 = std::ceil(d1 / step) * step;
  Axis a{d0, d1, {}, {}};
  const bool fine = step == 1 && 3 * (d1 - d0) <= target;  // label 2 and 5 × 10^k too
  for (double k = d0; k <= d1 + 0.5; k += step) {
    a.major.push_back({k, format_power(1, static_cast<int>(k))});
    if (step != 1 || k >= d1) continue;
    for (int m = 2; m <= 9; ++m) {
      const double at = k + std::log10(m);
      if (fine && (m == 2 || m == 5))
        a.major.push_back({at, format_power(m, static_cast<int>(k))});
      else if (d1 - d0 <= 10)
        a.minor.push_back(at);
    }
  }
  return a;
}

Axis make_axis(double lo, double hi, bool log, int target) {
  return log ? log_axis(lo, hi, target) : linear_axis(lo, hi, target);
}

int tick_target(double length, double per_tick) { return std::clamp(static_cast<int>(length / per_tick), 2, 10); }

double widest_label(cairo_t* cr, const Axis& a) {
  double w = 0;
  for (const Tick& t : a.major) w = std::max(w, text_width(cr, t.label));
  return w;
}

void draw_grid(cairo_t* cr, const Frame& f, bool vertical_lines, const Style& st) {
  set_colour(cr, kGrid);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  for (const Tick& t : f.y.major) {
    const double y = crisp(f.sy()(t.at));
    cairo_move_to(cr, f.plot.x0, y);
    cairo_line_to(cr, f.plot.x1, y);
  }
  if (vertical_lines)
    for (const Tick& t : f.x.major) {
      const double x = crisp(f.sx()(t.at));
      cairo_move_to(cr, x, f.plot.y0);
      cairo_line_to(cr, x, f.plot.y1);
    }
  cairo_stroke(cr);
}

void draw_plot_border(cairo_t* cr, const Rect& r, const Style& st) {
  set_colour(cr, kAxis);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  cairo_rectangle(cr, crisp(r.x0), crisp(r.y0), std::round(r.w()), std::round(r.h()));
  cairo_stroke(cr);
}

void draw_zero_line(cairo_t* cr, const Frame& f, const Style& st) {
  set_colour(cr, kAxis);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  const double y = crisp(f.sy()(0));
  cairo_move_to(cr, f.plot.x0, y);
  cairo_line_to(cr, f.plot.x1, y);
  cairo_stroke(cr);
}

void draw_x_ticks(cairo_t* cr, const Frame& f, const Style& st) {
  const Scale sx = f.sx();
  set_colour(cr, kAxis);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  for (const Tick& t : f.x.major) {
    cairo_move_to(cr, crisp(sx(t.at)), f.plot.y1);
    cairo_line_to(cr, crisp(sx(t.at)), f.plot.y1 + st.tick_len);
  }
  for (double m : f.x.minor) {
    cairo_move_to(cr, crisp(sx(m)), f.plot.y1);
    cairo_line_to(cr, crisp(sx(m)), f.plot.y1 + 0.6 * st.tick_len);
  }
  cairo_stroke(cr);
  set_font(cr, st.tick);
  set_colour(cr, kText);
  const std::size_t stride = label_stride(cr, f.x, sx, 8 * st.s);
  for (std::size_t i = 0; i < f.x.major.size(); ++i)
    if (i % stride == 0)
      draw_text(cr, f.x.major[i].label, sx(f.x.major[i].at), f.plot.y1 + st.tick_len + 2 * st.s, 0.5, 0);
}

void draw_y_ticks(cairo_t* cr, const Frame& f, const Style& st) {
  const Scale sy = f.sy();
  set_colour(cr, kAxis);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  for (const Tick& t : f.y.major) {
    cairo_move_to(cr, f.plot.x0, crisp(sy(t.at)));
    cairo_line_to(cr, f.plot.x0 - st.tick_len, crisp(sy(t.at)));
  }
  for (double m : f.y.minor) {
    cairo_move_to(cr, f.plot.x0, crisp(sy(m)));
    cairo_line_to(cr, f.plot.x0 - 0.6 * st.tick_len, crisp(sy(m)));
  }
  cairo_stroke(cr);
  set_font(cr, st.tick);
  set_colour(cr, kText);
  const double lh = line_height(cr);
  const double spacing = f.y.major.size() < 2 ? lh : std::fabs(sy(f.y.major[1].at) - sy(f.y.major[0].at));
  const std::size_t stride = spacing >= lh ? 1 : static_cast<std::size_t>(std::ceil(lh / std::max(spacing, 1e-9)));
  for (std::size_t i = 0; i < f.y.major.size(); ++i)
    if (i % stride == 0)
      draw_text(cr, f.y.major[i].label, f.plot.x0 - st.tick_len - 3 * st.s, sy(f.y.major[i].at), 1, 0.5);
}

void draw_x_label(cairo_t* cr, const std::string& label, const Rect& plot, double image_h, const Style& st) {
  if (label.empty()) return;
  set_colour(cr, kText);
  const std::string t = fit_font(cr, label, st.label, plot.w());
  draw_text(cr, t, (plot.x0 + plot.x1) / 2, image_h - st.pad, 0.5, 1);
}

void draw_y_label(cairo_t* cr, const std::string& label, const Rect& plot, const Style& st) {
  if (label.empty()) return;
  set_colour(cr, kText);
  const std::string t = fit_font(cr, label, st.label, plot.h());
  draw_text(cr, t, st.pad, (plot.y0 + plot.y1) / 2, 0.5, 0, -base::kPi / 2);
}

double y_axis_margin(cairo_t* cr, const Axis& y, bool has_label, const Style& st) {
  double m = st.pad + (has_label ? line_height(cr, st.label) + 0.5 * st.pad : 0);
  set_font(cr, st.tick);
  return m + widest_label(cr, y) + st.tick_len + 3 * st.s;
}

}  // namespace troupe::viz
