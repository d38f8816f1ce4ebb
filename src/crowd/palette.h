// The colour of a character in every picture and view (the command line's
// PNGs and the editor's top view), so the same index looks the same
// everywhere: hue by the golden angle from the index, HSL saturation 0.70,
// lightness 0.45.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "base/colour.h"

namespace troupe::crowd {

inline base::Rgb character_rgb(std::size_t c) {
  const double h = std::fmod(static_cast<double>(c) * 0.6180339887498949 + 0.58, 1.0) * 6.0;
  const double sat = 0.70, light = 0.45;
  const double chroma = (1 - std::fabs(2 * light - 1)) * sat;
  const double x = chroma * (1 - std::fabs(std::fmod(h, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = chroma, g = x;
      break;
    case 1:
      r = x, g = chroma;
      break;
    case 2:
      g = chroma, b = x;
      break;
    case 3:
      g = x, b = chroma;
      break;
    case 4:
      r = x, b = chroma;
      break;
    default:
      r = chroma, b = x;
      break;
  }
  const double m = light - 0.5 * chroma;
  const auto byte = [](double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  return {byte(r + m), byte(g + m), byte(b + m)};
}

}  // namespace troupe::crowd
