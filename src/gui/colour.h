// Colours as the studio's vertex buffers hold them: base::packed_rgba of a
// base::Rgb, written from four 0..255 integers.
#pragma once

#include <cstdint>

#include "base/colour.h"

namespace troupe::gui {

// RGBA, 8 bits each, red in the lowest byte (as the GPU reads it).
constexpr std::uint32_t rgba(int r, int g, int b, int a = 255) {
  const auto byte = [](int v) { return static_cast<unsigned char>(v < 0 ? 0 : v > 255 ? 255 : v); };
  return base::packed_rgba({byte(r), byte(g), byte(b), byte(a)});
}

}  // namespace troupe::gui
