#include "viz/style.h"

#include <algorithm>
#include <array>

#include "viz/canvas.h"

namespace troupe::viz {

namespace {

constexpr std::array<base::Rgb, 8> kPalette{{
    {0x00, 0x72, 0xB2},  // blue
    {0xD5, 0x5E, 0x00},  // vermillion
    {0x00, 0x9E, 0x73},  // bluish green
    {0xE6, 0x9F, 0x00},  // orange
    {0xCC, 0x79, 0xA7},  // reddish purple
    {0x56, 0xB4, 0xE9},  // sky blue
    {0x00, 0x00, 0x00},  // black
    {0xF0, 0xE4, 0x42},  // yellow
}};
constexpr base::Rgb kTruth{0x99, 0x99, 0x99};

}  // namespace

base::Rgb series_colour(std::size_t i) { return kPalette[i % kPalette.size()]; }

base::Rgb truth_colour() { return kTruth; }

double style_scale(double width, double height, double ref_width, double ref_height) {
  return std::clamp(std::min(width / ref_width, height / ref_height), 0.5, 3.0);
}

void draw_title(cairo_t* cr, const std::string& title, double centre_x, double max_w, const Style& st) {
  if (title.empty()) return;
  set_colour(cr, kText);
  draw_text(cr, fit_font(cr, title, st.title, max_w), centre_x, st.pad, 0.5, 0);
}

double title_height(cairo_t* cr, const std::string& title, const Style& st) {
  return title.empty() ? 0 : line_height(cr, st.title) + 0.75 * st.pad;
}

}  // namespace troupe::viz
