// The fallback of `ooze render` where EGL is missing: it starts its own Xvfb
// on a free display and makes an OpenGL 3.3 core context in a hidden SDL
// window there. Drawing still goes to an off-screen framebuffer; the window
// only carries the context.
#pragma once

#include <SDL.h>
#include <sys/types.h>

#include <memory>
#include <string>

namespace ooze::app {

class XvfbContext {
 public:
  // Null, with the reason, when Xvfb is not installed or does not start.
  static std::unique_ptr<XvfbContext> create(std::string* error);
  ~XvfbContext();
  XvfbContext(const XvfbContext&) = delete;
  XvfbContext& operator=(const XvfbContext&) = delete;
  const std::string& display() const { return display_; }

 private:
  XvfbContext() = default;
  pid_t server_ = -1;
  std::string display_;
  SDL_Window* window_ = nullptr;
  SDL_GLContext gl_ = nullptr;
};

}  // namespace ooze::app
