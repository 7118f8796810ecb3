// ooze render: a scene rendered off-screen, with no window and no display, to
// an MP4 (through the ffmpeg program) or to PNG frames.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/offscreen_renderer.hpp"
#include "cli/commands.hpp"
#include "cli/run_outputs.hpp"
#include "cli/scene_loading.hpp"
#include "render/image_output.hpp"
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
  if (!app::view_from_name(o.view, &view)) {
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

  std::string error, note;
  std::unique_ptr<app::OffscreenRenderer> renderer;
  try {
    renderer = app::OffscreenRenderer::create(width, height, &error, &note);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!renderer) {
    std::cerr << cmd << ": " << error << "\n";
    return kExitRunFailed;
  }
  if (!o.quiet && !note.empty()) std::fprintf(stderr, "%s: %s\n", cmd, note.c_str());
  try {
    std::unique_ptr<render::VideoWriter> video;
    if (!o.video.empty())
      video = std::make_unique<render::VideoWriter>(o.video, width, height, o.fps);
    const int frames = static_cast<int>(std::lround(o.seconds * o.fps));
    if (!o.quiet)
      std::fprintf(stderr, "%s: %s: %d frames of %dx%d at %d fps, %zu particles\n", cmd,
                   loaded->scene.name.c_str(), frames, width, height, o.fps,
                   world.particle_count());
    Progress progress(o.seconds, o.quiet);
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
      char caption[128];
      std::snprintf(caption, sizeof caption, "%s  t = %.2f s  %zu particles",
                    loaded->scene.name.c_str(), world.time(), world.particle_count());
      const std::vector<uint8_t> pixels = renderer->draw(world, view, {caption}, 1.0f / o.fps);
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
