#include "app/plot.h"
#include "base/math.h"
#include "app/cairo_canvas.h"

#include <dlfcn.h>

#include <cstring>

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"

namespace troupe::app::plot {

namespace {

using base::Error;

constexpr int kMinSize = 100;
constexpr int kMaxSize = 8000;
constexpr long long kMaxStripWidth = 32000;
using base::kPi;

// ---------------------------------------------------------------- colours

constexpr std::array<Rgb, 8> kPalette{{
    {0x00, 0x72, 0xB2},  // blue
    {0xD5, 0x5E, 0x00},  // vermillion
    {0x00, 0x9E, 0x73},  // bluish green
    {0xE6, 0x9F, 0x00},  // orange
    {0xCC, 0x79, 0xA7},  // reddish purple
    {0x56, 0xB4, 0xE9},  // sky blue
    {0x00, 0x00, 0x00},  // black
    {0xF0, 0xE4, 0x42},  // yellow
}};
constexpr Rgb kTruth{0x99, 0x99, 0x99};
constexpr Rgb kWhite{0xFF, 0xFF, 0xFF};
constexpr Rgb kText{0x22, 0x22, 0x22};
constexpr Rgb kAxis{0x55, 0x55, 0x55};
constexpr Rgb kGrid{0xE6, 0xE6, 0xE6};
constexpr Rgb kLegendBorder{0xCC, 0xCC, 0xCC};
constexpr Rgb kGround{0xC8, 0xC8, 0xC8};
constexpr Rgb kSeparator{0xEE, 0xEE, 0xEE};

void set_colour(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0); }

// ---------------------------------------------------------------- canvas



void check_size(int width, int height, const char* what) {
  if (width < kMinSize || width > kMaxSize || height < kMinSize || height > kMaxSize)
    throw base::Error(std::string(what) + " size " + std::to_string(width) + "x" + std::to_string(height) +
                " is outside " + std::to_string(kMinSize) + ".." + std::to_string(kMaxSize) + " pixels");
}

// ---------------------------------------------------------------- geometry and style

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

// The centre of the pixel at or below v, so 1-pixel lines are crisp.
double crisp(double v) { return std::floor(v) + 0.5; }

struct Font {
  double size = 12;
  bool bold = false;
};

// Pixel sizes for one image; `s` grows fonts and lines with the image.
struct Style {
  explicit Style(double scale)
      : s(scale), title{16 * s, true}, label{13 * s}, tick{11.5 * s}, legend{12 * s}, value{10 * s} {}
  double s;
  Font title, label, tick, legend, value;
  double pad = 12 * s, tick_len = 5 * s, line_w = 2 * s, marker_r = 3.5 * s;
};

Style style_for(double width, double height, double ref_width, double ref_height) {
  return Style(std::clamp(std::min(width / ref_width, height / ref_height), 0.5, 3.0));
}

// ---------------------------------------------------------------- text

// Untrusted text made safe for cairo: control bytes and bytes that are not UTF-8 become \xNN.
std::string safe(const std::string& s) { return base::escape_control(s); }

void set_font(cairo_t* cr, Font f) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, f.size);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, safe(s).c_str(), &te);
  return te.x_advance;
}

double line_height(cairo_t* cr) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  return fe.ascent + fe.descent;
}

double line_height(cairo_t* cr, Font f) {
  set_font(cr, f);
  return line_height(cr);
}

// Draws `s` so that the point (ax, ay) of its box — 0 left/top, 0.5 centre,
// 1 right/bottom — lies at (x, y); the box turned by `angle` (radians, clockwise).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double angle = 0) {
  draw_text_at(cr, safe(s), x, y, ax, ay, angle);
}

// `s` (made safe) cut at a character boundary and ended with "…" so that it is at most max_w wide.
std::string fit_text(cairo_t* cr, const std::string& s, double max_w) {
  const std::string t = safe(s);
  if (text_width(cr, t) <= max_w) return t;
  static const std::string kEllipsis = "\xe2\x80\xa6";
  std::vector<std::size_t> cuts;  // byte offsets that start a character
  for (std::size_t i = 0; i < t.size(); ++i)
    if ((static_cast<unsigned char>(t[i]) & 0xC0) != 0x80) cuts.push_back(i);
  std::size_t lo = 0, hi = cuts.size();  // the answer keeps cuts[k] bytes for some k in [lo, hi)
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (text_width(cr, t.substr(0, cuts[mid]) + kEllipsis) <= max_w) lo = mid;
    else hi = mid;
  }
  return t.substr(0, cuts.empty() ? 0 : cuts[lo]) + kEllipsis;
}

// Sets a font shrunk (down to 70%) so that `s` fits max_w, and returns `s`, cut if it still does not fit.
std::string fit_font(cairo_t* cr, const std::string& s, Font f, double max_w) {
  set_font(cr, f);
  const double w = text_width(cr, s);
  if (w > max_w && w > 0) {
    f.size *= std::max(0.7, max_w / w);
    set_font(cr, f);
  }
  return fit_text(cr, s, max_w);
}

void draw_title(cairo_t* cr, const std::string& title, double centre_x, double max_w, const Style& st) {
  if (title.empty()) return;
  set_colour(cr, kText);
  draw_text(cr, fit_font(cr, title, st.title, max_w), centre_x, st.pad, 0.5, 0);
}

double title_height(cairo_t* cr, const std::string& title, const Style& st) {
  return title.empty() ? 0 : line_height(cr, st.title) + 0.75 * st.pad;
}

// ---------------------------------------------------------------- numbers and ticks

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

std::string format_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string format_general(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// A tick label: as many decimals as the step needs, exponent form for very large or small numbers.
std::string format_tick(double v, double step) {
  if (std::fabs(v) < step * 1e-6) v = 0;
  const double mag = std::max(std::fabs(v), step);
  if (mag >= 1e6 || step < 1e-4) return format_general(v, 3);
  return format_fixed(v, std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))));
}

// A bar's value: about three significant digits, no exponent below a million.
std::string format_value(double v) {
  if (std::fabs(v) >= 1e6 || (v != 0 && std::fabs(v) < 1e-3)) return format_general(v, 3);
  if (std::fabs(v) >= 100) return format_fixed(v, 0);
  return format_general(v, 3);
}

// m × 10^k as a label: plain decimals for 1e-4 .. 1e5, else like "2e-6".
std::string format_power(int m, int k) {
  if (k >= -4 && k <= 5) return format_fixed(m * std::pow(10.0, k), std::max(0, -k));
  return std::to_string(m) + "e" + std::to_string(k);
}

struct Tick {
  double at = 0;  // axis units (log10 of the value on a log axis)
  std::string label;
};

// An axis: its range in axis units, labelled ticks and unlabelled minor ticks.
struct Axis {
  double lo = 0, hi = 1;
  std::vector<Tick> major;
  std::vector<double> minor;
};

Axis linear_axis(double lo, double hi, int target) {
  const std::vector<double> t = nice_ticks(lo, hi, target);
  const double step = t[1] - t[0];
  Axis a{t.front(), t.back(), {}, {}};
  for (double v : t) a.major.push_back({v, format_tick(v, step)});
  return a;
}

// A log10 axis over whole decades; lo and hi are log10 of the values.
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
      if (fine && (m == 2 || m == 5)) a.major.push_back({at, format_power(m, static_cast<int>(k))});
      else if (d1 - d0 <= 10) a.minor.push_back(at);
    }
  }
  return a;
}

Axis make_axis(double lo, double hi, bool log, int target) {
  return log ? log_axis(lo, hi, target) : linear_axis(lo, hi, target);
}

// About one tick per `per_tick` pixels, 2 to 10 intervals.
int tick_target(double length, double per_tick) {
  return std::clamp(static_cast<int>(length / per_tick), 2, 10);
}

double widest_label(cairo_t* cr, const Axis& a) {
  double w = 0;
  for (const Tick& t : a.major) w = std::max(w, text_width(cr, t.label));
  return w;
}

// Maps axis units to pixels.
struct Scale {
  double d0, d1, p0, p1;
  double operator()(double v) const { return p0 + (v - d0) * (p1 - p0) / (d1 - d0); }
};

// A plot area and its two axes.
struct Frame {
  Rect plot;
  Axis x, y;
  Scale sx() const { return {x.lo, x.hi, plot.x0, plot.x1}; }
  Scale sy() const { return {y.lo, y.hi, plot.y1, plot.y0}; }
};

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

// Every how many labels to print so that neighbours do not touch.
std::size_t label_stride(cairo_t* cr, const Axis& a, const Scale& s, double gap) {
  if (a.major.size() < 2) return 1;
  const double spacing = std::fabs(s(a.major[1].at) - s(a.major[0].at));
  const double need = widest_label(cr, a) + gap;
  return spacing >= need ? 1 : static_cast<std::size_t>(std::ceil(need / std::max(spacing, 1e-9)));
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
  draw_text(cr, t, st.pad, (plot.y0 + plot.y1) / 2, 0.5, 0, -kPi / 2);
}

// Left margin for the y axis: label, tick labels, ticks.
double y_axis_margin(cairo_t* cr, const Axis& y, bool has_label, const Style& st) {
  double m = st.pad + (has_label ? line_height(cr, st.label) + 0.5 * st.pad : 0);
  set_font(cr, st.tick);
  return m + widest_label(cr, y) + st.tick_len + 3 * st.s;
}

// ---------------------------------------------------------------- legend

enum class Swatch { Line, LineAndMarker, Box };

struct LegendEntry {
  std::string name;
  Rgb colour;
};

struct Legend {
  std::vector<LegendEntry> entries;
  Swatch swatch = Swatch::Line;
  double swatch_w(const Style& st) const { return (swatch == Swatch::Box ? 12 : 24) * st.s; }
};

// Width of the legend box, at most max_w; 0 when there is no legend.
double legend_width(cairo_t* cr, const Legend& l, double max_w, const Style& st) {
  if (l.entries.empty()) return 0;
  set_font(cr, st.legend);
  double w = 0;
  for (const auto& e : l.entries) w = std::max(w, text_width(cr, e.name));
  return std::min(max_w, w + l.swatch_w(st) + 6 * st.s + 2 * st.pad * 0.75);
}

void draw_swatch(cairo_t* cr, Swatch kind, Rgb c, double x, double y_mid, double w, const Style& st) {
  set_colour(cr, c);
  if (kind == Swatch::Box) {
    cairo_rectangle(cr, x, y_mid - w / 2, w, w);
    cairo_fill(cr);
    return;
  }
  cairo_set_line_width(cr, st.line_w);
  cairo_move_to(cr, x, y_mid);
  cairo_line_to(cr, x + w, y_mid);
  cairo_stroke(cr);
  if (kind == Swatch::LineAndMarker) {
    cairo_arc(cr, x + w / 2, y_mid, st.marker_r, 0, 2 * kPi);
    cairo_fill(cr);
  }
}

// A vertical legend in a white box whose top-left corner is (x, y).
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

// ---------------------------------------------------------------- line chart

std::string chart_name(const char* kind, const std::string& title) {
  return title.empty() ? std::string(kind) : std::string(kind) + " '" + safe(title) + "'";
}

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
    if (x && y) runs.back().push_back({*x, *y});
    else if (!runs.back().empty()) runs.emplace_back();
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
      throw base::Error(name + ": series '" + safe(s.name) + "' has " + std::to_string(s.x.size()) + " x values but " +
                  std::to_string(s.y.size()) + " y values");
    all.push_back(series_runs(s, c.log_x, c.log_y));
    any = any || !all.back().empty();
  }
  if (!any)
    throw base::Error(name + ": nothing to plot (no finite point" +
                std::string(c.log_x || c.log_y ? ", or none > 0 on the log axes)" : ")"));
  return all;
}

struct Extent {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
};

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
  l.swatch = c.points ? Swatch::LineAndMarker : Swatch::Line;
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

void draw_runs(cairo_t* cr, const Frame& f, const std::vector<Run>& runs, bool points, Rgb colour,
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

// ---------------------------------------------------------------- bar chart

void check_bars(const BarChart& c) {
  const std::string name = chart_name("bar chart", c.title);
  if (c.series.empty()) throw base::Error(name + ": nothing to plot (no series)");
  if (c.categories.empty()) throw base::Error(name + ": nothing to plot (no categories)");
  bool any = false;
  for (const BarSeries& s : c.series) {
    if (s.values.size() != c.categories.size())
      throw base::Error(name + ": series '" + safe(s.name) + "' has " + std::to_string(s.values.size()) + " values for " +
                  std::to_string(c.categories.size()) + " categories");
    any = any || std::any_of(s.values.begin(), s.values.end(), [](double v) { return std::isfinite(v); });
  }
  if (!any) throw base::Error(name + ": nothing to plot (no finite value)");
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
  l.swatch = Swatch::Box;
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
      left_extra = std::min(0.3 * w, st.pad + text_width(cr, b.labels.text.front()) * std::cos(b.labels.angle) -
                                         gw / 2);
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
    if (b.labels.angle == 0) draw_text(cr, b.labels.text[i], x, y + 2 * st.s, 0.5, 0);
    else draw_text(cr, b.labels.text[i], x, y + 0.4 * line_height(cr) * std::cos(b.labels.angle), 1, 0.5,
                   -b.labels.angle);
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

void draw_zero_line(cairo_t* cr, const Frame& f, const Style& st) {
  set_colour(cr, kAxis);
  cairo_set_line_width(cr, std::max(1.0, st.s));
  const double y = crisp(f.sy()(0));
  cairo_move_to(cr, f.plot.x0, y);
  cairo_line_to(cr, f.plot.x1, y);
  cairo_stroke(cr);
}

// ---------------------------------------------------------------- figure strip

std::string figure_name(std::size_t panel, const std::string& label, std::size_t figure) {
  return "figure strip panel " + std::to_string(panel + 1) + (label.empty() ? "" : " ('" + safe(label) + "')") +
         " figure " + std::to_string(figure);
}

void check_figure(const StickFigure& f, const std::string& name) {
  const std::size_t n = f.joints.size();
  if (f.parents.size() != n)
    throw base::Error(name + ": " + std::to_string(f.parents.size()) + " parent indices for " + std::to_string(n) +
                " joints");
  for (std::size_t j = 0; j < n; ++j) {
    const int p = f.parents[j];
    if (p < -1 || p >= static_cast<int>(n) || p == static_cast<int>(j))
      throw base::Error(name + ": parent index " + std::to_string(p) + " of joint " + std::to_string(j) +
                  " is out of range (-1.." + std::to_string(static_cast<long>(n) - 1) + ", not the joint itself)");
  }
  if (n > 0 && std::find(f.parents.begin(), f.parents.end(), -1) == f.parents.end())
    throw base::Error(name + ": no root joint (parent index -1)");
}

void check_strip(const FigureStrip& s) {
  const std::string name = chart_name("figure strip", s.title);
  if (s.panels.empty()) throw base::Error(name + ": nothing to plot (no panels)");
  bool any = false;
  for (std::size_t p = 0; p < s.panels.size(); ++p)
    for (std::size_t k = 0; k < s.panels[p].figures.size(); ++k) {
      const StickFigure& f = s.panels[p].figures[k];
      check_figure(f, figure_name(p, s.panels[p].label, k));
      any = any || std::any_of(f.joints.begin(), f.joints.end(), [](const auto& v) { return motion::is_finite(v); });
    }
  if (!any) throw base::Error(name + ": nothing to plot (no finite joint position)");
}

// A joint in the view plane: h to the right, v up (cm).
struct Flat {
  double h, v;
};

Flat project(const motion::Vec3& p, FigureStrip::View view) {
  return {view == FigureStrip::View::Front ? p.x : p.z, p.y};
}

// The horizontal coordinate a figure is centred on: its root's, or the mean of its joints when the root is not finite.
double figure_centre(const StickFigure& f, FigureStrip::View view) {
  const auto root = std::find(f.parents.begin(), f.parents.end(), -1) - f.parents.begin();
  if (motion::is_finite(f.joints[root])) return project(f.joints[root], view).h;
  double sum = 0;
  int n = 0;
  for (const auto& j : f.joints)
    if (motion::is_finite(j)) sum += project(j, view).h, ++n;
  return sum / n;
}

// Over the finite joints of a panel: lowest and highest v, widest |h - centre|.
struct PanelExtent {
  double ground = std::numeric_limits<double>::infinity(), top = -ground, half_w = 0;
  bool empty() const { return ground > top; }
};

PanelExtent panel_extent(const FigurePanel& p, FigureStrip::View view) {
  PanelExtent e;
  for (const StickFigure& f : p.figures) {
    if (std::none_of(f.joints.begin(), f.joints.end(), [](const auto& v) { return motion::is_finite(v); })) continue;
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

Rgb figure_colour(std::size_t k) { return k == 0 ? kTruth : series_colour(k - 1); }

// Maps a panel's joints to pixels: figure centred on x_mid, its ground on y_ground.
struct FigureMap {
  double x_mid, y_ground, ground, scale, centre;
  FigureStrip::View view;
  Flat operator()(const motion::Vec3& p) const {
    const Flat q = project(p, view);
    return {x_mid + (q.h - centre) * scale, y_ground - (q.v - ground) * scale};
  }
};

void draw_figure(cairo_t* cr, const StickFigure& f, const FigureMap& map, std::size_t k, const Style& st) {
  set_colour(cr, figure_colour(k));
  cairo_set_line_width(cr, (k == 0 ? 4.0 : 2.5) * st.s);
  for (std::size_t j = 0; j < f.joints.size(); ++j) {
    const int p = f.parents[j];
    if (p < 0 || !motion::is_finite(f.joints[j]) || !motion::is_finite(f.joints[p])) continue;
    const Flat a = map(f.joints[p]), b = map(f.joints[j]);
    cairo_move_to(cr, a.h, a.v);
    cairo_line_to(cr, b.h, b.v);
  }
  cairo_stroke(cr);
  for (const auto& j : f.joints) {
    if (!motion::is_finite(j)) continue;
    const Flat a = map(j);
    cairo_arc(cr, a.h, a.v, (k == 0 ? 3.2 : 2.6) * st.s, 0, 2 * kPi);
    cairo_fill(cr);
  }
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

// A horizontal legend row centred on centre_x, with its top at y; fonts shrink and names are cut to fit max_w.
void draw_legend_row(cairo_t* cr, const std::vector<std::string>& names, double centre_x, double y, double max_w,
                     const Style& st) {
  if (names.empty()) return;
  const double sw = 22 * st.s, gap = 6 * st.s, space = 18 * st.s;
  Font f = st.legend;
  set_font(cr, f);
  const double n = static_cast<double>(names.size());
  double total = (sw + gap) * n + space * (n - 1);
  for (const auto& s : names) total += text_width(cr, s);
  if (total > max_w) f.size *= std::max(0.7, max_w / total);
  set_font(cr, f);
  const double name_max = std::max(10.0, (max_w - space * (n - 1)) / n - sw - gap);
  std::vector<std::string> shown;
  double w = space * (n - 1);
  for (const auto& s : names) shown.push_back(fit_text(cr, s, name_max)), w += sw + gap + text_width(cr, shown.back());
  double x = centre_x - w / 2;
  const double mid = y + line_height(cr) / 2;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    draw_swatch(cr, Swatch::Line, figure_colour(k), x, mid, sw, st);
    set_colour(cr, kText);
    draw_text(cr, shown[k], x + sw + gap, mid, 0, 0.5);
    x += sw + gap + text_width(cr, shown[k]) + space;
  }
}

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
      if (std::none_of(f.joints.begin(), f.joints.end(), [](const auto& v) { return motion::is_finite(v); }))
        continue;
      draw_figure(cr, f, {x_mid, y_ground, e.ground, scale, figure_centre(f, s.view), s.view}, k, st);
    }
  }
  set_colour(cr, kText);
  const std::string label = fit_font(cr, p.label, st.label, l.panel_w - 2 * st.s * 4);
  draw_text(cr, label, x_mid, l.label_y, 0.5, 1);
}

}  // namespace

// ---------------------------------------------------------------- public

Rgb series_colour(std::size_t i) { return kPalette[i % kPalette.size()]; }

Rgb truth_colour() { return kTruth; }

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
  draw_legend_row(cr, strip.legend, width / 2.0, l.legend_y, width - 2 * st.pad, st);
  return canvas.png();
}

void write_line_chart_png(const LineChart& chart, const std::string& path, int width, int height) {
  base::write_file_atomic(path, render_line_chart_png(chart, width, height));
}

void write_bar_chart_png(const BarChart& chart, const std::string& path, int width, int height) {
  base::write_file_atomic(path, render_bar_chart_png(chart, width, height));
}

void write_figure_strip_png(const FigureStrip& strip, const std::string& path, int panel_width, int height) {
  base::write_file_atomic(path, render_figure_strip_png(strip, panel_width, height));
}

void free_caches() {
  cairo_debug_reset_static_data();
  // fontconfig is loaded by cairo, not linked by troupe: look FcFini up at run time.
  if (void* sym = ::dlsym(RTLD_DEFAULT, "FcFini")) {
    void (*fc_fini)() = nullptr;
    static_assert(sizeof fc_fini == sizeof sym);
    std::memcpy(&fc_fini, &sym, sizeof fc_fini);
    fc_fini();
  }
}

}  // namespace troupe::app::plot
