#include "crowd/mvc.h"

#include <cmath>

namespace troupe::crowd {
namespace {
// tan(α/2) of the angle at p between a = v_i − p and b = v_{i+1} − p
// (signed: negative when b is clockwise of a). 0 when they are collinear
// and on the same side.
double half_angle_tan(double ax, double ay, double bx, double by) {
  const double ra = std::sqrt(ax * ax + ay * ay), rb = std::sqrt(bx * bx + by * by);
  const double det = ax * by - ay * bx;
  const double num = ra * rb - (ax * bx + ay * by);
  if (std::fabs(det) <= 1e-14 * ra * rb) return 0.0;
  return num / det;
}
}  // namespace

void mean_value_coordinates(const Vec2* v, int m, Vec2 p, double* lambda) {
  // s_i = v_i − p, r_i = |s_i|, A_i = det(s_i, s_{i+1})/2, D_i = s_i·s_{i+1}.
  // tan(α_i/2) = (r_i r_{i+1} − D_i) / (2 A_i), and
  // w_i = (tan(α_{i−1}/2) + tan(α_i/2)) / r_i   (eq. 4.3).
  double scale = 0;
  for (int i = 0; i < m; ++i) scale = std::fmax(scale, std::fmax(std::fabs(v[i].x - p.x), std::fabs(v[i].y - p.y)));
  const double eps = 1e-12 * (scale > 0 ? scale : 1.0);
  for (int i = 0; i < m; ++i) {
    const double sx = v[i].x - p.x, sy = v[i].y - p.y;
    if (std::fabs(sx) <= eps && std::fabs(sy) <= eps) {  // on a vertex
      for (int k = 0; k < m; ++k) lambda[k] = k == i ? 1.0 : 0.0;
      return;
    }
  }
  for (int i = 0; i < m; ++i) {  // on an edge
    const int j = (i + 1) % m;
    const double ax = v[i].x - p.x, ay = v[i].y - p.y, bx = v[j].x - p.x, by = v[j].y - p.y;
    const double det = ax * by - ay * bx, d = ax * bx + ay * by;
    const double ra = std::sqrt(ax * ax + ay * ay), rb = std::sqrt(bx * bx + by * by);
    if (std::fabs(det) <= 1e-12 * ra * rb && d < 0) {
      for (int k = 0; k < m; ++k) lambda[k] = 0;
      lambda[i] = rb / (ra + rb);
      lambda[j] = ra / (ra + rb);
      return;
    }
  }
  // tan(α_i/2) for the angle at p between v_i and v_{i+1}, stored in lambda[i] first.
  double sum = 0;
  double t_prev = 0;
  {
    const int i = m - 1;
    const double ax = v[i].x - p.x, ay = v[i].y - p.y, bx = v[0].x - p.x, by = v[0].y - p.y;
    t_prev = half_angle_tan(ax, ay, bx, by);
  }
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    const double ax = v[i].x - p.x, ay = v[i].y - p.y, bx = v[j].x - p.x, by = v[j].y - p.y;
    const double ra = std::sqrt(ax * ax + ay * ay);
    const double t = half_angle_tan(ax, ay, bx, by);
    lambda[i] = (t_prev + t) / ra;
    sum += lambda[i];
    t_prev = t;
  }
  for (int i = 0; i < m; ++i) lambda[i] /= sum;
}

}  // namespace troupe::crowd
