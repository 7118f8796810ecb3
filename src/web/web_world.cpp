#include "web/web_world.hpp"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/tools.hpp"
#include "ooze/material_parameters.hpp"

namespace ooze::web {

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

std::string messages_of(const SceneLoadError& e) {
  std::string text;
  for (const SceneIssue& issue : e.issues())
    text += issue.format() + "\n";
  return text;
}

double now_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string WebWorld::load_builtin(const std::string& name, const std::string& overrides) {
  if (!find_builtin_scene(name)) return "no built-in scene named \"" + name + "\"\n";
  try {
    return load(load_scene(name, lines_of(overrides)));
  } catch (const SceneLoadError& e) {
    return messages_of(e);
  }
}

std::string WebWorld::load_text(const std::string& json, const std::string& origin,
                                const std::string& overrides) {
  try {
    return load(parse_scene(json, origin, lines_of(overrides)));
  } catch (const SceneLoadError& e) {
    return messages_of(e);
  }
}

// The World is built before anything is replaced: a scene the World refuses
// (bodies that overlap, a particle count over the memory budget) leaves the
// page's world as it was.
std::string WebWorld::load(Scene scene) {
  scene.config.threads = 1;  // a single-threaded build; results do not depend on it
  try {
    auto world = std::make_unique<World>(scene.config);
    world_ = std::move(world);
    scene_ = std::move(scene);
    behind_seconds_ = 0;
    return "";
  } catch (const std::exception& e) {
    return scene.name + ": " + e.what() + "\n";
  }
}

void WebWorld::reset() {
  world_ = std::make_unique<World>(scene_.config);
  behind_seconds_ = 0;
}

void WebWorld::step(int steps) {
  for (int k = 0; k < steps && !world_->failed(); ++k)
    world_->step();
}

int WebWorld::advance(double wall_seconds, double budget_ms) {
  const double dt = world_->settings().time_step;
  behind_seconds_ += wall_seconds;
  const double start = now_ms();
  int steps = 0;
  while (behind_seconds_ >= dt && !world_->failed()) {
    world_->step();
    behind_seconds_ -= dt;
    ++steps;
    if (now_ms() - start > budget_ms) break;
  }
  if (behind_seconds_ > dt) behind_seconds_ = 0;  // fell behind: drop the debt
  return steps;
}

std::string WebWorld::state_hash() const {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, world_->state_hash());
  return text;
}

std::string WebWorld::failure() const {
  if (!world_->failed()) return "";
  const Failure& f = world_->failure();
  return "step " + std::to_string(f.step) + ": " + f.reason;
}

int WebWorld::emit(int material, float x, float y, float radius, float vx, float vy) {
  if (material < 0 || material >= material_count()) return 0;
  return static_cast<int>(app::emit_disc(*world_, {x, y}, radius, {vx, vy}, material));
}

int WebWorld::emit_dragged(int material, float from_x, float from_y, float x, float y,
                           double seconds, float radius) {
  const Vec2 v = app::drag_velocity({from_x, from_y}, {x, y}, seconds);
  return emit(material, x, y, radius, v.x, v.y);
}

int WebWorld::erase(float x, float y, float radius) {
  return static_cast<int>(world_->remove_particles_in_circle({x, y}, radius));
}

void WebWorld::push(float x, float y, float brush_radius) {
  world_->set_user_force(app::push_force({x, y}, brush_radius));
}

bool WebWorld::grab(float x, float y) {
  const BodyGrab g = app::grab_at(*world_, {x, y});
  world_->set_body_grab(g);
  return g.active;
}

void WebWorld::drag_grab(float x, float y) {
  BodyGrab g = world_->body_grab();
  g.target = {x, y};
  world_->set_body_grab(g);
}

void WebWorld::release() {
  world_->set_body_grab({});
  world_->set_user_force({});
}

std::string WebWorld::drop_body(bool circle, float x, float y, float size, float density) {
  std::string problem;
  const WorldSettings& set = world_->settings();
  const BodyDef b = app::dropped_body(circle, {x, y}, size, density, {set.width, set.height},
                                      world_->bodies().size(), &problem);
  if (!problem.empty()) return "cannot drop the body: " + problem;
  world_->add_body(b);
  return "";
}

std::string WebWorld::material_name(int index) const {
  if (index < 0 || index >= material_count()) return "";
  return world_->materials()[static_cast<size_t>(index)].name;
}

int WebWorld::first_used_material() const {
  return scene_.used_materials.empty() ? 0 : scene_.used_materials.front();
}

// The panel's table for one material: its colour, then each parameter with
// the desktop panel's label, slider bounds and help.
std::string WebWorld::material_parameters_json(int index) const {
  if (index < 0 || index >= material_count()) return "{}";
  const Material& m = world_->materials()[static_cast<size_t>(index)];
  nlohmann::json j;
  j["name"] = m.name;
  j["color"] = {m.color.r, m.color.g, m.color.b};
  j["parameters"] = nlohmann::json::array();
  for (const MaterialParameter& p : material_parameters())
    j["parameters"].push_back({{"key", p.key},
                               {"label", p.label},
                               {"unit", p.unit},
                               {"min", p.slider_min},
                               {"max", p.slider_max},
                               {"logarithmic", p.logarithmic},
                               {"help", p.help},
                               {"value", m.*p.member}});
  return j.dump();
}

std::string WebWorld::set_material_parameter(int index, const std::string& key, float value) {
  if (index < 0 || index >= material_count()) return "no material " + std::to_string(index);
  Material m = world_->materials()[static_cast<size_t>(index)];
  for (const MaterialParameter& p : material_parameters()) {
    if (key != p.key) continue;
    m.*p.member = value;
    if (const std::string problem = material_problem(m); !problem.empty()) return problem;
    world_->set_material(index, m);
    return "";
  }
  return "no material parameter \"" + key + "\"";
}

}  // namespace ooze::web
