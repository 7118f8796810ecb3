// The OpenGL the renderer draws with: OpenGL 3.3 core through libepoxy on the
// desktop, OpenGL ES 3.0 (WebGL2) in the browser build. Their shading languages
// differ in the first lines only, so every shader is written once, without a
// #version line, and compiled after kShaderPrelude.
#pragma once

#if defined(__EMSCRIPTEN__)
#include <GLES3/gl3.h>
#else
#include <epoxy/gl.h>
#endif

namespace ooze::render {

#if defined(__EMSCRIPTEN__)
// GLSL ES 3.00 has no default precision for floats in fragment shaders.
inline constexpr const char* kShaderPrelude = "#version 300 es\nprecision highp float;\n";
#else
inline constexpr const char* kShaderPrelude = "#version 330 core\n";
#endif

}  // namespace ooze::render
