#include "crowd_viz/marks.h"

#include <algorithm>

#include "viz/canvas.h"

namespace troupe::crowd_viz {

using viz::set_colour;

namespace {

// The polyline through `points` as the current path.
void trace(cairo_t* cr, const CrowdPicture& pic, const std::vector<base::Vec2>& points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double x = pic.pixel_x(points[k].x), y = pic.pixel_y(points[k].y);
    if (k == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
}

}  // namespace

void stroke_path(cairo_t* cr, const CrowdPicture& pic, const std::vector<base::Vec2>& path) {
  trace(cr, pic, path);
  cairo_stroke(cr);
}

void polygon_path(cairo_t* cr, const CrowdPicture& pic, const std::vector<base::Vec2>& poly) {
  trace(cr, pic, poly);
  cairo_close_path(cr);
}

void draw_obstacles(cairo_t* cr, const CrowdPicture& pic, const crowd::Scene& s, const Style& st) {
  for (const auto& o : s.obstacles) {
    polygon_path(cr, pic, o.polygon);
    set_colour(cr, kCrowdObstacleFill);
    cairo_fill_preserve(cr);
    set_colour(cr, kCrowdObstacleEdge);
    cairo_set_line_width(cr, 1.2 * st.s);
    cairo_stroke(cr);
  }
}

void draw_cages(cairo_t* cr, const CrowdPicture& pic, const crowd::Scene& s, crowd::CageDomain domain, bool fill,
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
    for (const base::Vec2& v : c.boundary)
      cairo_rectangle(cr, pic.pixel_x(v.x) - h, pic.pixel_y(v.y) - h, 2 * h, 2 * h);
    cairo_fill(cr);
  }
}

std::size_t count_cages(const crowd::Scene& s, crowd::CageDomain d) {
  return static_cast<std::size_t>(
      std::count_if(s.cages.begin(), s.cages.end(), [d](const auto& c) { return c.domain == d; }));
}

}  // namespace troupe::crowd_viz
