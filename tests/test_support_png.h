// PNG decoding for the picture tests (test_plot, test_crowd_render): the
// pixels of a PNG as RGB, through cairo. Fails the test on bytes that are
// not a PNG.
#pragma once

#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "base/colour.h"
#include "viz/canvas.h"

namespace troupe::test {

using Rgb = troupe::base::Rgb;

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> px;  // row-major
  Rgb at(int x, int y) const {
    return px[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
};

struct PngReader {
  const std::string* bytes;
  std::size_t pos;
};

cairo_status_t read_png(void* closure, unsigned char* data, unsigned int length) {
  auto* r = static_cast<PngReader*>(closure);
  if (r->bytes->size() - r->pos < length) return CAIRO_STATUS_READ_ERROR;
  std::memcpy(data, r->bytes->data() + r->pos, length);
  r->pos += length;
  return CAIRO_STATUS_SUCCESS;
}

// Decodes PNG bytes with cairo; fails the test (and returns an empty image) when they are not a PNG.
Image decode(const std::string& png) {
  Image img;
  PngReader reader{&png, 0};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read_png, &reader);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    ADD_FAILURE() << "cannot decode the PNG: " << cairo_status_to_string(cairo_surface_status(s));
    cairo_surface_destroy(s);
    return img;
  }
  cairo_surface_flush(s);
  const cairo_format_t format = cairo_image_surface_get_format(s);
  EXPECT_TRUE(format == CAIRO_FORMAT_RGB24 || format == CAIRO_FORMAT_ARGB32) << format;
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  img.px.reserve(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::uint32_t p = 0;
      std::memcpy(&p, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
      if (format == CAIRO_FORMAT_ARGB32) {
        EXPECT_EQ(p >> 24, 0xFFu) << "pixel " << x << "," << y << " not opaque";
      }
      img.px.push_back({static_cast<unsigned char>((p >> 16) & 0xFF), static_cast<unsigned char>((p >> 8) & 0xFF),
                        static_cast<unsigned char>(p & 0xFF)});
    }
  cairo_surface_destroy(s);
  return img;
}

// Frees cairo's and fontconfig's process-wide caches after the tests, so
// LeakSanitizer (the ASan build runs the picture tests with
// detect_leaks=1) reports only real leaks. Register it once per test
// program: testing::AddGlobalTestEnvironment(new FreeCairoCaches).
class FreeCairoCaches : public testing::Environment {
 public:
  void TearDown() override { troupe::viz::free_caches(); }
};

}  // namespace troupe::test
