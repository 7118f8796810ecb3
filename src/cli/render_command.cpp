// ooze render: a scene rendered off-screen, with no window and no display, to
// an MP4 (through the ffmpeg program) or to PNG frames.
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/xvfb_context.hpp"
#include "cli/commands.hpp"
#include "cli/run_outputs.hpp"
#include "cli/scene_loading.hpp"
#include "render/headless_context.hpp"
#include "render/image_output.hpp"
#include "render/overlay.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"
#include "thread_flag.hpp"

namespace ooze::cli {

namespace {

struct RenderOptions {
  std::string scene;
  double seconds = 0;
  int fps = 60;
  std::string size = "1280x720";
  std::string view = "surface";
  std::string video, frames_dir;
  int threads = 0;
  std::vector<std::string> overrides;
  bool quiet = false;
};

bool parse_view(const std::string& name, render::ViewOptions* view) {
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
};

int render(const RenderOptions& o) {
  const char* cmd = "ooze render";
  int width = 0, height = 0;
  render::ViewOptions view;
  if (!(o.seconds > 0) || !std::isfinite(o.seconds)) {
    std::cerr << cmd << ": --seconds must be > 0, got " << o.seconds << "\n";
    return kExitBadInput;
  }
  if (o.fps < 1 || o.fps > 240) {
    std::cerr << cmd << ": --fps must be 1 to 240, got " << o.fps << "\n";
    return kExitBadInput;
  }
  if (!parse_size(o.size, cmd, &width, &height)) return kExitBadInput;
  if (!parse_view(o.view, &view)) {
    std::cerr << cmd << ": --view must be surface, particles, density or velocity, got \"" << o.view
              << "\"\n";
    return kExitBadInput;
  }
  if (o.video.empty() == o.frames_dir.empty()) {
    std::cerr << cmd << ": give exactly one of --video FILE.mp4 and --frames DIR\n";
    return kExitBadInput;
  }
  if (!o.video.empty() && !render::ffmpeg_available()) {
    std::cerr << cmd << ": --video needs the ffmpeg program (Debian package ffmpeg)\n";
    return kExitBadInput;
  }
  if (!o.frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.frames_dir, ec);
    if (ec) {
      std::cerr << cmd << ": --frames " << o.frames_dir << ": " << ec.message() << "\n";
      return kExitBadInput;
    }
  }
  if (!thread_flag_ok("ooze render", o.threads)) return kExitBadInput;
  std::optional<LoadedWorld> loaded = load_world_reporting(o.scene, o.overrides, o.threads);
  if (!loaded) return kExitBadInput;
  World& world = loaded->world;

  // EGL first (no display at all); where it is missing, an Xvfb of our own.
  // OOZE_RENDER_NO_EGL=1 skips EGL, so that the fallback can be tested.
  std::string error, fallback_error;
  std::unique_ptr<render::HeadlessContext> context;
  std::unique_ptr<app::XvfbContext> xvfb;
  const char* no_egl = std::getenv("OOZE_RENDER_NO_EGL");
  if (!no_egl || std::string(no_egl) != "1")
    context = render::HeadlessContext::create(&error);
  else
    error = "skipped (OOZE_RENDER_NO_EGL=1)";
  if (!context) {
    xvfb = app::XvfbContext::create(&fallback_error);
    if (!xvfb) {
      std::cerr << cmd << ": cannot create an off-screen OpenGL 3.3 context: EGL: " << error
                << "; Xvfb: " << fallback_error << "\n";
      return kExitRunFailed;
    }
    if (!o.quiet)
      std::fprintf(stderr, "%s: EGL: %s; rendering on our own Xvfb %s\n", cmd, error.c_str(),
                   xvfb->display().c_str());
  }
  try {
    render::Renderer renderer;
    render::OffscreenTarget target(width, height);
    OverlayContext overlay(width, height);
    std::unique_ptr<render::VideoWriter> video;
    if (!o.video.empty())
      video = std::make_unique<render::VideoWriter>(o.video, width, height, o.fps);
    const int frames = static_cast<int>(std::lround(o.seconds * o.fps));
    if (!o.quiet)
      std::fprintf(stderr, "%s: %s: %d frames of %dx%d at %d fps, %zu particles\n", cmd,
                   loaded->scene.name.c_str(), frames, width, height, o.fps,
                   world.particle_count());
    Progress progress(o.seconds, o.quiet);
    render::Snapshot snapshot;
    const render::SnapshotOptions what{view.density, view.springs};
    const double start = world.time();
    for (int f = 0; f < frames; ++f) {
      // Frame f shows the state at start + f / fps.
      const double due = start + static_cast<double>(f) / o.fps;
      while (world.time() + 0.5 * world.settings().time_step < due && !world.failed())
        world.step();
      if (world.failed()) {
        std::cerr << "\n"
                  << cmd << ": FAILED in step " << world.failure().step << ": "
                  << world.failure().reason << "\n";
        if (video) video->finish();
        return kExitRunFailed;
      }
      render::take_snapshot(world, what, &snapshot);
      target.bind();
      const render::Region region{0, 0, width, height};
      renderer.draw(snapshot, view, width, height, region);
      ImGui::GetIO().DeltaTime = 1.0f / o.fps;
      ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      char caption[128];
      std::snprintf(caption, sizeof caption, "%s  t = %.2f s  %zu particles",
                    loaded->scene.name.c_str(), world.time(), world.particle_count());
      render::draw_text_block({caption}, region);
      render::draw_legends(renderer, view, region);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      const std::vector<uint8_t> pixels = render::read_pixels(width, height);
      if (video) {
        video->add_frame(pixels);
      } else {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06d.png", f);
        render::write_png((std::filesystem::path(o.frames_dir) / name).string(), width, height,
                          pixels);
      }
      progress.update(world);
    }
    progress.update(world, true);
    progress.finish();
    if (video) video->finish();
    if (!o.quiet)
      std::printf("%d frames written to %s\n", frames,
                  o.video.empty() ? o.frames_dir.c_str() : o.video.c_str());
  } catch (const std::exception& e) {
    std::cerr << cmd << ": " << e.what() << "\n";
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace

Runner add_render_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("render", "Render a scene off-screen to an MP4 or PNG frames");
  auto o = std::make_shared<RenderOptions>();
  cmd->add_option("scene", o->scene, "Scene file or built-in scene name")->required();
  cmd->add_option("--seconds", o->seconds, "Simulated seconds to render")->required();
  cmd->add_option("--fps", o->fps, "Frames per simulated second (default 60)");
  cmd->add_option("--size", o->size, "Picture size WIDTHxHEIGHT (default 1280x720)");
  cmd->add_option("--view", o->view, "surface, particles, density or velocity (default surface)");
  cmd->add_option("--video", o->video, "Write an H.264 MP4 through ffmpeg");
  cmd->add_option("--frames", o->frames_dir, "Write DIR/frame_NNNNNN.png");
  cmd->add_option("--threads", o->threads, "Worker threads, 0 = all cores");
  cmd->add_option("--set", o->overrides, "Override a scene value by JSON path: KEY=VALUE");
  cmd->add_flag("--quiet", o->quiet, "No progress and no summary");
  return [o] { return render(*o); };
}

}  // namespace ooze::cli
