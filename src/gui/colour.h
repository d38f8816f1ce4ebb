// Colours as the studio's vertex buffers hold them.
#pragma once

#include <cstdint>

namespace troupe::gui {

// RGBA, 8 bits each, red in the lowest byte (as the GPU reads it).
constexpr std::uint32_t rgba(int r, int g, int b, int a = 255) {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 | static_cast<std::uint32_t>(b) << 16 |
         static_cast<std::uint32_t>(a) << 24;
}

}  // namespace troupe::gui
