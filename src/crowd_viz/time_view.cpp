// The time view of a crowd picture: the time-track plane, x the reference
// time (seconds), y the track row with row 0 at the top (render.h).
#include <algorithm>
#include <cmath>

#include "crowd/palette.h"
#include "crowd_viz/frame.h"
#include "crowd_viz/marks.h"
#include "crowd_viz/views.h"
#include "viz/canvas.h"

namespace troupe::crowd_viz {

namespace {

using base::Vec2;
using crowd::Scene;
using viz::set_colour;

// Each character's row in the time-track plane (Scene::track_row for all, in O(#characters)).
std::vector<double> track_rows(const Scene& s) {
  std::vector<double> rows(s.characters.size());
  for (std::size_t c = 0; c < rows.size(); ++c) rows[c] = static_cast<double>(c);
  if (s.track_order.size() == rows.size())
    for (std::size_t r = 0; r < rows.size(); ++r)
      rows[static_cast<std::size_t>(s.track_order[r])] = static_cast<double>(r);
  return rows;
}

struct TimeRange {
  Box box;  // x: reference time (s), y: track row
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

}  // namespace

std::string render_time_view(const Scene& s, const Scene* before, const CrowdRenderOptions& o, CrowdPicture& pic) {
  TimeRange r = time_range(s, before, o.cages);
  if (!r.box.empty()) check_box(r.box, "time-track plane");
  pic.cages = o.cages ? count_cages(s, crowd::CageDomain::time) : 0;
  viz::Canvas canvas(o.width, o.height, kCrowdBackground);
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
    set_colour(cr, crowd::character_rgb(c));
    draw_track(cr, pic, s.characters[c], rows[c], s.fps, tick_h);
  }
  if (o.cages) draw_cages(cr, pic, s, crowd::CageDomain::time, false, st);
  cairo_restore(cr);
  draw_frame(cr, l);
  draw_header(cr, l, title, counts_line(s, before, pic, false, o.radius), legend, o.width, st);
  return canvas.png();
}

}  // namespace troupe::crowd_viz
