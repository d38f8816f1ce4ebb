// Batched 2D drawing with OpenGL 3.3 core for the editor's top view: one
// shader, coloured vertices, line strips and round points. The paths (all
// characters, hundreds of thousands of points) live in one vertex buffer
// drawn with a single glMultiDrawArrays call and re-uploaded only when the
// scene's revision changes; small things (cages, the lasso, pins,
// characters) are collected per frame and drawn at flush(). Requires a
// current OpenGL context (crowd_editor_app.cpp makes one with GLFW).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "crowd/scene.h"
#include "gui/colour.h"
#include "gui/view2d.h"

namespace troupe::gui {

// A colour per character, the same as the command line's pictures use
// for the same index (hue spread by the golden angle).
std::uint32_t character_colour(int index, int alpha = 200);

class GlCanvas {
 public:
  GlCanvas() = default;
  ~GlCanvas();
  GlCanvas(const GlCanvas&) = delete;
  GlCanvas& operator=(const GlCanvas&) = delete;

  // Compiles the shader and makes the buffers; false and error() on failure.
  bool init();
  const std::string& error() const { return error_; }

  // Starts a frame of the view's canvas; `pixel_ratio` = framebuffer
  // pixels per window pixel, `window_height` in window pixels.
  void begin(const View2D& view, double pixel_ratio, double window_height);

  // The scene's paths, uploaded when `revision` differs from the last
  // upload's, drawn now. Returns the upload time in ms (0 when none).
  double draw_paths(const crowd::Scene& scene, std::uint64_t revision);

  // A layer of 1-pixel segments that changes only with the scene (the
  // interactions, the time tracks): `fill` queues its segments (segment(),
  // line_strip()) and they are uploaded to the layer's own buffer when
  // `revision` differs from the layer's last; then drawn, one draw call.
  // Layers are numbered from 0.
  void draw_layer(int layer, std::uint64_t revision, const std::function<void(GlCanvas&)>& fill);

  // Queued for flush().
  void line_strip(const std::vector<Vec2>& points, std::uint32_t colour, bool closed = false);
  void segment(Vec2 a, Vec2 b, std::uint32_t colour);
  // A segment `width_px` pixels wide (two triangles), and a closed or open
  // polyline of them: core-profile OpenGL draws lines 1 pixel wide only.
  void thick_segment(Vec2 a, Vec2 b, std::uint32_t colour, double width_px);
  void thick_strip(const std::vector<Vec2>& points, std::uint32_t colour, double width_px, bool closed = false);
  void point(Vec2 p, std::uint32_t colour, float size_px);
  void flush();

 private:
  struct Vertex {
    float x, y;  // metres relative to origin_
    std::uint32_t colour;
  };
  void set_uniforms(float point_size) const;
  void draw(const std::vector<Vertex>& v, unsigned mode, float point_size);

  unsigned program_ = 0, vao_ = 0, vbo_ = 0, paths_vao_ = 0, paths_vbo_ = 0;
  int u_scale_ = -1, u_offset_ = -1, u_point_ = -1, u_round_ = -1;
  std::string error_;
  Vec2 origin_{};  // the world point the vertices are relative to (float precision)
  bool origin_set_ = false;
  View2D view_;
  std::uint64_t uploaded_revision_ = 0;
  std::vector<int> firsts_;
  std::vector<int> counts_;
  std::size_t path_vertices_ = 0;
  std::vector<Vertex> scratch_;    // the paths' vertices while uploading
  std::vector<Vertex> lines_;      // queued segments (GL_LINES)
  std::vector<Vertex> triangles_;  // queued thick segments (GL_TRIANGLES)
  std::vector<Vertex> points_;     // queued points, in runs of one size
  struct PointRun {
    std::size_t first, count;
    float size;
  };
  std::vector<PointRun> runs_;
  struct Layer {
    unsigned vao = 0, vbo = 0;
    std::size_t count = 0;       // vertices
    std::uint64_t revision = 0;  // of the last upload (0: none)
    Vec2 origin;                 // origin_ at that upload
  };
  std::vector<Layer> layers_;
};

}  // namespace troupe::gui
