#include "viz/text.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "base/text.h"

namespace troupe::viz {

void set_font(cairo_t* cr, Font f) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, f.size);
}

std::string printable(const std::string& s) { return base::escape_control(s); }

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t te;
  cairo_text_extents(cr, printable(s).c_str(), &te);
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

void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double angle) {
  const std::string text = printable(s);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -ax * te.x_advance, -ay * (fe.ascent + fe.descent) + fe.ascent);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

std::string fit_text(cairo_t* cr, const std::string& s, double max_w) {
  const std::string t = printable(s);
  if (text_width(cr, t) <= max_w) return t;
  static const std::string kEllipsis = "\xe2\x80\xa6";
  std::vector<std::size_t> cuts;  // byte offsets that start a character
  for (std::size_t i = 0; i < t.size(); ++i)
    if ((static_cast<unsigned char>(t[i]) & 0xC0) != 0x80) cuts.push_back(i);
  std::size_t lo = 0, hi = cuts.size();  // the answer keeps cuts[k] bytes for some k in [lo, hi)
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (text_width(cr, t.substr(0, cuts[mid]) + kEllipsis) <= max_w)
      lo = mid;
    else
      hi = mid;
  }
  return t.substr(0, cuts.empty() ? 0 : cuts[lo]) + kEllipsis;
}

std::string fit_font(cairo_t* cr, const std::string& s, Font f, double max_w) {
  set_font(cr, f);
  const double w = text_width(cr, s);
  if (w > max_w && w > 0) {
    f.size *= std::max(0.7, max_w / w);
    set_font(cr, f);
  }
  return fit_text(cr, s, max_w);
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

std::string chart_name(const char* kind, const std::string& title) {
  return title.empty() ? std::string(kind) : std::string(kind) + " '" + printable(title) + "'";
}

}  // namespace troupe::viz
