// The JavaScript names of WebWorld and WebView (embind). The page (web/) and
// the Node tests (tests/web) call these; every call is checked there.
#include <emscripten/bind.h>

#include <sstream>

#include "ooze/scene.hpp"
#include "render/colormap.hpp"
#include "render/renderer.hpp"
#include "web/web_view.hpp"
#include "web/web_world.hpp"

namespace {

// One name a line.
std::string builtin_scene_names() {
  std::ostringstream names;
  for (const ooze::BuiltinScene& scene : ooze::builtin_scenes())
    names << scene.name << "\n";
  return names.str();
}

// The density view's colour scale as a CSS gradient, low to high, and its ends
// (rho / rho0): the page's legend shows what the renderer draws.
std::string density_legend_css() {
  std::string css = "linear-gradient(to right";
  for (int k = 0; k <= 8; ++k) {
    const ooze::render::Rgb c = ooze::render::viridis(k / 8.0f);
    css += ", rgb(" + std::to_string(static_cast<int>(c.r * 255)) + "," +
           std::to_string(static_cast<int>(c.g * 255)) + "," +
           std::to_string(static_cast<int>(c.b * 255)) + ")";
  }
  return css + ")";
}
float density_legend_low() {
  return ooze::render::ViewOptions{}.density_low;
}
float density_legend_high() {
  return ooze::render::ViewOptions{}.density_high;
}

}  // namespace

EMSCRIPTEN_BINDINGS(ooze) {
  using ooze::web::WebView;
  using ooze::web::WebWorld;
  emscripten::function("builtinSceneNames", &builtin_scene_names);
  emscripten::function("densityLegendCss", &density_legend_css);
  emscripten::function("densityLegendLow", &density_legend_low);
  emscripten::function("densityLegendHigh", &density_legend_high);
  emscripten::class_<WebWorld>("World")
      .constructor<>()
      .function("loadBuiltin", &WebWorld::load_builtin)
      .function("loadText", &WebWorld::load_text)
      .function("loaded", &WebWorld::loaded)
      .function("sceneName", &WebWorld::scene_name)
      .function("reset", &WebWorld::reset)
      .function("step", &WebWorld::step)
      .function("advance", &WebWorld::advance)
      .function("time", &WebWorld::time)
      .function("timeStep", &WebWorld::time_step)
      .function("particleCount", &WebWorld::particle_count)
      .function("bodyCount", &WebWorld::body_count)
      .function("lastSubsteps", &WebWorld::last_substeps)
      .function("stateHash", &WebWorld::state_hash)
      .function("failed", &WebWorld::failed)
      .function("failure", &WebWorld::failure)
      .function("setGravity", &WebWorld::set_gravity)
      .function("gravityX", &WebWorld::gravity_x)
      .function("gravityY", &WebWorld::gravity_y)
      .function("emit", &WebWorld::emit)
      .function("emitDragged", &WebWorld::emit_dragged)
      .function("erase", &WebWorld::erase)
      .function("push", &WebWorld::push)
      .function("grab", &WebWorld::grab)
      .function("dragGrab", &WebWorld::drag_grab)
      .function("release", &WebWorld::release)
      .function("dropBody", &WebWorld::drop_body)
      .function("materialCount", &WebWorld::material_count)
      .function("materialName", &WebWorld::material_name)
      .function("firstUsedMaterial", &WebWorld::first_used_material)
      .function("materialParametersJson", &WebWorld::material_parameters_json)
      .function("setMaterialParameter", &WebWorld::set_material_parameter);
  emscripten::class_<WebView>("View")
      .constructor<>()
      .function("open", &WebView::open)
      .function("draw", &WebView::draw)
      .function("worldX", &WebView::world_x)
      .function("worldY", &WebView::world_y)
      .function("pixelsPerMetre", &WebView::pixels_per_metre)
      .function("arrowReferenceSpeed", &WebView::arrow_reference_speed);
}
