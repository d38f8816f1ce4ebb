#include "viz/skeleton.h"

#include <algorithm>

#include "base/error.h"
#include "base/math.h"
#include "viz/canvas.h"

namespace troupe::viz {

void check_figure(const StickFigure& f, const std::string& name) {
  const std::size_t n = f.joints.size();
  if (f.parents.size() != n)
    throw base::Error(name + ": " + std::to_string(f.parents.size()) + " parent indices for " + std::to_string(n) +
                      " joints");
  for (std::size_t j = 0; j < n; ++j) {
    const int p = f.parents[j];
    if (p < -1 || p >= static_cast<int>(n) || p == static_cast<int>(j))
      throw base::Error(name + ": parent index " + std::to_string(p) + " of joint " + std::to_string(j) +
                        " is out of range (-1.." + std::to_string(static_cast<long>(n) - 1) +
                        ", not the joint itself)");
  }
  if (n > 0 && std::find(f.parents.begin(), f.parents.end(), -1) == f.parents.end())
    throw base::Error(name + ": no root joint (parent index -1)");
}

bool has_finite_joint(const StickFigure& f) {
  return std::any_of(f.joints.begin(), f.joints.end(), [](const auto& v) { return motion::is_finite(v); });
}

Flat project(const motion::Vec3& p, View view) { return {view == View::front ? p.x : p.z, p.y}; }

double figure_centre(const StickFigure& f, View view) {
  const auto root = std::find(f.parents.begin(), f.parents.end(), -1) - f.parents.begin();
  if (motion::is_finite(f.joints[root])) return project(f.joints[root], view).h;
  double sum = 0;
  int n = 0;
  for (const auto& j : f.joints)
    if (motion::is_finite(j)) sum += project(j, view).h, ++n;
  return sum / n;
}

base::Rgb figure_colour(std::size_t k) { return k == 0 ? truth_colour() : series_colour(k - 1); }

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
    cairo_arc(cr, a.h, a.v, (k == 0 ? 3.2 : 2.6) * st.s, 0, 2 * base::kPi);
    cairo_fill(cr);
  }
}

}  // namespace troupe::viz
