// An OpenGL shader program from vertex and fragment sources (GLSL 330 core).
#pragma once

#include <string>

namespace troupe::gui {

// Compiles and links; returns the program, or 0 with `error` set to the
// compiler's or linker's log.
unsigned make_gl_program(const char* vertex_source, const char* fragment_source, std::string& error);

}  // namespace troupe::gui
