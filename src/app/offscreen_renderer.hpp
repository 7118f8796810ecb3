// Pictures of a World with no window: an OpenGL 3.3 context on EGL (no
// display at all) or, where EGL is missing, on an Xvfb of its own; a
// framebuffer, the renderer and its legends. `ooze render` and the Python
// module's World.render draw through it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ooze/world.hpp"
#include "render/renderer.hpp"

namespace ooze::app {

// The views by name: surface, particles, density or velocity. False for any other name.
bool view_from_name(const std::string& name, render::ViewOptions* view);

class OffscreenRenderer {
 public:
  // Null, with the reason in *error, when no context can be made. *note says
  // when it fell back to Xvfb, and why ("" when EGL worked).
  // OOZE_RENDER_NO_EGL=1 skips EGL, so that the fallback can be tested.
  static std::unique_ptr<OffscreenRenderer> create(int width, int height, std::string* error,
                                                   std::string* note);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The world as the view shows it, with the caption's lines at the top left
  // and the view's legends: RGBA, rows top to bottom. dt is the time since
  // the last picture, for the overlay's clock.
  std::vector<uint8_t> draw(const World& world, const render::ViewOptions& view,
                            const std::vector<std::string>& caption, float dt);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  OffscreenRenderer() = default;
  struct Parts;
  int width_ = 0, height_ = 0;
  std::unique_ptr<Parts> parts_;
};

}  // namespace ooze::app
