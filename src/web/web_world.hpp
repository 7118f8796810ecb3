// The browser page's World (and the Node tests'): a scene loaded from the
// built-in list or from JSON text, stepped in real time, with the sandbox's
// tools (src/app/tools.hpp). bindings.cpp hands it to JavaScript.
#pragma once

#include <memory>
#include <string>

#include "ooze/scene.hpp"
#include "ooze/world.hpp"

namespace ooze::web {

class WebWorld {
 public:
  // Each returns "" when the scene is loaded, else the scene's messages, one
  // per line as `ooze check` prints them; the world is then left as it was.
  // overrides: KEY=VALUE lines, as `ooze run --set` takes them.
  std::string load_builtin(const std::string& name, const std::string& overrides);
  std::string load_text(const std::string& json, const std::string& origin,
                        const std::string& overrides);
  bool loaded() const { return world_ != nullptr; }
  const std::string& scene_name() const { return scene_.name; }
  void reset();  // back to the scene as loaded

  void step(int steps);  // steps of settings().time_step each
  // Steps until simulated time catches up with wall_seconds more of the wall
  // clock, but for at most budget_ms of work; returns the steps taken. Time
  // that could not be caught up is dropped, so a slow page falls behind real
  // time instead of freezing.
  int advance(double wall_seconds, double budget_ms);
  double time() const { return world_->time(); }
  double time_step() const { return world_->settings().time_step; }
  int particle_count() const { return static_cast<int>(world_->particle_count()); }
  int body_count() const { return static_cast<int>(world_->bodies().size()); }
  int last_substeps() const { return world_->last_substeps(); }
  std::string state_hash() const;  // hexadecimal, as `ooze run` prints it
  bool failed() const { return world_->failed(); }
  std::string failure() const;

  // Gravity: the arrow keys and Space (zero gravity, and back).
  void set_gravity(float gx, float gy) { world_->set_gravity({gx, gy}); }
  float gravity_x() const { return world_->settings().gravity.x; }
  float gravity_y() const { return world_->settings().gravity.y; }

  // The tools, at a point in world coordinates (m).
  int emit(int material, float x, float y, float radius, float vx, float vy);
  // A drag from (from_x, from_y) to (x, y) over `seconds` emits at (x, y) with
  // the drag's velocity, as the desktop's does (app::drag_velocity).
  int emit_dragged(int material, float from_x, float from_y, float x, float y, double seconds,
                   float radius);
  int erase(float x, float y, float radius);
  void push(float x, float y, float brush_radius);
  bool grab(float x, float y);  // true when a body was grabbed
  void drag_grab(float x, float y);
  void release();  // ends a push or a grab
  std::string drop_body(bool circle, float x, float y, float size, float density);

  // Materials: names, colours and the parameter table (JSON for the panel).
  int material_count() const { return static_cast<int>(world_->materials().size()); }
  std::string material_name(int index) const;
  int first_used_material() const;
  std::string material_parameters_json(int index) const;
  std::string set_material_parameter(int index, const std::string& key, float value);

  World& world() { return *world_; }
  const World& world() const { return *world_; }

 private:
  std::string load(Scene scene);

  Scene scene_;
  std::unique_ptr<World> world_;
  double behind_seconds_ = 0;  // simulated time owed to the wall clock
};

}  // namespace ooze::web
