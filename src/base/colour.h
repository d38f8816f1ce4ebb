// The one colour type: 8-bit sRGB with alpha. Pictures (cairo) take it as
// doubles in [0, 1] (viz::set_colour), the studio's vertex buffers as one
// packed RGBA word (packed_rgba).
#pragma once

#include <cstdint>

namespace troupe::base {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// RGBA, 8 bits each, red in the lowest byte (as the GPU reads it).
constexpr std::uint32_t packed_rgba(Rgb c) {
  return static_cast<std::uint32_t>(c.r) | static_cast<std::uint32_t>(c.g) << 8 |
         static_cast<std::uint32_t>(c.b) << 16 | static_cast<std::uint32_t>(c.a) << 24;
}

}  // namespace troupe::base
