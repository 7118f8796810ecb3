#include "app/offscreen_renderer.hpp"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cstdlib>

#include "app/xvfb_context.hpp"
#include "render/headless_context.hpp"
#include "render/image_output.hpp"
#include "render/overlay.hpp"
#include "render/snapshot.hpp"

namespace ooze::app {

bool view_from_name(const std::string& name, render::ViewOptions* view) {
  *view = render::ViewOptions{};
  if (name == "surface") return true;
  if (name == "particles") {
    view->surface = false;
    view->particles = true;
    return true;
  }
  if (name == "density") {
    view->density = true;
    return true;
  }
  if (name == "velocity") {
    view->velocity = true;
    return true;
  }
  return false;
}

namespace {

// ImGui draws the legends; with no platform backend it only needs a size and a clock.
struct OverlayContext {
  OverlayContext(int width, int height) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~OverlayContext() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext();
  }
  OverlayContext(const OverlayContext&) = delete;
  OverlayContext& operator=(const OverlayContext&) = delete;
};

}  // namespace

// Declared in the order they are made; destroyed in reverse, the context last.
struct OffscreenRenderer::Parts {
  std::unique_ptr<render::HeadlessContext> egl;
  std::unique_ptr<XvfbContext> xvfb;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<render::OffscreenTarget> target;
  std::unique_ptr<OverlayContext> overlay;
  render::Snapshot snapshot;
};

std::unique_ptr<OffscreenRenderer> OffscreenRenderer::create(int width, int height,
                                                             std::string* error,
                                                             std::string* note) {
  auto parts = std::make_unique<Parts>();
  std::string egl_error, xvfb_error;
  const char* no_egl = std::getenv("OOZE_RENDER_NO_EGL");
  if (!no_egl || std::string(no_egl) != "1")
    parts->egl = render::HeadlessContext::create(&egl_error);
  else
    egl_error = "skipped (OOZE_RENDER_NO_EGL=1)";
  note->clear();
  if (!parts->egl) {
    parts->xvfb = XvfbContext::create(&xvfb_error);
    if (!parts->xvfb) {
      *error = "cannot create an off-screen OpenGL 3.3 context: EGL: " + egl_error +
               "; Xvfb: " + xvfb_error;
      return nullptr;
    }
    *note = "EGL: " + egl_error + "; rendering on our own Xvfb " + parts->xvfb->display();
  }
  parts->renderer = std::make_unique<render::Renderer>();
  parts->target = std::make_unique<render::OffscreenTarget>(width, height);
  parts->overlay = std::make_unique<OverlayContext>(width, height);
  std::unique_ptr<OffscreenRenderer> r(new OffscreenRenderer);
  r->width_ = width;
  r->height_ = height;
  r->parts_ = std::move(parts);
  return r;
}

OffscreenRenderer::~OffscreenRenderer() = default;

std::vector<uint8_t> OffscreenRenderer::draw(const World& world, const render::ViewOptions& view,
                                             const std::vector<std::string>& caption, float dt) {
  Parts& p = *parts_;
  render::take_snapshot(world, {view.density, view.springs}, &p.snapshot);
  p.target->bind();
  const render::Region region{0, 0, width_, height_};
  p.renderer->draw(p.snapshot, view, width_, height_, region);
  ImGui::GetIO().DeltaTime = dt > 0 ? dt : 1.0f / 60;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  render::draw_text_block(caption, region);
  render::draw_legends(*p.renderer, view, region);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  return render::read_pixels(width_, height_);
}

}  // namespace ooze::app
