#include "app/sandbox.hpp"

#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <imgui_impl_sdl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <stdexcept>

#include "app/tools.hpp"
#include "render/overlay.hpp"

namespace ooze::app {

void draw_panel(Sandbox& sandbox);  // panel.cpp

namespace {

constexpr float kGravity = kToolGravity;
constexpr int kPanelWidth = 360;

double now_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string format_vec(Vec2 v) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", v.x, v.y);
  return text;
}

}  // namespace

const char* tool_name(Tool tool) {
  switch (tool) {
    case Tool::kEmit:
      return "emit";
    case Tool::kErase:
      return "erase";
    case Tool::kPush:
      return "push";
    case Tool::kGrab:
      return "grab";
    case Tool::kBox:
      return "box";
    case Tool::kCircle:
      return "circle";
  }
  return "?";
}

void History::add(const SimStatus& s) {
  auto push = [](std::deque<float>& d, double v) {
    d.push_back(static_cast<float>(v));
    if (d.size() > kLength) d.pop_front();
  };
  push(particles, static_cast<double>(s.particles));
  push(kinetic_energy, s.kinetic_energy);
  push(density_error, 100.0 * s.density_error);
  push(step_ms, s.step_ms);
}

Sandbox::Sandbox(const SandboxOptions& options, Scene scene)
    : options_(options), scene_(std::move(scene)), status_file_(options.status_file) {
  if (SDL_Init(SDL_INIT_VIDEO) != 0)
    throw std::runtime_error(std::string("cannot start SDL video: ") + SDL_GetError());
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  window_ = SDL_CreateWindow(("Ooze - " + scene_.name).c_str(), SDL_WINDOWPOS_CENTERED,
                             SDL_WINDOWPOS_CENTERED, options.width, options.height,
                             SDL_WINDOW_OPENGL | SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
  if (!window_) throw std::runtime_error(std::string("cannot open a window: ") + SDL_GetError());
  gl_ = SDL_GL_CreateContext(window_);
  if (!gl_)
    throw std::runtime_error(std::string("cannot create an OpenGL 3.3 core context: ") +
                             SDL_GetError());
  SDL_GL_MakeCurrent(window_, gl_);
  SDL_GL_SetSwapInterval(1);  // the display's rate
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplSDL2_InitForOpenGL(window_, gl_);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  renderer_ = std::make_unique<render::Renderer>();
  load_scene_now(scene_);
  start_seconds_ = now_seconds();
}

Sandbox::~Sandbox() {
  sim_.reset();
  recording_.reset();
  renderer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
  if (gl_) SDL_GL_DeleteContext(gl_);
  if (window_) SDL_DestroyWindow(window_);
  SDL_Quit();
}

void Sandbox::sync_from_world_config() {
  panel_.materials = scene_.config.materials;
  material_names_.clear();
  for (const Material& m : panel_.materials)
    material_names_.push_back(m.name);
  panel_.material = scene_.used_materials.empty() ? 0 : scene_.used_materials.front();
  gravity_before_off_ = scene_.config.settings.gravity;
  if (std::hypot(gravity_before_off_.x, gravity_before_off_.y) == 0)
    gravity_before_off_ = {0, -kGravity};
}

void Sandbox::load_scene_now(Scene scene) {
  scene_ = std::move(scene);
  sim_.reset();  // joins the old simulation thread
  scene_.config.threads = options_.threads;
  sim_ = std::make_unique<SimRunner>(World(scene_.config));
  pending_status_after_ = 0;  // a new runner counts its commands from zero
  sim_->set_paused(paused_);
  sync_from_world_config();
  snapshot_ = render::Snapshot{};
  SDL_SetWindowTitle(window_, ("Ooze - " + scene_.name).c_str());
}

void Sandbox::reset() {
  const WorldConfig config = scene_.config;
  action("reset", sim_->post([config](World& w) { w = World(config); }));
  panel_.materials = config.materials;
}

void Sandbox::set_gravity(Vec2 g) {
  sim_->post([g](World& w) { w.set_gravity(g); });
}

void Sandbox::spawn_body(bool circle, Vec2 at) {
  // The panel's values are checked as a scene's are: a refused one is a
  // message, never an exception on the simulation thread.
  std::string problem;
  const BodyDef b = dropped_body(circle, at, panel_.body_size, panel_.body_density,
                                 {snapshot_.width, snapshot_.height}, status_.bodies, &problem);
  if (!problem.empty()) {
    panel_.message = "cannot drop the body: " + problem;
    action(circle ? "circle refused" : "box refused");
    return;
  }
  action(circle ? "body circle" : "body box", sim_->post([b](World& w) { w.add_body(b); }));
}

void Sandbox::save_scene_file(const std::string& path) {
  auto result = std::make_shared<std::promise<std::string>>();
  save_result_ = result->get_future();
  const std::string name = scene_.name;
  // The world lives on the simulation thread: the scene is written there.
  const uint64_t seq = sim_->post([path, name, result](World& w) {
    try {
      const std::string text = save_scene(w, name);
      std::ofstream out(path);
      out << text;
      result->set_value(out ? "saved " + path : "cannot write " + path);
    } catch (const std::exception& e) {
      result->set_value("cannot save: " + std::string(e.what()));
    }
  });
  panel_.message = "saving " + path;
  action("save " + path, seq);
}

void Sandbox::load_scene_file(const std::string& path) {
  try {
    load_scene_now(load_scene(path));
    panel_.message = "loaded " + path;
    action("load " + path);
  } catch (const SceneLoadError& e) {
    std::string text;
    for (const SceneIssue& issue : e.issues())
      text += issue.format() + "\n";
    panel_.message = text;
  } catch (const std::exception& e) {
    panel_.message = path + ": " + e.what();
  }
}

void Sandbox::toggle_pause() {
  paused_ = !paused_;
  sim_->set_paused(paused_);
  // The status line waits until the simulation thread is between steps: after
  // it, the picture no longer changes (a step may have been under way).
  action(paused_ ? "pause" : "resume", sim_->post([](World&) {}));
}

void Sandbox::action(const std::string& text, uint64_t after_command) {
  last_action_ = text;
  pending_status_ = true;
  pending_status_after_ = std::max(pending_status_after_, after_command);
}

render::Region Sandbox::picture_region() const {
  int w = 0, h = 0;
  SDL_GL_GetDrawableSize(window_, &w, &h);
  const int panel = panel_visible_ ? std::min(kPanelWidth, w / 2) : 0;
  return {0, 0, std::max(1, w - panel), h};
}

Vec2 Sandbox::mouse_world() const {
  int w = 0, h = 0, dw = 0, dh = 0;
  SDL_GetWindowSize(window_, &w, &h);
  SDL_GL_GetDrawableSize(window_, &dw, &dh);
  const float sx = w > 0 ? static_cast<float>(dw) / w : 1,
              sy = h > 0 ? static_cast<float>(dh) / h : 1;
  return renderer_->to_world(mouse_x_ * sx, mouse_y_ * sy);
}

void Sandbox::change_material(int delta) {
  const int n = static_cast<int>(material_names_.size());
  panel_.material = ((panel_.material + delta) % n + n) % n;
  action("material " + material_names_[panel_.material]);
}

void Sandbox::handle_key(SDL_Keycode key) {
  switch (key) {
    case SDLK_UP:
    case SDLK_DOWN:
    case SDLK_LEFT:
    case SDLK_RIGHT: {
      const Vec2 g = key == SDLK_UP     ? Vec2{0, kGravity}
                     : key == SDLK_DOWN ? Vec2{0, -kGravity}
                     : key == SDLK_LEFT ? Vec2{-kGravity, 0}
                                        : Vec2{kGravity, 0};
      const char* name = key == SDLK_UP     ? "up"
                         : key == SDLK_DOWN ? "down"
                         : key == SDLK_LEFT ? "left"
                                            : "right";
      action(std::string("gravity ") + name, sim_->post([g](World& w) { w.set_gravity(g); }));
      break;
    }
    case SDLK_SPACE: {
      const Vec2 g = status_.gravity;
      if (g.x != 0 || g.y != 0) {
        gravity_before_off_ = g;
        action("gravity off", sim_->post([](World& w) { w.set_gravity({0, 0}); }));
      } else {
        const Vec2 back = gravity_before_off_;
        action("gravity on", sim_->post([back](World& w) { w.set_gravity(back); }));
      }
      break;
    }
    case SDLK_KP_PLUS:
    case SDLK_PLUS:
    case SDLK_EQUALS:
      change_material(+1);
      break;
    case SDLK_KP_MINUS:
    case SDLK_MINUS:
      change_material(-1);
      break;
    case SDLK_e: {
      const Vec2 at = mouse_world();
      const float r = panel_.brush_radius;
      erase_key_down_ = true;
      action("erase", sim_->post([at, r](World& w) { w.remove_particles_in_circle(at, r); }));
      break;
    }
    case SDLK_b:
    case SDLK_c:
      spawn_body(key == SDLK_c, mouse_world());
      break;
    case SDLK_p:
      toggle_pause();
      break;
    case SDLK_n:
      if (paused_) {
        sim_->step_once();
        action("step");
      }
      break;
    case SDLK_r:
      reset();
      break;
    case SDLK_F12:
      screenshot_due_ = true;
      break;
    case SDLK_F9:
      recording_toggle_due_ = true;
      break;
    case SDLK_d:
      panel_.view.density = !panel_.view.density;
      action(std::string("view density ") + (panel_.view.density ? "on" : "off"),
             sim_->set_snapshot_options({panel_.view.density, panel_.view.springs}));
      break;
    case SDLK_v:
      panel_.view.velocity = !panel_.view.velocity;
      action(std::string("view velocity ") + (panel_.view.velocity ? "on" : "off"));
      break;
    case SDLK_o:
      panel_.view.particles = !panel_.view.particles;
      action(std::string("view particles ") + (panel_.view.particles ? "on" : "off"));
      break;
    case SDLK_s:
      panel_.view.springs = !panel_.view.springs;
      action(std::string("view springs ") + (panel_.view.springs ? "on" : "off"),
             sim_->set_snapshot_options({panel_.view.density, panel_.view.springs}));
      break;
    case SDLK_g:
      panel_.view.grid = !panel_.view.grid;
      action(std::string("view grid ") + (panel_.view.grid ? "on" : "off"));
      break;
    case SDLK_TAB:
      panel_visible_ = !panel_visible_;
      action(panel_visible_ ? "panel shown" : "panel hidden");
      break;
    case SDLK_ESCAPE:
      quit_ = true;
      break;
    default:
      if (key >= SDLK_1 && key <= SDLK_9) {
        const size_t index = static_cast<size_t>(key - SDLK_1);
        const auto& scenes = builtin_scenes();
        if (index < scenes.size()) {
          load_scene_now(load_scene(scenes[index].name));
          action("scene " + scenes[index].name);
        }
      }
  }
}

void Sandbox::handle_event(const SDL_Event& e) {
  ImGui_ImplSDL2_ProcessEvent(&e);
  const ImGuiIO& io = ImGui::GetIO();
  switch (e.type) {
    case SDL_QUIT:
      quit_ = true;
      break;
    case SDL_KEYDOWN:
      if (!io.WantCaptureKeyboard && !e.key.repeat) handle_key(e.key.keysym.sym);
      break;
    case SDL_KEYUP:
      if (e.key.keysym.sym == SDLK_e) erase_key_down_ = false;
      break;
    case SDL_MOUSEMOTION:
      mouse_x_ = e.motion.x;
      mouse_y_ = e.motion.y;
      break;
    case SDL_MOUSEWHEEL:
      if (!io.WantCaptureMouse) {
        panel_.brush_radius =
            std::clamp(panel_.brush_radius * (e.wheel.y > 0 ? 1.15f : 1 / 1.15f), 0.02f, 0.5f);
        char text[48];
        std::snprintf(text, sizeof text, "brush %.3f m", panel_.brush_radius);
        action(text);
      }
      break;
    case SDL_MOUSEBUTTONDOWN: {
      if (io.WantCaptureMouse) break;
      mouse_x_ = e.button.x;
      mouse_y_ = e.button.y;
      const Vec2 at = mouse_world();
      last_drag_world_ = at;
      if (e.button.button == SDL_BUTTON_LEFT) {
        if (panel_.tool == Tool::kBox || panel_.tool == Tool::kCircle) {
          spawn_body(panel_.tool == Tool::kCircle, at);
        } else if (panel_.tool == Tool::kGrab) {
          right_down_ = true;  // the left button grabs like the right one
        } else {
          left_down_ = true;
          emitted_ = std::make_shared<std::atomic<size_t>>(0);
        }
      } else if (e.button.button == SDL_BUTTON_RIGHT) {
        right_down_ = true;
      }
      if (right_down_) {
        // Grab the body under the cursor (a mouse joint), else push the fluid.
        const int body = [&] {
          for (size_t k = 0; k < snapshot_.bodies.size(); ++k) {
            const auto& pts = snapshot_.bodies[k].points;
            bool inside = pts.size() >= 3;
            for (size_t i = 0; i < pts.size() && inside; ++i)
              inside = cross(pts[(i + 1) % pts.size()] - pts[i], at - pts[i]) >= 0;
            if (inside && snapshot_.bodies[k].dynamic) return static_cast<int>(k);
          }
          return -1;
        }();
        grabbing_ = body >= 0;
        if (grabbing_)
          action("grab", sim_->post([at](World& w) { w.set_body_grab(grab_at(w, at)); }));
      }
      break;
    }
    case SDL_MOUSEBUTTONUP:
      if (e.button.button == SDL_BUTTON_LEFT && left_down_) {
        left_down_ = false;
        // The status line waits for the last emission to have run, and then
        // says how many particles the drag added (write_status).
        if (panel_.tool == Tool::kEmit && emitted_) action("emit", sim_->post([](World&) {}));
      }
      if ((e.button.button == SDL_BUTTON_RIGHT ||
           (e.button.button == SDL_BUTTON_LEFT && panel_.tool == Tool::kGrab)) &&
          right_down_) {
        right_down_ = false;
        const bool was_grabbing = grabbing_;
        grabbing_ = false;
        action(was_grabbing ? "release" : "push end", sim_->post([](World& w) {
          w.set_body_grab({});
          w.set_user_force({});
        }));
      }
      break;
    default:
      break;
  }
}

// Continuous input: emitting, erasing, pushing and dragging a grabbed body.
void Sandbox::frame_input(double dt) {
  const Vec2 at = mouse_world();
  const Vec2 drag = drag_velocity(last_drag_world_, at, dt);
  last_drag_world_ = at;
  const float r = panel_.brush_radius;
  if (left_down_ && panel_.tool == Tool::kEmit) {
    const int material = panel_.material;
    auto counter = emitted_;
    sim_->post([at, r, drag, material, counter](World& w) {
      *counter += emit_disc(w, at, r, drag, material);
    });
  }
  if ((left_down_ && panel_.tool == Tool::kErase) || erase_key_down_)
    sim_->post([at, r](World& w) { w.remove_particles_in_circle(at, r); });
  const bool pushing = (left_down_ && panel_.tool == Tool::kPush) || (right_down_ && !grabbing_);
  if (pushing) sim_->post([at, r](World& w) { w.set_user_force(push_force(at, r)); });
  if (grabbing_)
    sim_->post([at](World& w) {
      BodyGrab g = w.body_grab();
      g.target = at;
      w.set_body_grab(g);
    });
}

void Sandbox::write_status(const char* event) {
  StatusLine line;
  line.event = event;
  line.time = now_seconds() - start_seconds_;
  line.sim_time = status_.sim_time;
  line.fps = fps_;
  line.particles = status_.particles;
  line.bodies = status_.bodies;
  line.gravity = status_.gravity;
  line.paused = paused_;
  line.material = material_names_.empty() ? "" : material_names_[panel_.material];
  line.tool = tool_name(panel_.tool);
  line.last_action = last_action_;
  if (last_action_ == "emit" && emitted_)
    line.last_action = "emit " + std::to_string(emitted_->load()) + " particles";
  line.scene = scene_.name;
  line.screenshot = last_screenshot_;
  line.panel_message = panel_.message;
  if (panel_.view.surface) line.views.push_back("surface");
  if (panel_.view.particles) line.views.push_back("particles");
  if (panel_.view.density) line.views.push_back("density");
  if (panel_.view.velocity) line.views.push_back("velocity");
  if (panel_.view.springs) line.views.push_back("springs");
  if (panel_.view.grid) line.views.push_back("grid");
  status_file_.write(line);
}

void Sandbox::take_screenshot() {
  int w = 0, h = 0;
  SDL_GL_GetDrawableSize(window_, &w, &h);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  const std::vector<uint8_t> pixels = render::read_pixels(w, h);
  std::filesystem::create_directories(options_.screenshot_dir);
  char name[32];
  std::string path;
  do {
    std::snprintf(name, sizeof name, "ooze_%04d.png", ++screenshots_);
    path = (std::filesystem::path(options_.screenshot_dir) / name).string();
  } while (std::filesystem::exists(path));
  try {
    render::write_png(path, w, h, pixels);
    last_screenshot_ = path;
    action("screenshot " + path);
  } catch (const std::exception& e) {
    action(std::string("screenshot failed: ") + e.what());
  }
}

void Sandbox::toggle_recording() {
  if (recording_) {
    try {
      recording_->finish();
      action("recording saved " + recording_path_);
    } catch (const std::exception& e) {
      action(std::string("recording failed: ") + e.what());
    }
    recording_.reset();
    return;
  }
  SDL_GL_GetDrawableSize(window_, &recording_width_, &recording_height_);
  char name[32];
  do {
    std::snprintf(name, sizeof name, "ooze_%04d.mp4", ++recordings_);
    recording_path_ = (std::filesystem::path(options_.screenshot_dir) / name).string();
  } while (std::filesystem::exists(recording_path_));
  try {
    if (!render::ffmpeg_available()) throw std::runtime_error("the ffmpeg program is missing");
    recording_ = std::make_unique<render::VideoWriter>(recording_path_, recording_width_,
                                                       recording_height_, 60);
    action("recording " + recording_path_);
  } catch (const std::exception& e) {
    action(std::string("recording failed: ") + e.what());
  }
}

void Sandbox::draw_hud() {
  std::vector<std::string> lines;
  char text[200];
  std::snprintf(text, sizeof text, "%.0f fps   step %.1f ms   %zu particles   %zu bodies", fps_,
                status_.step_ms, status_.particles, status_.bodies);
  lines.push_back(text);
  std::snprintf(text, sizeof text, "%d substeps   %d threads   gravity %s   t = %.2f s",
                status_.substeps, status_.threads, format_vec(status_.gravity).c_str(),
                status_.sim_time);
  lines.push_back(text);
  std::snprintf(text, sizeof text, "material %s   tool %s   brush %.2f m",
                material_names_.empty() ? "" : material_names_[panel_.material].c_str(),
                tool_name(panel_.tool), panel_.brush_radius);
  lines.push_back(text);
  if (paused_) lines.push_back("PAUSED (P resumes, N steps)");
  if (!paused_ && status_.realtime_ratio < 0.95 && status_.sim_time > 0.5) {
    std::snprintf(text, sizeof text, "slower than real time: %.2fx", status_.realtime_ratio);
    lines.push_back(text);
  }
  if (status_.failed) lines.push_back("FAILED: " + status_.failure + " (R resets)");
  if (recording_) lines.push_back("REC " + recording_path_);
  const render::Region region = picture_region();
  render::draw_text_block(lines, region);
  render::draw_legends(*renderer_, panel_.view, region);
}

void Sandbox::draw_frame() {
  int w = 0, h = 0;
  SDL_GL_GetDrawableSize(window_, &w, &h);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  renderer_->draw(snapshot_, panel_.view, w, h, picture_region());
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  ImGui::NewFrame();
  if (panel_visible_) draw_panel(*this);
  draw_hud();
  if (left_down_ || right_down_ || erase_key_down_) {
    // The brush, where the mouse acts.
    int ww = 0, wh = 0;
    SDL_GetWindowSize(window_, &ww, &wh);
    const float r = panel_.brush_radius * renderer_->pixels_per_metre() *
                    (ww > 0 ? static_cast<float>(ww) / w : 1);
    ImGui::GetForegroundDrawList()->AddCircle(
        ImVec2(static_cast<float>(mouse_x_), static_cast<float>(mouse_y_)), r,
        IM_COL32(255, 255, 255, 120), 32, 1.5f);
  }
  ImGui::Render();
  glViewport(0, 0, w, h);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

int Sandbox::run() {
  double last = now_seconds(), fps_window_start = last;
  int fps_frames = 0;
  status_ = sim_->status();
  write_status("tick");
  last_tick_ = last;
  while (!quit_) {
    SDL_Event e;
    while (SDL_PollEvent(&e))
      handle_event(e);
    const double now = now_seconds();
    frame_input(now - last);
    last = now;
    sim_->set_snapshot_options({panel_.view.density, panel_.view.springs});
    sim_->take_snapshot(&snapshot_);
    status_ = sim_->status();
    if (save_result_.valid() &&
        save_result_.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
      panel_.message = save_result_.get();
    if (now - fps_window_start >= 0.25) {
      fps_ = fps_frames / (now - fps_window_start);
      fps_window_start = now;
      fps_frames = 0;
      history_.add(status_);
    }
    draw_frame();
    if (screenshot_due_) {
      screenshot_due_ = false;
      take_screenshot();
    }
    if (recording_toggle_due_) {
      recording_toggle_due_ = false;
      toggle_recording();
    }
    if (recording_) {
      int w = 0, h = 0;
      SDL_GL_GetDrawableSize(window_, &w, &h);
      if (w != recording_width_ || h != recording_height_) {
        toggle_recording();  // the window changed size: the video ends there
      } else {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        glReadBuffer(GL_BACK);
        try {
          recording_->add_frame(render::read_pixels(w, h));
        } catch (const std::exception& ex) {
          recording_.reset();
          action(std::string("recording failed: ") + ex.what());
        }
      }
    }
    SDL_GL_SwapWindow(window_);
    ++fps_frames;
    if (pending_status_ && status_.commands_done >= pending_status_after_) {
      pending_status_ = false;
      write_status("input");
    }
    if (now - last_tick_ >= 1.0) {
      last_tick_ = now;
      write_status("tick");
    }
  }
  if (recording_) toggle_recording();
  return 0;
}

}  // namespace ooze::app
