// The page's picture: a WebGL2 context on the page's canvas and the desktop's
// renderer (src/render) drawing snapshots of a WebWorld into it.
#pragma once

#include <memory>
#include <string>

#include "render/renderer.hpp"
#include "render/snapshot.hpp"
#include "web/web_world.hpp"

namespace ooze::web {

class WebView {
 public:
  // Creates the WebGL2 context on the canvas (a CSS selector such as
  // "#canvas"). "" on success, else why not.
  std::string open(const std::string& canvas);
  // The desktop panel's views, each on or off (render::ViewOptions).
  void draw(const WebWorld& world, int width, int height, bool surface, bool particles,
            bool density, bool velocity, bool springs, bool grid);
  // Pixel (from the canvas's top-left, device pixels) to world coordinates,
  // for the last picture drawn.
  float world_x(float pixel_x, float pixel_y) const;
  float world_y(float pixel_x, float pixel_y) const;
  float pixels_per_metre() const { return renderer_ ? renderer_->pixels_per_metre() : 1.0f; }
  float arrow_reference_speed() const {
    return renderer_ ? renderer_->arrow_reference_speed() : 1.0f;
  }

 private:
  int context_ = 0;  // EMSCRIPTEN_WEBGL_CONTEXT_HANDLE
  std::unique_ptr<render::Renderer> renderer_;
  render::Snapshot snapshot_;
};

}  // namespace ooze::web
