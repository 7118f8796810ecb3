// The interactive sandbox (`ooze view`): an SDL2 window with an OpenGL 3.3 core
// context, the renderer, a Dear ImGui panel, and the simulation on its own
// thread (sim_runner.hpp). Input follows the seed's scheme (arrows turn
// gravity, Space switches it off, left drag emits, +/- change the material)
// and adds what users of such sandboxes expect; README.md lists every binding.
#pragma once

#include <SDL.h>

#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/sim_runner.hpp"
#include "app/status_file.hpp"
#include "ooze/scene.hpp"
#include "render/image_output.hpp"
#include "render/renderer.hpp"

namespace ooze::app {

struct SandboxOptions {
  std::string scene = "dam_break";
  std::vector<std::string> overrides;
  std::string status_file;
  std::string screenshot_dir = ".";
  int width = 1280, height = 720;
  int threads = 0;
};

enum class Tool { kEmit, kErase, kPush, kGrab, kBox, kCircle };
const char* tool_name(Tool tool);

// Values over time for the panel's plots.
struct History {
  static constexpr size_t kLength = 240;
  std::deque<float> particles, kinetic_energy, density_error, step_ms;
  void add(const SimStatus& s);
};

// What the panel edits and the sandbox reads for input and drawing.
struct PanelState {
  render::ViewOptions view;
  Tool tool = Tool::kEmit;
  int material = 0;
  std::vector<Material> materials;  // the panel's copy for editing
  float brush_radius = 0.06f;
  float body_density = 500.0f, body_size = 0.16f;
  std::string message;  // the last outcome (save, load, a refused value)
  char scene_path[256] = "my_scene.json";
};

class Sandbox {
 public:
  // Throws std::runtime_error when the window or the context cannot be made.
  Sandbox(const SandboxOptions& options, Scene scene);
  ~Sandbox();
  int run();  // until Esc or the window closes; the exit code

  // --- used by the panel (panel.cpp) ---
  PanelState& panel() { return panel_; }
  const SimStatus& status() const { return status_; }
  const render::Snapshot& snapshot() const { return snapshot_; }
  const History& history() const { return history_; }
  const std::vector<std::string>& material_names() const { return material_names_; }
  const std::string& scene_name() const { return scene_.name; }
  bool paused() const { return paused_; }
  // A command for the simulation thread, run between steps in order.
  void post(std::function<void(World&)> command) { sim_->post(std::move(command)); }
  void step_once() { sim_->step_once(); }  // while paused
  void load_scene_now(Scene scene);
  void reset();
  void toggle_pause();
  void set_gravity(Vec2 g);
  void spawn_body(bool circle, Vec2 at);
  void save_scene_file(const std::string& path);
  void load_scene_file(const std::string& path);
  void action(const std::string& text, uint64_t after_command = 0);

 private:
  SandboxOptions options_;
  Scene scene_;  // the scene as loaded, for R
  std::unique_ptr<SimRunner> sim_;
  SimStatus status_;
  render::Snapshot snapshot_;
  PanelState panel_;
  std::vector<std::string> material_names_;
  Vec2 gravity_before_off_{0, -9.81f};
  bool panel_visible_ = true, paused_ = false;
  double fps_ = 0;
  History history_;
  std::future<std::string> save_result_;  // the outcome of the last Save

  void handle_event(const SDL_Event& e);
  void handle_key(SDL_Keycode key);
  void frame_input(double dt);
  void draw_frame();
  void draw_hud();
  void write_status(const char* event);
  void take_screenshot();
  void toggle_recording();
  void change_material(int delta);
  render::Region picture_region() const;
  Vec2 mouse_world() const;
  void sync_from_world_config();

  SDL_Window* window_ = nullptr;
  SDL_GLContext gl_ = nullptr;
  std::unique_ptr<render::Renderer> renderer_;
  StatusFile status_file_;
  std::unique_ptr<render::VideoWriter> recording_;
  int recording_width_ = 0, recording_height_ = 0;
  std::string recording_path_;
  bool quit_ = false, screenshot_due_ = false, recording_toggle_due_ = false;
  int screenshots_ = 0, recordings_ = 0;
  std::string last_action_, last_screenshot_;
  uint64_t pending_status_after_ = 0;
  bool pending_status_ = false;
  // Mouse.
  int mouse_x_ = 0, mouse_y_ = 0;
  bool left_down_ = false, right_down_ = false, erase_key_down_ = false;
  Vec2 last_drag_world_;
  std::shared_ptr<std::atomic<size_t>> emitted_;
  bool grabbing_ = false;
  double start_seconds_ = 0, last_tick_ = 0;
};

}  // namespace ooze::app
