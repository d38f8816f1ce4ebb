// The canvas of every picture (the charts here, the crowd pictures in
// src/crowd_viz): a cairo RGB image with its drawing context, encoded to PNG
// in memory. Sizes in pixels, (0, 0) the top-left corner, y down; colours
// are base::Rgb, given to cairo as doubles in [0, 1].
#pragma once

#include <cairo.h>

#include <cmath>
#include <memory>
#include <string>

#include "base/colour.h"

namespace troupe::viz {

inline constexpr int kMinImageSize = 100, kMaxImageSize = 8000;  // pixels, each side

// Throws base::Error ("<what> size WxH is outside 100..8000 pixels") when a
// side is outside kMinImageSize..kMaxImageSize.
void check_size(int width, int height, const std::string& what);

// Sets `c` as the source; `alpha` (0..1) multiplies its own c.a / 255.
void set_colour(cairo_t* cr, base::Rgb c, double alpha = 1.0);

// The centre of the pixel at or below v, so 1-pixel lines are crisp.
inline double crisp(double v) { return std::floor(v) + 0.5; }

class Canvas {
 public:
  // A width × height image filled with `background`, round caps and joins.
  // Throws base::Error when cairo cannot make it.
  Canvas(int width, int height, base::Rgb background);
  cairo_t* cr() const { return cr_.get(); }

  // The picture as PNG bytes; throws base::Error if drawing or encoding failed.
  std::string png() const;

 private:
  struct SurfaceDeleter {
    void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
  };
  struct ContextDeleter {
    void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
  };
  void check(const char* what) const;
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface_;
  std::unique_ptr<cairo_t, ContextDeleter> cr_;
};

// Frees the process-wide caches cairo and fontconfig keep (fonts, the
// parsed font configuration), so LeakSanitizer reports only real leaks.
// Call it when done drawing; drawing again afterwards is allowed.
void free_caches();

}  // namespace troupe::viz
