#include "gui/gl_3d.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "gui/gl_program.h"

namespace troupe::gui {

using motion::Vec3;

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;     // cm
layout(location = 1) in vec4 a_colour;
layout(location = 2) in float a_size;   // point diameter, cm
uniform mat4 u_mvp;
uniform float u_pixels;                 // viewport pixels per cm at 1 cm from the eye
out vec4 v_colour;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  gl_PointSize = max(2.0, a_size * u_pixels / max(gl_Position.w, 1e-3));
  v_colour = a_colour;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec4 v_colour;
uniform int u_round;
out vec4 frag;
void main() {
  if (u_round == 1) {
    float r = length(gl_PointCoord - vec2(0.5));
    if (r > 0.5) discard;
    frag = vec4(v_colour.rgb * (r > 0.36 ? 0.55 : 1.0), v_colour.a);  // a dark rim
  } else {
    frag = v_colour;
  }
}
)";

}  // namespace

Gl3d::~Gl3d() {
  if (program_) glDeleteProgram(program_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

bool Gl3d::init() {
  program_ = make_gl_program(kVertexShader, kFragmentShader, error_);
  if (!program_) return false;
  u_mvp_ = glGetUniformLocation(program_, "u_mvp");
  u_pixels_ = glGetUniformLocation(program_, "u_pixels");
  u_round_ = glGetUniformLocation(program_, "u_round");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  constexpr GLsizei stride = sizeof(Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                        reinterpret_cast<const void*>(offsetof(Vertex, colour)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, size)));
  glBindVertexArray(0);
  return true;
}

Gl3d::Vertex Gl3d::vertex(const Vec3& p, std::uint32_t colour, float size) {
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), colour, size};
}

void Gl3d::begin(const OrbitCamera& camera, int x, int y, int width, int height) {
  eye_ = camera.eye();
  width_ = std::max(1, width);
  height_ = std::max(1, height);
  const Mat4 m = camera.view_projection(static_cast<double>(width_) / height_);
  for (std::size_t i = 0; i < 16; ++i) mvp_[i] = static_cast<float>(m[i]);
  pixels_per_cm_ = static_cast<float>(camera.pixels_per_cm_at_unit(height_));
  glViewport(x, y, width_, height_);
  tris_.clear();
  lines_.clear();
  points_.clear();
}

void Gl3d::line(const Vec3& a, const Vec3& b, std::uint32_t colour) {
  lines_.push_back(vertex(a, colour));
  lines_.push_back(vertex(b, colour));
}

void Gl3d::bone(const Vec3& a, const Vec3& b, double width_cm, std::uint32_t colour) {
  // Sideways: across the bone and the line of sight.
  const Vec3 axis = b - a, view = (a + b) * 0.5 - eye_;
  Vec3 side = motion::cross(axis, view);
  const double n = motion::norm(side);
  if (!(n > 1e-9)) return line(a, b, colour);
  side = side * (0.5 * width_cm / n);
  const Vertex v[4] = {vertex(a - side, colour), vertex(a + side, colour), vertex(b + side, colour),
                       vertex(b - side, colour)};
  tris_.insert(tris_.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
}

void Gl3d::point(const Vec3& p, double diameter_cm, std::uint32_t colour) {
  points_.push_back(vertex(p, colour, static_cast<float>(diameter_cm)));
}

void Gl3d::grid(const Vec3& centre, double half, double spacing, std::uint32_t minor, std::uint32_t major) {
  if (!(spacing > 0) || !(half > 0)) return;
  const long n = static_cast<long>(std::ceil(half / spacing));
  const long cx = std::lround(centre.x / spacing), cz = std::lround(centre.z / spacing);
  const double x0 = static_cast<double>(cx - n) * spacing, x1 = static_cast<double>(cx + n) * spacing;
  const double z0 = static_cast<double>(cz - n) * spacing, z1 = static_cast<double>(cz + n) * spacing;
  for (long k = -n; k <= n; ++k) {
    const double x = static_cast<double>(cx + k) * spacing, z = static_cast<double>(cz + k) * spacing;
    line({x, 0, z0}, {x, 0, z1}, (cx + k) % 5 == 0 ? major : minor);
    line({x0, 0, z}, {x1, 0, z}, (cz + k) % 5 == 0 ? major : minor);
  }
}

void Gl3d::axes(const motion::Transform& frame, double length, double width) {
  static constexpr std::uint32_t kColours[3] = {rgba(225, 35, 35), rgba(30, 170, 40), rgba(35, 70, 230)};
  const Vec3 o = frame.translation;
  for (int k = 0; k < 3; ++k) {
    Vec3 u;
    u[k] = length;
    bone(o, frame.apply(u), width, kColours[k]);
  }
  point(o, 1.6 * width, rgba(40, 40, 40));
}

void Gl3d::flush() {
  all_.clear();
  all_.insert(all_.end(), tris_.begin(), tris_.end());
  all_.insert(all_.end(), lines_.begin(), lines_.end());
  all_.insert(all_.end(), points_.begin(), points_.end());
  if (all_.empty()) return;
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  const auto bytes = static_cast<GLsizeiptr>(all_.size() * sizeof(Vertex));
  if (all_.size() > capacity_) {
    capacity_ = std::max(all_.size(), 2 * capacity_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity_ * sizeof(Vertex)), nullptr, GL_STREAM_DRAW);
  }
  glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, all_.data());

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_CULL_FACE);
  glUseProgram(program_);
  glUniformMatrix4fv(u_mvp_, 1, GL_FALSE, mvp_);
  glUniform1f(u_pixels_, pixels_per_cm_);
  glBindVertexArray(vao_);
  const auto t = static_cast<GLint>(tris_.size()), l = static_cast<GLint>(lines_.size()),
             p = static_cast<GLint>(points_.size());
  glUniform1i(u_round_, 0);
  if (t) glDrawArrays(GL_TRIANGLES, 0, t);
  if (l) glDrawArrays(GL_LINES, t, l);
  glUniform1i(u_round_, 1);
  if (p) glDrawArrays(GL_POINTS, t + l, p);
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
}

}  // namespace troupe::gui
