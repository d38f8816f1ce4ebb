// A small 3D renderer for the performance viewer (OpenGL 3.3 core, one
// shader from make_gl_program): camera-facing ribbons for bones (thin
// quads of a width in cm, so they thicken as the camera comes closer),
// one-pixel lines for the ground grid, round points sized in cm for joints,
// and sensor frames as three short red/green/blue axes. Everything of a
// frame is queued, then drawn at flush() in three draw calls (triangles,
// lines, points) from one vertex buffer, depth tested. The queues keep
// their capacity from frame to frame: after the first frames nothing is
// allocated. Requires a current OpenGL context.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gui/colour.h"
#include "gui/perf_viewer.h"
#include "motion/vec.h"

namespace troupe::gui {

class Gl3d {
 public:
  Gl3d() = default;
  ~Gl3d();
  Gl3d(const Gl3d&) = delete;
  Gl3d& operator=(const Gl3d&) = delete;

  // Compiles the shader and makes the buffers; false and error() on failure.
  bool init();
  const std::string& error() const { return error_; }

  // Starts a frame: the camera and the viewport, framebuffer pixels (x, y
  // of its lower-left corner, as glViewport).
  void begin(const OrbitCamera& camera, int x, int y, int width, int height);

  // Queued for flush(); positions in cm (world).
  void line(const motion::Vec3& a, const motion::Vec3& b, std::uint32_t colour);
  // A ribbon from a to b, `width_cm` wide, turned to face the camera.
  void bone(const motion::Vec3& a, const motion::Vec3& b, double width_cm, std::uint32_t colour);
  // A disc `diameter_cm` across (at least 2 pixels).
  void point(const motion::Vec3& p, double diameter_cm, std::uint32_t colour);
  // Lines on the ground plane y = 0 every `spacing_cm` within `half_extent_cm`
  // of `centre` (snapped to the spacing), every fifth in `major`.
  void grid(const motion::Vec3& centre, double half_extent_cm, double spacing_cm, std::uint32_t minor,
            std::uint32_t major);
  // The frame's x, y, z axes `length_cm` long in red, green and blue, and a dot at its origin.
  void axes(const motion::Transform& frame, double length_cm, double width_cm);

  void flush();
  std::size_t queued() const { return tris_.size() + lines_.size() + points_.size(); }

 private:
  struct Vertex {
    float x, y, z;         // cm
    std::uint32_t colour;  // rgba
    float size;            // points: diameter, cm; else 0
  };
  static Vertex vertex(const motion::Vec3& p, std::uint32_t colour, float size = 0);

  unsigned program_ = 0, vao_ = 0, vbo_ = 0;
  int u_mvp_ = -1, u_pixels_ = -1, u_round_ = -1;
  std::size_t capacity_ = 0;  // vertices the buffer holds
  std::string error_;
  motion::Vec3 eye_;
  float mvp_[16] = {};
  float pixels_per_cm_ = 1;  // at one cm from the eye
  int width_ = 1, height_ = 1;
  std::vector<Vertex> tris_, lines_, points_, all_;
};

}  // namespace troupe::gui
