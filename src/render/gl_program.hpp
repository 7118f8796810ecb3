// Small OpenGL helpers: compiling and linking GLSL programs with readable errors.
#pragma once

#include "render/gl.hpp"

#include <string>

namespace ooze::render {

// Compiles and links a vertex and a fragment shader; throws std::runtime_error
// with the driver's log when either fails.
GLuint link_program(const char* name, const char* vertex_source, const char* fragment_source);

}  // namespace ooze::render
