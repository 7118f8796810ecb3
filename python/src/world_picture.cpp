#include "world_picture.hpp"

#include <stdexcept>

#include "app/offscreen_renderer.hpp"
#include "render/image_output.hpp"

namespace ooze::python {

void render_png(const World& world, const std::string& path, int width, int height,
                const std::string& view_name, const std::string& caption) {
  render::ViewOptions view;
  if (!app::view_from_name(view_name, &view))
    throw std::invalid_argument("view must be surface, particles, density or velocity, got '" +
                                view_name + "'");
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("size must be 16 to 8192 pixels each way, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  // A context per picture: an OpenGL context belongs to the thread that made
  // it current, and Python may call from any thread.
  std::string error, note;
  std::unique_ptr<app::OffscreenRenderer> renderer =
      app::OffscreenRenderer::create(width, height, &error, &note);
  if (!renderer) throw std::runtime_error(error);
  std::vector<std::string> lines;
  if (!caption.empty()) lines.push_back(caption);
  render::write_png(path, width, height, renderer->draw(world, view, lines, 1.0f / 60));
}

}  // namespace ooze::python
