// The look of a chart: pixel sizes that grow with the image, its fixed
// colours, the series palette and the title.
//
// Every chart has a white background and the Okabe-Ito colour-blind-friendly
// palette (series_colour); figure strips draw their "truth" figure in grey
// (truth_colour).
#pragma once

#include <cairo.h>

#include <cstddef>
#include <string>

#include "base/colour.h"
#include "viz/text.h"

namespace troupe::viz {

// The colour of series i (Okabe-Ito: blue, vermillion, bluish green, orange,
// reddish purple, sky blue, black, yellow), repeating after 8.
base::Rgb series_colour(std::size_t i);

// The grey of figure 0 in a figure strip.
base::Rgb truth_colour();

// The fixed colours of a chart.
inline constexpr base::Rgb kWhite{0xFF, 0xFF, 0xFF};  // background
inline constexpr base::Rgb kText{0x22, 0x22, 0x22};
inline constexpr base::Rgb kAxis{0x55, 0x55, 0x55};  // plot border, ticks, zero line
inline constexpr base::Rgb kGrid{0xE6, 0xE6, 0xE6};
inline constexpr base::Rgb kLegendBorder{0xCC, 0xCC, 0xCC};

// How much an image of width × height pixels grows fonts and lines against
// one of ref_width × ref_height: the smaller ratio, clamped to 0.5..3.
double style_scale(double width, double height, double ref_width, double ref_height);

// Pixel sizes for one chart; `s` grows fonts and lines with the image.
struct Style {
  explicit Style(double scale)
      : s(scale), title{16 * s, true}, label{13 * s}, tick{11.5 * s}, legend{12 * s}, value{10 * s} {}
  double s;
  Font title, label, tick, legend, value;
  double pad = 12 * s, tick_len = 5 * s, line_w = 2 * s, marker_r = 3.5 * s;
};

inline Style style_for(double width, double height, double ref_width, double ref_height) {
  return Style(style_scale(width, height, ref_width, ref_height));
}

// The title, centred on centre_x at the top (shrunk or cut to max_w); nothing when empty.
void draw_title(cairo_t* cr, const std::string& title, double centre_x, double max_w, const Style& st);

// The height the title takes above the plot, pixels (0 when empty).
double title_height(cairo_t* cr, const std::string& title, const Style& st);

}  // namespace troupe::viz
