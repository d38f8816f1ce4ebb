// The top view of a crowd picture: the ground plane in metres, equal aspect,
// north up (render.h).
#include <algorithm>

#include "base/math.h"
#include "crowd/palette.h"
#include "crowd/proximity.h"
#include "crowd_viz/frame.h"
#include "crowd_viz/marks.h"
#include "crowd_viz/views.h"
#include "viz/canvas.h"

namespace troupe::crowd_viz {

namespace {

using base::kPi;
using base::Vec2;
using crowd::Scene;
using viz::set_colour;

base::Rgb darker(base::Rgb c, double f) {
  const auto scaled = [f](unsigned char v) { return static_cast<unsigned char>(v * f); };
  return {scaled(c.r), scaled(c.g), scaled(c.b)};
}

// Pads `b` by a margin (at least 0.5), then widens it to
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

void draw_paths(cairo_t* cr, const CrowdPicture& pic, const Scene& s, double width, const Style& st) {
  cairo_set_line_width(cr, width);
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    set_colour(cr, crowd::character_rgb(c));
    stroke_path(cr, pic, s.characters[c].path);
  }
  const double r = std::max(1.7 * width, 2.2 * st.s);
  for (std::size_t c = 0; c < s.characters.size(); ++c) {
    const Vec2 p = s.characters[c].path.front();
    cairo_new_path(cr);
    cairo_arc(cr, pic.pixel_x(p.x), pic.pixel_y(p.y), r, 0, 2 * kPi);
    set_colour(cr, crowd::character_rgb(c));
    cairo_fill_preserve(cr);
    set_colour(cr, darker(crowd::character_rgb(c), 0.6));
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

std::vector<LegendEntry> top_view_legend(const Scene& s, const Scene* before, const CrowdPicture& pic,
                                         bool collisions) {
  std::vector<LegendEntry> e;
  if (!s.characters.empty()) e.push_back({Mark::paths, before ? "paths after" : "motion paths"});
  if (!s.characters.empty()) e.push_back({Mark::start, "start"});
  if (before && !before->characters.empty()) e.push_back({Mark::before, "before"});
  if (pic.obstacles) e.push_back({Mark::obstacle, "obstacles"});
  if (pic.cages) e.push_back({Mark::cage, "cages"});
  if (collisions) e.push_back({Mark::collision, "collisions"});
  return e;
}

}  // namespace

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

  viz::Canvas canvas(o.width, o.height, kCrowdBackground);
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

}  // namespace troupe::crowd_viz
