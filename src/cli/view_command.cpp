// ooze view (and ooze with no arguments): the interactive sandbox.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "app/sandbox.hpp"
#include "cli/commands.hpp"
#include "cli/scene_loading.hpp"
#include "thread_flag.hpp"

namespace ooze::cli {

namespace {

struct ViewOptions {
  std::string scene = "dam_break";
  std::vector<std::string> overrides;
  std::string status_file, screenshot_dir = ".", size = "1280x720";
  int threads = 0;
};

int view(const ViewOptions& o) {
  const char* cmd = "ooze view";
  app::SandboxOptions options;
  if (!parse_size(o.size, cmd, &options.width, &options.height)) return kExitBadInput;
  if (!thread_flag_ok(cmd, o.threads)) return kExitBadInput;
  std::optional<LoadedWorld> loaded = load_world_reporting(o.scene, o.overrides, o.threads);
  if (!loaded) return kExitBadInput;
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland)) {
    std::cerr << cmd << ": no display (DISPLAY is not set). Run it on a desktop, under "
              << "xvfb-run, or use 'ooze run' / 'ooze render' headless.\n";
    return kExitBadInput;
  }
  options.scene = o.scene;
  options.overrides = o.overrides;
  options.status_file = o.status_file;
  options.screenshot_dir = o.screenshot_dir;
  options.threads = o.threads;
  try {
    app::Sandbox sandbox(options, std::move(loaded->scene));
    return sandbox.run();
  } catch (const std::exception& e) {
    std::cerr << cmd << ": " << e.what() << "\n";
    return kExitRunFailed;
  }
}

}  // namespace

Runner add_view_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("view", "Open the interactive sandbox on a scene");
  auto o = std::make_shared<ViewOptions>();
  cmd->add_option("scene", o->scene, "Scene file or built-in scene name (default dam_break)");
  cmd->add_option("--set", o->overrides, "Override a scene value by JSON path: KEY=VALUE");
  cmd->add_option("--status-file", o->status_file,
                  "Append a JSON status line every second and after each input");
  cmd->add_option("--screenshot-dir", o->screenshot_dir,
                  "Where F12 screenshots and F9 recordings go (default .)");
  cmd->add_option("--size", o->size, "Window size WIDTHxHEIGHT (default 1280x720)");
  cmd->add_option("--threads", o->threads, "Worker threads, 0 = all cores");
  return [o] { return view(*o); };
}

}  // namespace ooze::cli
