// Text on a canvas: a sans font at a size in pixels, widths and line heights
// in pixels, drawing anchored at a point of the text's box, and cutting or
// shrinking text to fit a width. Text is untrusted: control bytes and bytes
// that are not UTF-8 are shown as \xNN (base::escape_control). Also the
// number formats of labels and messages.
#pragma once

#include <cairo.h>

#include <string>

namespace troupe::viz {

struct Font {
  double size = 12;  // pixels
  bool bold = false;
};

void set_font(cairo_t* cr, Font f);

// Untrusted text made safe for cairo: control bytes and bytes that are not UTF-8 become \xNN.
std::string printable(const std::string& s);

// The advance width of `s` (made printable) in the current font, pixels.
double text_width(cairo_t* cr, const std::string& s);

// Ascent + descent of the current font (or of `f`, which is then set), pixels.
double line_height(cairo_t* cr);
double line_height(cairo_t* cr, Font f);

// Draws `s` (made printable) so that the point (ax, ay) of its box — 0
// left/top, 0.5 centre, 1 right/bottom — lies at (x, y); the box turned by
// `angle` (radians, clockwise).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double angle = 0);

// `s` (made printable) cut at a character boundary and ended with "…" so that it is at most max_w wide.
std::string fit_text(cairo_t* cr, const std::string& s, double max_w);

// Sets `f` shrunk (down to 70%) so that `s` fits max_w, and returns `s`, cut if it still does not fit.
std::string fit_font(cairo_t* cr, const std::string& s, Font f, double max_w);

// printf's "%.*f" and "%.*g".
std::string format_fixed(double v, int decimals);
std::string format_general(double v, int digits);

// "<kind>" or "<kind> '<title>'", to start an error message.
std::string chart_name(const char* kind, const std::string& title);

}  // namespace troupe::viz
