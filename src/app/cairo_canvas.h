// A cairo RGB image with its drawing context, encoded to PNG in memory:
// the canvas of the charts (plot.cpp) and the crowd pictures
// (crowd_render.cpp). Internal to troupe_app_lib (includes cairo).
#pragma once

#include <cairo.h>

#include <memory>
#include <string>

#include "app/plot.h"
#include "base/error.h"

namespace troupe::app::plot {

inline void set_source(cairo_t* cr, Rgb c, double alpha = 1.0) {
  if (alpha >= 1.0)
    cairo_set_source_rgb(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0);
  else
    cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// Draws `text` (already made printable) so that the point (ax, ay) of its
// box — 0 left/top, 1 right/bottom — lies at (x, y); the box turned by
// `angle` (radians, clockwise).
inline void draw_text_at(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay,
                         double angle = 0) {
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

class Canvas {
 public:
  // A width × height image filled with `background`, round caps and joins.
  Canvas(int width, int height, Rgb background)
      : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)), cr_(cairo_create(surface_.get())) {
    check("create the image");
    set_source(cr(), background);
    cairo_paint(cr());
    cairo_set_line_cap(cr(), CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr(), CAIRO_LINE_JOIN_ROUND);
  }
  cairo_t* cr() const { return cr_.get(); }

  // The picture as PNG bytes; throws base::Error if drawing or encoding failed.
  std::string png() const {
    check("draw the picture");
    cairo_surface_flush(surface_.get());
    std::string out;
    const cairo_status_t st = cairo_surface_write_to_png_stream(surface_.get(), append_png, &out);
    if (st != CAIRO_STATUS_SUCCESS)
      throw base::Error(std::string("cannot encode the PNG: ") + cairo_status_to_string(st));
    return out;
  }

 private:
  struct SurfaceDeleter {
    void operator()(cairo_surface_t* s) const noexcept { cairo_surface_destroy(s); }
  };
  struct ContextDeleter {
    void operator()(cairo_t* c) const noexcept { cairo_destroy(c); }
  };
  static cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
    try {
      static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
      return CAIRO_STATUS_SUCCESS;
    } catch (...) {
      return CAIRO_STATUS_NO_MEMORY;
    }
  }
  void check(const char* what) const {
    cairo_status_t st = cairo_surface_status(surface_.get());
    if (st == CAIRO_STATUS_SUCCESS) st = cairo_status(cr_.get());
    if (st != CAIRO_STATUS_SUCCESS)
      throw base::Error(std::string("cannot ") + what + ": " + cairo_status_to_string(st));
  }
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface_;
  std::unique_ptr<cairo_t, ContextDeleter> cr_;
};

}  // namespace troupe::app::plot
