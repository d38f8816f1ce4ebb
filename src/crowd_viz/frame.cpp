#include "crowd_viz/frame.h"

#include <cmath>

#include "base/error.h"
#include "base/math.h"
#include "crowd/palette.h"
#include "crowd/scene.h"
#include "viz/axes.h"
#include "viz/canvas.h"

namespace troupe::crowd_viz {

namespace {

using base::kPi;
using viz::draw_text;
using viz::set_colour;
using viz::set_font;
using viz::text_width;

constexpr double kMaxCoordinate = crowd::kMaxSceneExtent;  // metres or seconds; beyond it the scene is refused
constexpr base::Rgb kGrid{0xEB, 0xEB, 0xEB};
constexpr base::Rgb kFrame{0xB4, 0xB4, 0xB4};

std::string format_g(double v) { return viz::format_general(v, 6); }

// 12345 as "12,345".
std::string grouped(long long v) {
  std::string digits = std::to_string(v < 0 ? -v : v), out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return v < 0 ? "-" + out : out;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return grouped(static_cast<long long>(n)) + " " + (n == 1 ? one : many);
}

double legend_width(cairo_t* cr, const std::vector<LegendEntry>& entries, const Style& st) {
  set_font(cr, st.text_font());
  double w = 0;
  for (const auto& e : entries) w += 26 * st.s + text_width(cr, e.text) + 14 * st.s;
  return w;
}

// The legend mark of an area (obstacle, cage): a box w wide centred on cy,
// filled in `fill.colour` at `fill.alpha`, its edge `edge.width` pixels wide.
struct AreaFill {
  base::Rgb colour;
  double alpha;
};
struct AreaEdge {
  base::Rgb colour;
  double width;
};
void draw_area_mark(cairo_t* cr, double x, double cy, double w, AreaFill fill, AreaEdge edge, const Style& st) {
  cairo_rectangle(cr, x + 2 * st.s, cy - 6 * st.s, w - 4 * st.s, 12 * st.s);
  set_colour(cr, fill.colour, fill.alpha);
  cairo_fill_preserve(cr);
  set_colour(cr, edge.colour);
  cairo_set_line_width(cr, edge.width);
  cairo_stroke(cr);
}

void draw_legend_mark(cairo_t* cr, Mark m, double x, double cy, const Style& st) {
  const double w = 20 * st.s;
  cairo_new_path(cr);
  switch (m) {
    case Mark::paths:
    case Mark::track:
      cairo_set_line_width(cr, 2 * st.s);
      for (int k = 0; k < 3; ++k) {
        set_colour(cr, crowd::character_rgb(static_cast<std::size_t>(k)));
        cairo_move_to(cr, x + k * w / 3, cy + (k == 1 ? -2 : 2) * st.s);
        cairo_line_to(cr, x + (k + 1) * w / 3, cy + (k == 1 ? 2 : -2) * st.s);
        cairo_stroke(cr);
      }
      break;
    case Mark::start:
      set_colour(cr, crowd::character_rgb(0));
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
      draw_area_mark(cr, x, cy, w, {kCrowdObstacleFill, 1.0}, {kCrowdObstacleEdge, 1 * st.s}, st);
      break;
    case Mark::cage:
      draw_area_mark(cr, x, cy, w, {kCrowdCage, kCageFillAlpha}, {kCrowdCage, 1.6 * st.s}, st);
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
  const double cy = y + 0.5 * viz::line_height(cr);
  for (const auto& e : entries) {
    draw_legend_mark(cr, e.mark, x, cy, st);
    x += 26 * st.s;
    set_colour(cr, kSubtext);
    set_font(cr, st.text_font());
    draw_text(cr, e.text, x, y, 0, 0);
    x += text_width(cr, e.text) + 14 * st.s;
  }
}

// Tick values: the multiples of `step` in [lo, hi].
std::vector<double> ticks_in(double lo, double hi, double step) {
  std::vector<double> t;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && t.size() < 1000; k += 1) t.push_back(k * step == 0 ? 0.0 : k * step);
  return t;
}

}  // namespace

void check_box(const Box& b, const char* what) {
  if (std::fabs(b.x0) > kMaxCoordinate || std::fabs(b.x1) > kMaxCoordinate || std::fabs(b.y0) > kMaxCoordinate ||
      std::fabs(b.y1) > kMaxCoordinate)
    throw base::Error(std::string("crowd render: the ") + what + " reaches beyond ±1e9 (" + format_g(b.x0) + ".." +
                      format_g(b.x1) + " x " + format_g(b.y0) + ".." + format_g(b.y1) + "); cannot draw it");
}

Layout make_layout(cairo_t* cr, int width, int height, const std::string& title, const std::vector<LegendEntry>& legend,
                   const Style& st) {
  Layout l;
  l.title_y = st.pad();
  l.counts_y = l.title_y + 22 * st.s;
  set_font(cr, st.title_font());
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

void draw_header(cairo_t* cr, const Layout& l, const std::string& title, const std::string& counts,
                 const std::vector<LegendEntry>& legend, int width, const Style& st) {
  set_colour(cr, viz::kText);
  set_font(cr, st.title_font());
  draw_text(cr, title, st.pad(), l.title_y, 0, 0);
  set_colour(cr, kSubtext);
  set_font(cr, st.text_font());
  draw_text(cr, counts, st.pad(), l.counts_y, 0, 0);
  draw_legend(cr, legend, width - st.pad(), l.legend_y, st);
}

double tick_step(double lo, double hi, double pixels, double min_gap_px) {
  const auto t = viz::nice_ticks(lo, hi, std::max(1, static_cast<int>(pixels / min_gap_px)));
  return t.size() >= 2 ? t[1] - t[0] : std::max(hi - lo, 1.0);
}

void draw_axes(cairo_t* cr, const Layout& l, const CrowdPicture& pic, double x0, double x1, double xstep, double y0,
               double y1, double ystep, const std::string& x_name, const std::string& y_name, const Style& st) {
  cairo_set_line_width(cr, 1.0);
  set_colour(cr, kGrid);
  const auto xt = ticks_in(x0, x1, xstep), yt = ticks_in(y0, y1, ystep);
  for (double x : xt) {
    const double px = viz::crisp(pic.pixel_x(x));
    cairo_move_to(cr, px, l.top);
    cairo_line_to(cr, px, l.bottom);
  }
  for (double y : yt) {
    const double py = viz::crisp(pic.pixel_y(y));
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
  cairo_rectangle(cr, viz::crisp(l.left), viz::crisp(l.top), std::floor(l.right) - std::floor(l.left),
                  std::floor(l.bottom) - std::floor(l.top));
  cairo_stroke(cr);
}

void clip_to(cairo_t* cr, const Layout& l) {
  cairo_rectangle(cr, l.left, l.top, l.w(), l.h());
  cairo_clip(cr);
}

void draw_scale_bar(cairo_t* cr, const Layout& l, double px_per_m, const Style& st) {
  const double target = l.w() / 6 / px_per_m;
  const double mag = std::pow(10.0, std::floor(std::log10(target)));
  const double f = target / mag;
  const double len = (f < 2 ? 1 : f < 5 ? 2 : 5) * mag;
  const double bar = len * px_per_m;
  const double x = l.left, y = l.bottom + 27 * st.s;
  set_colour(cr, viz::kText);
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

std::string counts_line(const crowd::Scene& s, const crowd::Scene* before, const CrowdPicture& pic, bool collisions,
                        double radius) {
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

}  // namespace troupe::crowd_viz
