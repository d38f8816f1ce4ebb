#include "gui/gl_canvas.h"
#include "base/clock.h"

#include <epoxy/gl.h>

#include <chrono>

#include "crowd/palette.h"
#include "gui/gl_program.h"

namespace troupe::gui {

std::uint32_t character_colour(int index, int alpha) {
  const base::Rgb c = crowd::character_rgb(static_cast<std::size_t>(index));
  return rgba(c.r, c.g, c.b, alpha);
}

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_colour;
uniform vec2 u_scale;
uniform vec2 u_offset;
uniform float u_point;
out vec4 v_colour;
void main() {
  gl_Position = vec4((a_pos + u_offset) * u_scale, 0.0, 1.0);
  gl_PointSize = u_point;
  v_colour = a_colour;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec4 v_colour;
uniform int u_round;
out vec4 frag;
void main() {
  if (u_round == 1 && length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
  frag = v_colour;
}
)";

void vertex_layout(unsigned vao, unsigned vbo) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 12, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, 12, reinterpret_cast<const void*>(8));
  glBindVertexArray(0);
}

}  // namespace

GlCanvas::~GlCanvas() {
  for (const Layer& l : layers_) {
    glDeleteBuffers(1, &l.vbo);
    glDeleteVertexArrays(1, &l.vao);
  }
  if (program_) glDeleteProgram(program_);
  const unsigned buffers[] = {vbo_, paths_vbo_};
  const unsigned arrays[] = {vao_, paths_vao_};
  glDeleteBuffers(2, buffers);
  glDeleteVertexArrays(2, arrays);
}

bool GlCanvas::init() {
  program_ = make_gl_program(kVertexShader, kFragmentShader, error_);
  if (!program_) return false;
  u_scale_ = glGetUniformLocation(program_, "u_scale");
  u_offset_ = glGetUniformLocation(program_, "u_offset");
  u_point_ = glGetUniformLocation(program_, "u_point");
  u_round_ = glGetUniformLocation(program_, "u_round");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glGenVertexArrays(1, &paths_vao_);
  glGenBuffers(1, &paths_vbo_);
  vertex_layout(vao_, vbo_);
  vertex_layout(paths_vao_, paths_vbo_);
  return true;
}

void GlCanvas::begin(const View2D& view, double pixel_ratio, double window_height) {
  view_ = view;
  const auto px = [&](double v) { return static_cast<GLint>(std::lround(v * pixel_ratio)); };
  glViewport(px(view.origin.x), px(window_height - view.origin.y - view.size.y), px(view.size.x), px(view.size.y));
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_DEPTH_TEST);
  lines_.clear();
  triangles_.clear();
  points_.clear();
  runs_.clear();
}

void GlCanvas::set_uniforms(float point_size) const {
  glUseProgram(program_);
  glUniform2f(u_scale_, static_cast<float>(2 * view_.pixels_per_metre / view_.size.x),
              static_cast<float>(2 * view_.pixels_per_unit_y() / view_.size.y));
  glUniform2f(u_offset_, static_cast<float>(origin_.x - view_.centre.x),
              static_cast<float>(origin_.y - view_.centre.y));
  glUniform1f(u_point_, point_size);
  glUniform1i(u_round_, point_size > 2 ? 1 : 0);
}

double GlCanvas::draw_paths(const crowd::Scene& scene, std::uint64_t revision) {
  double upload_ms = 0;
  if (revision != uploaded_revision_) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!origin_set_) {
      // Vertices are floats relative to a point of the scene (metres).
      for (const auto& c : scene.characters)
        if (!c.path.empty()) {
          origin_ = c.path[0];
          break;
        }
      origin_set_ = true;
    }
    scratch_.clear();
    firsts_.clear();
    counts_.clear();
    for (std::size_t c = 0; c < scene.characters.size(); ++c) {
      const auto& ch = scene.characters[c];
      const std::uint32_t colour = character_colour(static_cast<int>(c), 170);
      firsts_.push_back(static_cast<int>(scratch_.size()));
      counts_.push_back(static_cast<int>(ch.path.size()));
      for (const Vec2& p : ch.path)
        scratch_.push_back({static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y), colour});
    }
    glBindBuffer(GL_ARRAY_BUFFER, paths_vbo_);
    const auto bytes = static_cast<GLsizeiptr>(scratch_.size() * sizeof(Vertex));
    if (scratch_.size() != path_vertices_)
      glBufferData(GL_ARRAY_BUFFER, bytes, scratch_.data(), GL_DYNAMIC_DRAW);
    else
      glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, scratch_.data());
    path_vertices_ = scratch_.size();
    uploaded_revision_ = revision;
    upload_ms = base::ms_since(t0);
  }
  set_uniforms(1);
  glBindVertexArray(paths_vao_);
  glMultiDrawArrays(GL_LINE_STRIP, firsts_.data(), counts_.data(), static_cast<GLsizei>(firsts_.size()));
  glBindVertexArray(0);
  return upload_ms;
}

void GlCanvas::segment(Vec2 a, Vec2 b, std::uint32_t colour) {
  lines_.push_back({static_cast<float>(a.x - origin_.x), static_cast<float>(a.y - origin_.y), colour});
  lines_.push_back({static_cast<float>(b.x - origin_.x), static_cast<float>(b.y - origin_.y), colour});
}

void GlCanvas::draw_layer(int layer, std::uint64_t revision, const std::function<void(GlCanvas&)>& fill) {
  if (layer < 0) return;
  if (static_cast<std::size_t>(layer) >= layers_.size()) layers_.resize(static_cast<std::size_t>(layer) + 1);
  Layer& l = layers_[static_cast<std::size_t>(layer)];
  if (!l.vao) {
    glGenVertexArrays(1, &l.vao);
    glGenBuffers(1, &l.vbo);
    vertex_layout(l.vao, l.vbo);
  }
  if (l.revision != revision || !(l.origin == origin_)) {
    std::vector<Vertex> queued;
    queued.swap(lines_);  // what the frame queued so far waits
    fill(*this);
    glBindBuffer(GL_ARRAY_BUFFER, l.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines_.size() * sizeof(Vertex)), lines_.data(),
                 GL_DYNAMIC_DRAW);
    l.count = lines_.size();
    l.revision = revision;
    l.origin = origin_;
    lines_.swap(queued);
  }
  if (l.count == 0) return;
  set_uniforms(1);
  glBindVertexArray(l.vao);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(l.count));
  glBindVertexArray(0);
}

void GlCanvas::thick_segment(Vec2 a, Vec2 b, std::uint32_t colour, double width_px) {
  // The offset across the segment, in pixels, back to world units per axis.
  const Vec2 d{(b.x - a.x) * view_.pixels_per_metre, (b.y - a.y) * view_.pixels_per_unit_y()};
  const double len = norm(d);
  if (!(len > 0)) return;
  const Vec2 np = (0.5 * width_px / len) * base::rot90(d);
  const Vec2 n{np.x / view_.pixels_per_metre, np.y / view_.pixels_per_unit_y()};
  const auto v = [&](Vec2 p) {
    triangles_.push_back({static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y), colour});
  };
  v(a - n), v(a + n), v(b + n);
  v(a - n), v(b + n), v(b - n);
}

void GlCanvas::thick_strip(const std::vector<Vec2>& pts, std::uint32_t colour, double width_px, bool closed) {
  for (std::size_t k = 1; k < pts.size(); ++k) thick_segment(pts[k - 1], pts[k], colour, width_px);
  if (closed && pts.size() > 2) thick_segment(pts.back(), pts.front(), colour, width_px);
}

void GlCanvas::line_strip(const std::vector<Vec2>& pts, std::uint32_t colour, bool closed) {
  for (std::size_t k = 1; k < pts.size(); ++k) segment(pts[k - 1], pts[k], colour);
  if (closed && pts.size() > 2) segment(pts.back(), pts.front(), colour);
}

void GlCanvas::point(Vec2 p, std::uint32_t colour, float size_px) {
  if (runs_.empty() || runs_.back().size != size_px) runs_.push_back({points_.size(), 0, size_px});
  points_.push_back({static_cast<float>(p.x - origin_.x), static_cast<float>(p.y - origin_.y), colour});
  ++runs_.back().count;
}

void GlCanvas::draw(const std::vector<Vertex>& v, unsigned mode, float point_size) {
  if (v.empty()) return;
  set_uniforms(point_size);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), GL_STREAM_DRAW);
  glDrawArrays(mode, 0, static_cast<GLsizei>(v.size()));
  glBindVertexArray(0);
}

void GlCanvas::flush() {
  draw(lines_, GL_LINES, 1);
  draw(triangles_, GL_TRIANGLES, 1);
  triangles_.clear();
  for (const PointRun& r : runs_) {
    scratch_.assign(points_.begin() + static_cast<std::ptrdiff_t>(r.first),
                    points_.begin() + static_cast<std::ptrdiff_t>(r.first + r.count));
    draw(scratch_, GL_POINTS, r.size);
  }
  lines_.clear();
  points_.clear();
  runs_.clear();
  // scratch_ held the points; the paths re-upload from the scene when needed.
}

}  // namespace troupe::gui
