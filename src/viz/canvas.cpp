#include "viz/canvas.h"

#include <dlfcn.h>

#include <cstring>

#include "base/error.h"

namespace troupe::viz {

namespace {

cairo_status_t append_png(void* closure, const unsigned char* data, unsigned int length) {
  try {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  } catch (...) {
    return CAIRO_STATUS_NO_MEMORY;
  }
}

}  // namespace

void check_size(int width, int height, const std::string& what) {
  if (width < kMinImageSize || width > kMaxImageSize || height < kMinImageSize || height > kMaxImageSize)
    throw base::Error(what + " size " + std::to_string(width) + "x" + std::to_string(height) + " is outside " +
                      std::to_string(kMinImageSize) + ".." + std::to_string(kMaxImageSize) + " pixels");
}

void set_colour(cairo_t* cr, base::Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha * (c.a / 255.0));
}

Canvas::Canvas(int width, int height, base::Rgb background)
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)), cr_(cairo_create(surface_.get())) {
  check("create the image");
  set_colour(cr(), background);
  cairo_paint(cr());
  cairo_set_line_cap(cr(), CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr(), CAIRO_LINE_JOIN_ROUND);
}

std::string Canvas::png() const {
  check("draw the picture");
  cairo_surface_flush(surface_.get());
  std::string out;
  const cairo_status_t st = cairo_surface_write_to_png_stream(surface_.get(), append_png, &out);
  if (st != CAIRO_STATUS_SUCCESS)
    throw base::Error(std::string("cannot encode the PNG: ") + cairo_status_to_string(st));
  return out;
}

void Canvas::check(const char* what) const {
  cairo_status_t st = cairo_surface_status(surface_.get());
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_status(cr_.get());
  if (st != CAIRO_STATUS_SUCCESS) throw base::Error(std::string("cannot ") + what + ": " + cairo_status_to_string(st));
}

void free_caches() {
  cairo_debug_reset_static_data();
  // fontconfig is loaded by cairo, not linked by troupe: look FcFini up at run time.
  if (void* sym = ::dlsym(RTLD_DEFAULT, "FcFini")) {
    void (*fc_fini)() = nullptr;
    static_assert(sizeof fc_fini == sizeof sym);
    std::memcpy(&fc_fini, &sym, sizeof fc_fini);
    fc_fini();
  }
}

}  // namespace troupe::viz
