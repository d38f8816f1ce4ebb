#include "crowd/homography.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "base/error.h"
#include "base/file_io.h"
#include "base/text.h"

namespace troupe::crowd {

namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

// The position (x, y) of the point on `line` mapped through H, in place;
// `w0` is the W of the first position mapped (0 before it).
void map_point(const Homography& H, double& x, double& y, double& w0, long line, const std::string& name) {
  const auto& h = H.h;
  const double X = h[0][0] * x + h[0][1] * y + h[0][2];
  const double Y = h[1][0] * x + h[1][1] * y + h[1][2];
  const double W = h[2][0] * x + h[2][1] * y + h[2][2];
  const std::string where = "position (" + num(x) + ", " + num(y) + ")";
  if (!(W != 0) || (w0 != 0 && (W > 0) != (w0 > 0)))
    throw base::ParseError(name, line,
                           where + " is on or beyond the horizon of the homography " + H.source + " (W = " + num(W) +
                               (w0 != 0 ? ", the file's first position has W = " + num(w0) : std::string()) +
                               "): not a point on the ground; is it in pixels of that camera?");
  const double gx = X / W, gy = Y / W;
  if (!std::isfinite(gx) || !std::isfinite(gy))
    throw base::ParseError(name, line,
                           where + " maps through the homography " + H.source + " to a point that is not finite");
  if (w0 == 0) w0 = W;
  x = gx;
  y = gy;
}

}  // namespace

Homography parse_homography(std::string_view text, const std::string& name) {
  Homography H;
  H.source = name;
  int rows = 0;
  long row_line[3] = {};
  base::for_each_line(text, [&](long line, std::string_view l) {
    std::string_view t[3];
    const std::size_t n = base::split_blanks(l, t, 3);
    if (n == 0 || t[0].front() == '#') return;
    if (rows == 3)
      throw base::ParseError(name, line,
                             "expected 3 rows of the 3×3 homography (rows on lines " + std::to_string(row_line[0]) +
                                 ", " + std::to_string(row_line[1]) + ", " + std::to_string(row_line[2]) +
                                 "), got a 4th");
    if (n != 3)
      throw base::ParseError(name, line,
                             "expected 3 numbers separated by spaces or tabs (row " + std::to_string(rows + 1) +
                                 " of the 3×3 homography), got " + std::to_string(n) +
                                 (l.find(',') != std::string_view::npos ? " (commas do not separate them)" : ""));
    for (int c = 0; c < 3; ++c)
      if (!base::parse_finite_double(t[c], H.h[rows][c]))
        throw base::ParseError(name, line,
                               "expected a number for H[" + std::to_string(rows + 1) + "][" + std::to_string(c + 1) +
                                   "] (row " + std::to_string(rows + 1) + ", column " + std::to_string(c + 1) +
                                   "), got " + base::quote_token(t[c]));
    row_line[rows++] = line;
  });
  if (rows < 3)
    throw base::ParseError(name, 0,
                           "expected 3 rows of 3 numbers (a 3×3 homography), got " + std::to_string(rows) +
                               (rows == 1 ? " row" : " rows"));
  // A homography is defined up to scale: the test runs on H / max |H_ij|, so no product overflows.
  double m = 0;
  for (const auto& r : H.h)
    for (double v : r) m = std::max(m, std::fabs(v));
  double h[3][3] = {};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h[r][c] = m > 0 ? H.h[r][c] / m : 0.0;
  const double det = h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1]) -
                     h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0]) +
                     h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
  double lengths = 1;  // |det| ≤ the product of the row lengths (Hadamard)
  for (const auto& r : h) lengths *= std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  if (!(std::fabs(det) > 1e-12 * lengths))
    throw base::ParseError(name, 0,
                           "the homography (rows on lines " + std::to_string(row_line[0]) + ", " +
                               std::to_string(row_line[1]) + ", " + std::to_string(row_line[2]) +
                               ") is singular (determinant " + num(det * m * m * m) +
                               "): it maps the image onto a line, not onto the ground");
  return H;
}

Homography read_homography_file(const std::string& path) { return parse_homography(base::read_file(path), path); }

void apply_homography(const Homography& H, TrackTable& table, const std::string& name) {
  double w0 = 0;
  for (TrackPoint& p : table.frames) map_point(H, p.x, p.y, w0, p.line, name);
  for (TimedPoint& p : table.timed) map_point(H, p.x, p.y, w0, p.line, name);
}

}  // namespace troupe::crowd
