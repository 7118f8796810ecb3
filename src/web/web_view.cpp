#include "web/web_view.hpp"

#include <emscripten/html5.h>

namespace ooze::web {

std::string WebView::open(const std::string& canvas) {
  EmscriptenWebGLContextAttributes attributes;
  emscripten_webgl_init_context_attributes(&attributes);
  attributes.majorVersion = 2;
  attributes.minorVersion = 0;
  attributes.alpha = false;
  attributes.antialias = false;
  attributes.depth = false;
  attributes.stencil = false;
  // The screenshot button reads the canvas after the frame was drawn.
  attributes.preserveDrawingBuffer = true;
  const EMSCRIPTEN_WEBGL_CONTEXT_HANDLE context =
      emscripten_webgl_create_context(canvas.c_str(), &attributes);
  if (context <= 0) return "this browser has no WebGL2";
  emscripten_webgl_make_context_current(context);
  // The smooth surface accumulates into a half-float target (renderer.hpp).
  if (!emscripten_webgl_enable_extension(context, "EXT_color_buffer_float") &&
      !emscripten_webgl_enable_extension(context, "EXT_color_buffer_half_float"))
    return "this browser's WebGL2 cannot draw into float textures";
  emscripten_webgl_enable_extension(context, "EXT_float_blend");
  context_ = static_cast<int>(context);
  try {
    renderer_ = std::make_unique<render::Renderer>();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void WebView::draw(const WebWorld& world, int width, int height, bool surface, bool particles,
                   bool density, bool velocity, bool springs, bool grid) {
  if (!renderer_ || !world.loaded()) return;
  render::ViewOptions options;
  options.surface = surface;
  options.particles = particles;
  options.density = density;
  options.velocity = velocity;
  options.springs = springs;
  options.grid = grid;
  render::SnapshotOptions what;
  what.densities = density;
  what.springs = springs && world.world().spring_count() > 0;
  render::take_snapshot(world.world(), what, &snapshot_);
  renderer_->draw(snapshot_, options, width, height, {0, 0, width, height});
}

float WebView::world_x(float pixel_x, float pixel_y) const {
  return renderer_ ? renderer_->to_world(pixel_x, pixel_y).x : 0.0f;
}

float WebView::world_y(float pixel_x, float pixel_y) const {
  return renderer_ ? renderer_->to_world(pixel_x, pixel_y).y : 0.0f;
}

}  // namespace ooze::web
