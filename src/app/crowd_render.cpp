#include "app/crowd_render.h"
#include "base/math.h"
#include "viz/axes.h"
#include "viz/canvas.h"
#include "viz/text.h"

#include <cairo.h>
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "crowd/palette.h"
#include "crowd/proximity.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"

namespace troupe::app {

namespace {

using crowd::Scene;
using crowd::Vec2;
using base::Error;
using viz::Canvas;
using base::Rgb;

using base::kPi;
constexpr double kMaxCoordinate = 1e9;  // metres or seconds; beyond it the scene is refused
constexpr Rgb kText{0x22, 0x22, 0x22};
constexpr Rgb kSubtext{0x55, 0x55, 0x55};
constexpr Rgb kGrid{0xEB, 0xEB, 0xEB};
constexpr Rgb kFrame{0xB4, 0xB4, 0xB4};
constexpr double kCageFillAlpha = 0.12;

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

Rgb darker(Rgb c, double f) {
  return {static_cast<unsigned char>(c.r * f), static_cast<unsigned char>(c.g * f), static_cast<unsigned char>(c.b * f)};
}

// ---------------------------------------------------------------- canvas



// ---------------------------------------------------------------- text

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, base::escape_control(s).c_str(), &te);
  return te.x_advance;
}

// Draws `s` with its box's point (ax, ay) — 0 left/top, 0.5 centre, 1
// right/bottom — at (x, y), turned by `angle` (radians, clockwise).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double angle = 0) {
  viz::draw_text(cr, s, x, y, ax, ay, angle);
}

// 12345 as "12,345".
std::string grouped(long long v) {
  std::string digits = std::to_string(v < 0 ? -v : v), out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return v < 0 ? "-" + out : out;
}

std::string format_g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return grouped(static_cast<long long>(n)) + " " + (n == 1 ? one : many);
}

// ---------------------------------------------------------------- layout

struct Box {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(Vec2 p) { x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y); }
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

// Sizes in pixels for one image; `s` grows them with the image.
struct Style {
  explicit Style(int width, int height)
      : s(std::clamp(std::min(width / 1200.0, height / 900.0), 0.5, 3.0)) {}
  double s;
  double pad() const { return 14 * s; }
  double title_font() const { return 16 * s; }
  double text_font() const { return 12 * s; }
  double tick_font() const { return 11 * s; }
};

// The picture's parts: the title band at the top, the plot area below it
// (axis labels left and below).
struct Layout {
  double title_y = 0, counts_y = 0, legend_y = 0;  // text tops
  bool legend_own_line = false;
  double left = 0, top = 0, right = 0, bottom = 0;  // plot area, pixels
  double w() const { return right - left; }
  double h() const { return bottom - top; }
};

// A legend entry: its mark and its words.
enum class Mark { paths, start, before, obstacle, cage, collision, track };
struct LegendEntry {
  Mark mark;
  std::string text;
};

double legend_width(cairo_t* cr, const std::vector<LegendEntry>& entries, const Style& st) {
  set_font(cr, st.text_font());
  double w = 0;
  for (const auto& e : entries) w += 26 * st.s + text_width(cr, e.text) + 14 * st.s;
  return w;
}

Layout make_layout(cairo_t* cr, int width, int height, const std::string& title, const std::vector<LegendEntry>& legend,
                   const Style& st) {
  Layout l;
  l.title_y = st.pad();
  l.counts_y = l.title_y + 22 * st.s;
  set_font(cr, st.title_font(), true);
  const double title_w = text_width(cr, title);
  l.legend_own_line = title_w + legend_width(cr, legend, st) + 30 * st.s > width - 2 * st.pad();
  l.legend_y = l.legend_own_line ? l.counts_y + 19 * st.s : l.title_y + 2 * st.s;
  const double band = (l.legend_own_line ? l.legend_y : l.counts_y) + 26 * st.s;
  l.left = st.pad() + 52 * st.s;
  l.right = width - st.pad() - 4 * st.s;
  l.top = band;
  l.bottom = height - st.pad() - 34 * st.s;
  if (l.w() < 20 || l.h() < 20) throw base::Error("crowd render: the image is too small for the picture");
  return l;
}

void draw_legend_mark(cairo_t* cr, Mark m, double x, double cy, const Style& st) {
  const double w = 20 * st.s;
  cairo_new_path(cr);
  switch (m) {
    case Mark::paths:
    case Mark::track:
      cairo_set_line_width(cr, 2 * st.s);
      for (int k = 0; k < 3; ++k) {
        set_colour(cr, character_colour(static_cast<std::size_t>(k)));
        cairo_move_to(cr, x + k * w / 3, cy + (k == 1 ? -2 : 2) * st.s);
        cairo_line_to(cr, x + (k + 1) * w / 3, cy + (k == 1 ? 2 : -2) * st.s);
        cairo_stroke(cr);
      }
      break;
    case Mark::start:
      set_colour(cr, character_colour(0));
      cairo_arc(cr, x + w / 2, cy, 3.5 * st.s, 0, 2 * kPi);
      cairo_fill(cr);
      break;
    case Mark::before:
      set_colour(cr, kCrowdBefore);
      cairo_set_line_width(cr, 3 * st.s);
      cairo_move_to(cr, x, cy);
      cairo_line_to(cr, x + w, cy);
      cairo_stroke(cr);
      break;
    case Mark::obstacle:
      set_colour(cr, kCrowdObstacleFill);
      cairo_rectangle(cr, x + 2 * st.s, cy - 6 * st.s, w - 4 * st.s, 12 * st.s);
      cairo_fill_preserve(cr);
      set_colour(cr, kCrowdObstacleEdge);
      cairo_set_line_width(cr, 1 * st.s);
      cairo_stroke(cr);
      break;
    case Mark::cage:
      cairo_rectangle(cr, x + 2 * st.s, cy - 6 * st.s, w - 4 * st.s, 12 * st.s);
      set_colour(cr, kCrowdCage, kCageFillAlpha);
      cairo_fill_preserve(cr);
      set_colour(cr, kCrowdCage);
      cairo_set_line_width(cr, 1.6 * st.s);
      cairo_stroke(cr);
      break;
    case Mark::collision:
      set_colour(cr, kCrowdCollision);
      cairo_set_line_width(cr, 1.8 * st.s);
      cairo_arc(cr, x + w / 2, cy, 6 * st.s, 0, 2 * kPi);
      cairo_stroke(cr);
      break;
  }
}

// The legend, right-aligned, its text top at y.
void draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double right, double y, const Style& st) {
  double x = right - legend_width(cr, entries, st) + 14 * st.s;
  set_font(cr, st.text_font());
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double cy = y + 0.5 * (fe.ascent + fe.descent);
  for (const auto& e : entries) {
    draw_legend_mark(cr, e.mark, x, cy, st);
    x += 26 * st.s;
    set_colour(cr, kSubtext);
    set_font(cr, st.text_font());
    draw_text(cr, e.text, x, y, 0, 0);
    x += text_width(cr, e.text) + 14 * st.s;
  }
}

void draw_header(cairo_t* cr, const Layout& l, const std::string& title, const std::string& counts,
                 const std::vector<LegendEntry>& legend, int width, const Style& st) {
  set_colour(cr, kText);
  set_font(cr, st.title_font(), true);
  draw_text(cr, title, st.pad(), l.title_y, 0, 0);
  set_colour(cr, kSubtext);
  set_font(cr, st.text_font());
  draw_text(cr, counts, st.pad(), l.counts_y, 0, 0);
  draw_legend(cr, legend, width - st.pad(), l.legend_y, st);
}

// ---------------------------------------------------------------- axes

// Tick values: the multiples of `step` in [lo, hi].
std::vector<double> ticks_in(double lo, double hi, double step) {
  std::vector<double> t;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && t.size() < 1000; k += 1) t.push_back(k * step == 0 ? 0.0 : k * step);
  return t;
}

double tick_step(double lo, double hi, double pixels, double min_gap_px) {
  const auto t = viz::nice_ticks(lo, hi, std::max(1, static_cast<int>(pixels / min_gap_px)));
  return t.size() >= 2 ? t[1] - t[0] : std::max(hi - lo, 1.0);
}

// The grid, the frame, the tick labels and the axis names of a plot area
// showing [x0, x1] × [y0, y1] through `pic`'s mapping.
void draw_axes(cairo_t* cr, const Layout& l, const CrowdPicture& pic, double x0, double x1, double xstep, double y0,
               double y1, double ystep, const std::string& x_name, const std::string& y_name, const Style& st) {
  cairo_set_line_width(cr, 1.0);
  set_colour(cr, kGrid);
  const auto xt = ticks_in(x0, x1, xstep), yt = ticks_in(y0, y1, ystep);
  for (double x : xt) {
    const double px = std::floor(pic.pixel_x(x)) + 0.5;
    cairo_move_to(cr, px, l.top);
    cairo_line_to(cr, px, l.bottom);
  }
  for (double y : yt) {
    const double py = std::floor(pic.pixel_y(y)) + 0.5;
    cairo_move_to(cr, l.left, py);
    cairo_line_to(cr, l.right, py);
  }
  cairo_stroke(cr);
  set_font(cr, st.tick_font());
  set_colour(cr, kSubtext);
  for (double x : xt) draw_text(cr, format_g(x), pic.pixel_x(x), l.bottom + 4 * st.s, 0.5, 0);
  for (double y : yt) draw_text(cr, format_g(y), l.left - 5 * st.s, pic.pixel_y(y), 1, 0.5);
  set_font(cr, st.text_font());
  draw_text(cr, x_name, 0.5 * (l.left + l.right), l.bottom + 19 * st.s, 0.5, 0);
  draw_text(cr, y_name, st.pad(), 0.5 * (l.top + l.bottom), 0.5, 0, -0.5 * kPi);
}

void draw_frame(cairo_t* cr, const Layout& l) {
  set_colour(cr, kFrame);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::floor(l.left) + 0.5, std::floor(l.top) + 0.5, std::floor(l.right) - std::floor(l.left),
                  std::floor(l.bottom) - std::floor(l.top));
  cairo_stroke(cr);
}

void clip_to(cairo_t* cr, const Layout& l) {
  cairo_rectangle(cr, l.left, l.top, l.w(), l.h());
  cairo_clip(cr);
}

// A scale bar of a round length, about a sixth of the plot wide, under the
// plot's bottom-left corner (beside the x axis name), labelled on its right.
void draw_scale_bar(cairo_t* cr, const Layout& l, double px_per_m, const Style& st) {
  const double target = l.w() / 6 / px_per_m;
  const double mag = std::pow(10.0, std::floor(std::log10(target)));
  const double f = target / mag;
  const double len = (f < 2 ? 1 : f < 5 ? 2 : 5) * mag;
  const double bar = len * px_per_m;
  const double x = l.left, y = l.bottom + 27 * st.s;
  set_colour(cr, kText);
  cairo_set_line_width(cr, 2.5 * st.s);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + bar, y);
  cairo_move_to(cr, x + 1.25 * st.s, y - 4 * st.s);
  cairo_line_to(cr, x + 1.25 * st.s, y + 4 * st.s);
  cairo_move_to(cr, x + bar - 1.25 * st.s, y - 4 * st.s);
  cairo_line_to(cr, x + bar - 1.25 * st.s, y + 4 * st.s);
  cairo_stroke(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  set_font(cr, st.text_font());
  draw_text(cr, format_g(len) + " m", x + bar + 6 * st.s, y, 0, 0.5);
}

// ---------------------------------------------------------------- checks

void check_options(const CrowdRenderOptions& o) {
  if (o.width < 100 || o.width > 8000 || o.height < 100 || o.height > 8000)
    throw base::Error("crowd render: image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                " is outside 100..8000 pixels");
  if (!(std::isfinite(o.radius) && o.radius > 0))
    throw base::Error("crowd render: the collision radius must be a positive number of metres, got " + format_g(o.radius));
  if (!(std::isfinite(o.path_width_px) && o.path_width_px >= 0 && o.path_width_px <= 100))
    throw base::Error("crowd render: the path width must be 0..100 pixels, got " + format_g(o.path_width_px));
}

void check_box(const Box& b, const char* what) {
  if (std::fabs(b.x0) > kMaxCoordinate || std::fabs(b.x1) > kMaxCoordinate || std::fabs(b.y0) > kMaxCoordinate ||
      std::fabs(b.y1) > kMaxCoordinate)
    throw base::Error(std::string("crowd render: the ") + what + " reaches beyond ±1e9 (" + format_g(b.x0) + ".." +
                format_g(b.x1) + " x " + format_g(b.y0) + ".." + format_g(b.y1) + "); cannot draw it");
}

// Pads `b` by a margin, makes it no smaller than `min_size`, then widens it to
// the aspect of `w` × `h` pixels (equal scale on both axes).
Box fit_equal_aspect(Box b, double w, double h) {
  if (b.empty()) b = {0, 0, 10, 10};
  const double margin = std::max(0.04 * std::max(b.w(), b.h()), 0.5);
  b = {b.x0 - margin, b.y0 - margin, b.x1 + margin, b.y1 + margin};
  const double scale = std::min(w / b.w(), h / b.h());
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  const double hw = 0.5 * w / scale, hh = 0.5 * h / scale;
  return {cx - hw, cy - hh, cx + hw, cy + hh};
}

double auto_path_width(std::size_t characters, const Style& st) {
  return (characters > 150 ? 1.0 : characters > 40 ? 1.4 : 1.8) * st.s;
}

// ---------------------------------------------------------------- top view

void stroke_path(cairo_t* cr, const CrowdPicture& pic, const std::vector<Vec2>& path) {
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double x = pic.pixel_x(path[k].x), y = pic.pixel_y(path[k].y);
    if (k == 0) cairo_move_to(cr, x, y);
    else cairo_line_to(cr, x, y);
  }
  cairo_stroke(cr);
}

void polygon_path(cairo_t* cr, const CrowdPicture& pic, const std::vector<Vec2>& poly) {
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const double x = pic.pixel_x(poly[k].x), y = pic.pixel_y(poly[k].y);
    if (k == 0) cairo_move_to(cr, x, y);
    else cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
}

void draw_obstacles(cairo_t* cr, const CrowdPicture& pic, const Scene& s, const Style& st) {
  for (const auto& o : s.obstacles) {
    polygon_path(cr, pic, o.polygon);
    set_colour(cr, kCrowdObstacleFill);
    cairo_fill_preserve(cr);
    set_colour(cr, kCrowdObstacleEdge);
    cairo_set_line_width(cr, 1.2 * st.s);
    cairo_stroke(cr);
  }
}

// The cages of `domain`: translucent fills first (fill = true), outlines and vertices after the paths.
void draw_cages(cairo_t* cr, const CrowdPicture& pic, const Scene& s, crowd::CageDomain domain, bool fill,
                const Style& st) {
  for (const auto& c : s.cages) {
    if (c.domain != domain) continue;
    polygon_path(cr, pic, c.boundary);
    if (fill) {
      set_colour(cr, kCrowdCage, kCageFillAlpha);
      cairo_fill(cr);
      continue;
    }
    set_colour(cr, kCrowdCage);
    cairo_set_line_width(cr, 2.0 * st.s);
    cairo_stroke(cr);
    const double h = 2.5 * st.s;
    for (const Vec2& v : c.boundary) cairo_rectangle(cr, pic.pixel_x(v.x) - h, pic.pixel_y(v.y) - h, 2 * h, 2 * h);
    cairo_fill(cr);
  }
}

void draw_paths(cairo_t* cr, const CrowdPicture& pic, const Scene& s, double width, const Style& st) {
  cairo_set_line_width(cr, width);
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    set_colour(cr, character_colour(c));
    stroke_path(cr, pic, s.characters[c].path);
  }
  const double r = std::max(1.7 * width, 2.2 * st.s);
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    const Vec2 p = s.characters[c].path.front();
    cairo_new_path(cr);
    cairo_arc(cr, pic.pixel_x(p.x), pic.pixel_y(p.y), r, 0, 2 * kPi);
    set_colour(cr, character_colour(c));
    cairo_fill_preserve(cr);
    set_colour(cr, darker(character_colour(c), 0.6));
    cairo_set_line_width(cr, 0.6 * st.s);
    cairo_stroke(cr);
  }
}

void draw_contacts(cairo_t* cr, const CrowdPicture& pic, const std::vector<crowd::Contact>& contacts, double radius,
                   const Style& st) {
  // Both characters are within radius / 2 of the midpoint.
  const double r = std::max(0.5 * radius * pic.bx, 4.0 * st.s);
  set_colour(cr, kCrowdCollision);
  cairo_set_line_width(cr, 1.8 * st.s);
  for (const auto& c : contacts) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, pic.pixel_x(c.midpoint.x), pic.pixel_y(c.midpoint.y), r, 0, 2 * kPi);
  }
  cairo_stroke(cr);
}

Box top_view_box(const Scene& s, const Scene* before, bool cages) {
  Box b;
  for (const Scene* sc : {&s, before}) {
    if (sc == nullptr) continue;
    for (const auto& c : sc->characters)
      for (const Vec2& p : c.path) b.add(p);
    for (const auto& o : sc->obstacles)
      for (const Vec2& p : o.polygon) b.add(p);
  }
  if (cages)
    for (const auto& c : s.cages)
      if (c.domain == crowd::CageDomain::space)
        for (const Vec2& p : c.boundary) b.add(p);
  return b;
}

std::size_t count_cages(const Scene& s, crowd::CageDomain d) {
  return static_cast<std::size_t>(std::count_if(s.cages.begin(), s.cages.end(), [d](const auto& c) { return c.domain == d; }));
}

std::string counts_line(const Scene& s, const Scene* before, const CrowdPicture& pic, bool collisions, double radius) {
  std::string t = plural(s.characters.size(), "character", "characters") + " · " +
                  plural(static_cast<std::size_t>(s.path_points()), "path point", "path points") + " at " +
                  format_g(s.fps) + " fps";
  if (!s.spatial.empty() || !s.temporal.empty())
    t += " · " + grouped(static_cast<long long>(s.spatial.size())) + " spatial / " +
         grouped(static_cast<long long>(s.temporal.size())) + " temporal interactions";
  if (pic.obstacles) t += " · " + plural(pic.obstacles, "obstacle", "obstacles");
  if (pic.cages) t += " · " + plural(pic.cages, "cage", "cages");
  if (before) t += " · before: " + plural(before->characters.size(), "character", "characters");
  if (collisions && pic.contacts == 0) t += " · no collisions (< " + format_g(radius) + " m)";
  if (collisions && pic.contacts > 0)
    t += " · " + plural(pic.contacts, "collision", "collisions") + " (< " + format_g(radius) + " m) between " +
         plural(pic.colliding_pairs, "pair", "pairs");
  return t;
}

std::vector<LegendEntry> top_view_legend(const Scene& s, const Scene* before, const CrowdPicture& pic, bool collisions) {
  std::vector<LegendEntry> e;
  if (!s.characters.empty()) e.push_back({Mark::paths, before ? "paths after" : "motion paths"});
  if (!s.characters.empty()) e.push_back({Mark::start, "start"});
  if (before && !before->characters.empty()) e.push_back({Mark::before, "before"});
  if (pic.obstacles) e.push_back({Mark::obstacle, "obstacles"});
  if (pic.cages) e.push_back({Mark::cage, "cages"});
  if (collisions) e.push_back({Mark::collision, "collisions"});
  return e;
}

std::string render_top_view(const Scene& s, const Scene* before, const CrowdRenderOptions& o, CrowdPicture& pic) {
  const Box data = top_view_box(s, before, o.cages);
  if (!data.empty()) check_box(data, "scene");
  std::vector<crowd::Contact> contacts;
  if (o.collisions) {
    contacts = crowd::find_contacts(s, o.radius);
    pic.contacts = contacts.size();
    pic.colliding_pairs = crowd::colliding_pairs(contacts);
  }
  pic.obstacles = s.obstacles.size() + (before ? before->obstacles.size() : 0);
  pic.cages = o.cages ? count_cages(s, crowd::CageDomain::space) : 0;

  Canvas canvas(o.width, o.height, kCrowdBackground);
  cairo_t* cr = canvas.cr();
  const Style st(o.width, o.height);
  const std::string title = o.title.empty() ? (s.source.empty() ? "scene" : s.source) : o.title;
  const auto legend = top_view_legend(s, before, pic, o.collisions);
  const Layout l = make_layout(cr, o.width, o.height, title, legend, st);
  const Box view = fit_equal_aspect(data, l.w(), l.h());
  const double k = l.w() / view.w();
  pic.bx = k, pic.ax = l.left - view.x0 * k;
  pic.by = -k, pic.ay = l.bottom + view.y0 * k;

  const double step = tick_step(view.x0, view.x1, l.w(), 90 * st.s);
  draw_axes(cr, l, pic, view.x0, view.x1, step, view.y0, view.y1, step, "x (m)", "y (m)", st);
  cairo_save(cr);
  clip_to(cr, l);
  const double width = o.path_width_px > 0 ? o.path_width_px : auto_path_width(s.characters.size(), st);
  if (before) {
    set_colour(cr, kCrowdBefore);
    cairo_set_line_width(cr, 1.5 * width);
    for (const auto& c : before->characters) stroke_path(cr, pic, c.path);
    draw_obstacles(cr, pic, *before, st);
  }
  draw_obstacles(cr, pic, s, st);
  if (o.cages) draw_cages(cr, pic, s, crowd::CageDomain::space, true, st);
  draw_paths(cr, pic, s, width, st);
  if (o.cages) draw_cages(cr, pic, s, crowd::CageDomain::space, false, st);
  if (o.collisions) draw_contacts(cr, pic, contacts, o.radius, st);
  cairo_restore(cr);
  draw_scale_bar(cr, l, k, st);
  draw_frame(cr, l);
  draw_header(cr, l, title, counts_line(s, before, pic, o.collisions, o.radius), legend, o.width, st);
  return canvas.png();
}

// ---------------------------------------------------------------- time view

// Each character's row in the time-track plane (Scene::track_row for all, in O(#characters)).
std::vector<double> track_rows(const Scene& s) {
  std::vector<double> rows(s.characters.size());
  for (std::size_t c = 0; c < rows.size(); ++c) rows[c] = static_cast<double>(c);
  if (s.track_order.size() == rows.size())
    for (std::size_t r = 0; r < rows.size(); ++r) rows[static_cast<std::size_t>(s.track_order[r])] = static_cast<double>(r);
  return rows;
}

struct TimeRange {
  Box box;       // x: reference time (s), y: track row
  int rows = 0;
};

TimeRange time_range(const Scene& s, const Scene* before, bool cages) {
  TimeRange r;
  for (const Scene* sc : {&s, before}) {
    if (sc == nullptr) continue;
    const auto rows = track_rows(*sc);
    for (std::size_t c = 0; c < sc->characters.size(); ++c) {
      const auto& ch = sc->characters[c];
      r.box.add({ch.time.front(), rows[c]});
      r.box.add({ch.time.back(), rows[c]});
    }
    r.rows = std::max(r.rows, static_cast<int>(sc->characters.size()));
  }
  if (cages)
    for (const auto& c : s.cages)
      if (c.domain == crowd::CageDomain::time)
        for (const Vec2& p : c.boundary) r.box.add(p);
  return r;
}

// A track: its row from first to last reference time, a tick at every whole second of scene time.
void draw_track(cairo_t* cr, const CrowdPicture& pic, const crowd::Character& ch, double row, double fps,
                double tick_h) {
  const double y = pic.pixel_y(row);
  cairo_move_to(cr, pic.pixel_x(ch.time.front()), y);
  cairo_line_to(cr, pic.pixel_x(ch.time.back()), y);
  cairo_stroke(cr);
  if (tick_h <= 0) return;
  const double line_w = cairo_get_line_width(cr);
  cairo_set_line_width(cr, std::max(1.0, 0.5 * line_w));
  long long second = -1;
  for (std::size_t i = 0; i < ch.time.size(); ++i) {
    const auto s = static_cast<long long>(std::floor((ch.start_frame + static_cast<double>(i)) / fps));
    if (s == second) continue;
    second = s;
    const double x = pic.pixel_x(ch.time[i]);
    cairo_move_to(cr, x, y - tick_h);
    cairo_line_to(cr, x, y + tick_h);
  }
  cairo_stroke(cr);
  cairo_set_line_width(cr, line_w);
}

std::string render_time_view(const Scene& s, const Scene* before, const CrowdRenderOptions& o, CrowdPicture& pic) {
  TimeRange r = time_range(s, before, o.cages);
  if (!r.box.empty()) check_box(r.box, "time-track plane");
  pic.cages = o.cages ? count_cages(s, crowd::CageDomain::time) : 0;
  Canvas canvas(o.width, o.height, kCrowdBackground);
  cairo_t* cr = canvas.cr();
  const Style st(o.width, o.height);
  const std::string title = (o.title.empty() ? (s.source.empty() ? "scene" : s.source) : o.title) + " — time tracks";
  std::vector<LegendEntry> legend;
  if (!s.characters.empty()) legend.push_back({Mark::track, "time tracks (tick: 1 s of scene time)"});
  if (before && !before->characters.empty()) legend.push_back({Mark::before, "before"});
  if (pic.cages) legend.push_back({Mark::cage, "time cages"});
  const Layout l = make_layout(cr, o.width, o.height, title, legend, st);

  Box b = r.box;
  if (b.empty()) b = {0, 0, 10, 0};
  const double pad_t = std::max(0.02 * b.w(), 0.1);
  const double x0 = b.x0 - pad_t, x1 = b.x1 + pad_t;
  const double y0 = std::min(b.y0, 0.0) - 0.5, y1 = std::max(b.y1, r.rows - 1.0) + 0.5;
  pic.bx = l.w() / (x1 - x0), pic.ax = l.left - x0 * pic.bx;
  pic.by = l.h() / (y1 - y0), pic.ay = l.top - y0 * pic.by;  // row 0 at the top

  draw_axes(cr, l, pic, x0, x1, tick_step(x0, x1, l.w(), 90 * st.s), y0, y1,
            std::max(1.0, tick_step(y0, y1, l.h(), 40 * st.s)), "reference time (s)", "time track (row)", st);
  cairo_save(cr);
  clip_to(cr, l);
  const double row_px = pic.by;
  const double width = o.path_width_px > 0 ? o.path_width_px : std::clamp(0.6 * row_px, 0.8, 3.0 * st.s);
  const double tick_h = row_px >= 6 ? std::min(0.3 * row_px, 6 * st.s) : 0;
  if (before) {
    set_colour(cr, kCrowdBefore);
    cairo_set_line_width(cr, 1.5 * width);
    const auto rows = track_rows(*before);
    for (std::size_t c = 0; c < before->characters.size(); ++c)
      draw_track(cr, pic, before->characters[c], rows[c], before->fps, 0);
  }
  if (o.cages) draw_cages(cr, pic, s, crowd::CageDomain::time, true, st);
  cairo_set_line_width(cr, width);
  const auto rows = track_rows(s);
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    set_colour(cr, character_colour(c));
    draw_track(cr, pic, s.characters[c], rows[c], s.fps, tick_h);
  }
  if (o.cages) draw_cages(cr, pic, s, crowd::CageDomain::time, false, st);
  cairo_restore(cr);
  draw_frame(cr, l);
  draw_header(cr, l, title, counts_line(s, before, pic, false, o.radius), legend, o.width, st);
  return canvas.png();
}

}  // namespace

Rgb character_colour(std::size_t c) {
  const base::Rgb k = crowd::character_rgb(c);
  return {k.r, k.g, k.b};
}

std::string render_crowd_png(const Scene& scene, const Scene* before, const CrowdRenderOptions& options,
                             CrowdPicture* picture) {
  check_options(options);
  crowd::validate(scene);
  if (before) crowd::validate(*before);
  CrowdPicture pic;
  pic.width = options.width, pic.height = options.height;
  pic.characters = scene.characters.size();
  pic.path_points = static_cast<std::size_t>(scene.path_points());
  pic.before_characters = before ? before->characters.size() : 0;
  std::string png = options.time_view ? render_time_view(scene, before, options, pic)
                                      : render_top_view(scene, before, options, pic);
  if (picture) *picture = pic;
  return png;
}

void free_drawing_caches() { viz::free_caches(); }

void write_crowd_png(const Scene& scene, const Scene* before, const CrowdRenderOptions& options,
                     const std::string& path, CrowdPicture* picture) {
  base::write_file_atomic(path, render_crowd_png(scene, before, options, picture));
}

}  // namespace troupe::app
