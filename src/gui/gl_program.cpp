#include "gui/gl_program.h"

#include <epoxy/gl.h>

namespace troupe::gui {

namespace {

unsigned compile(unsigned kind, const char* source, std::string& error) {
  const unsigned s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    error = std::string(kind == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

}  // namespace

unsigned make_gl_program(const char* vertex_source, const char* fragment_source, std::string& error) {
  const unsigned vs = compile(GL_VERTEX_SHADER, vertex_source, error);
  if (!vs) return 0;
  const unsigned fs = compile(GL_FRAGMENT_SHADER, fragment_source, error);
  if (!fs) {
    glDeleteShader(vs);
    return 0;
  }
  const unsigned p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    error = std::string("shader link: ") + log;
    glDeleteProgram(p);
    return 0;
  }
  return p;
}

}  // namespace troupe::gui
