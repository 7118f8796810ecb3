// The sandbox's Dear ImGui panel: scene picker, tools, live materials editor,
// solver settings, gravity, body spawner, plots over time, save and load, and
// the list of every binding.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <utility>

#include "app/sandbox.hpp"
#include "ooze/material_parameters.hpp"

namespace ooze::app {

namespace {

// The declared units are written as the docs write them (m²/s²); the panel's
// font has ASCII only, so ² and ³ become ^2 and ^3.
std::string ascii_unit(const char* unit) {
  std::string out(unit);
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"²", "^2"}, {"³", "^3"}})
    for (size_t at = out.find(from); at != std::string::npos; at = out.find(from))
      out.replace(at, std::strlen(from), to);
  return out;
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

void plot(const char* label, const std::deque<float>& values, const char* unit) {
  std::vector<float> v(values.begin(), values.end());
  char overlay[64] = "";
  if (!v.empty()) std::snprintf(overlay, sizeof overlay, "%.3g %s", v.back(), unit);
  ImGui::PlotLines(label, v.empty() ? nullptr : v.data(), static_cast<int>(v.size()), 0, overlay,
                   FLT_MAX, FLT_MAX, ImVec2(0, 44));
}

const char* kBindings[][2] = {
    {"Arrow keys", "gravity points that way"},
    {"Space", "gravity off / back on"},
    {"Left drag", "use the tool (emit: particles at the cursor, thrown by the drag)"},
    {"Right drag", "grab a body (mouse joint), or push the fluid"},
    {"+ / - (keypad or = -)", "next / previous material"},
    {"Mouse wheel", "brush size"},
    {"E", "erase particles under the cursor"},
    {"B / C", "drop a box / circle at the cursor"},
    {"P / N", "pause / one step while paused"},
    {"R", "reset the scene"},
    {"1 - 9", "built-in scenes"},
    {"D / V", "density view / velocity arrows"},
    {"O / S / G", "particles / springs / neighbour grid"},
    {"F12 / F9", "PNG screenshot / start-stop MP4 recording"},
    {"Tab", "hide or show this panel"},
    {"Esc", "quit"},
};

}  // namespace

void draw_panel(Sandbox& sb) {
  PanelState& ps = sb.panel();
  const ImGuiIO& io = ImGui::GetIO();
  const float width = std::min(360.0f, io.DisplaySize.x * 0.5f);
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - width, 0));
  ImGui::SetNextWindowSize(ImVec2(width, io.DisplaySize.y));
  ImGui::Begin("Ooze", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);

  const auto& scenes = builtin_scenes();
  if (ImGui::BeginCombo("scene", sb.scene_name().c_str())) {
    for (size_t k = 0; k < scenes.size(); ++k) {
      char label[96];
      std::snprintf(label, sizeof label, "%s%s",
                    k < 9 ? std::to_string(k + 1).append("  ").c_str() : "   ",
                    scenes[k].name.c_str());
      if (ImGui::Selectable(label, scenes[k].name == sb.scene_name())) {
        sb.load_scene_now(load_scene(scenes[k].name));
        sb.action("scene " + scenes[k].name);
      }
      tooltip(scenes[k].description.c_str());
    }
    ImGui::EndCombo();
  }
  if (ImGui::Button("Reset (R)")) sb.reset();
  ImGui::SameLine();
  if (ImGui::Button(sb.paused() ? "Resume (P)" : "Pause (P)")) {
    sb.toggle_pause();
  }
  ImGui::SameLine();
  if (ImGui::Button("Step (N)") && sb.paused()) {
    sb.step_once();
    sb.action("step");
  }

  if (ImGui::CollapsingHeader("Tools", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Tool tools[] = {Tool::kEmit, Tool::kErase, Tool::kPush,
                          Tool::kGrab, Tool::kBox,   Tool::kCircle};
    for (size_t k = 0; k < 6; ++k) {
      if (k % 3) ImGui::SameLine();
      if (ImGui::RadioButton(tool_name(tools[k]), ps.tool == tools[k])) {
        ps.tool = tools[k];
        sb.action(std::string("tool ") + tool_name(tools[k]));
      }
    }
    ImGui::SliderFloat("brush", &ps.brush_radius, 0.02f, 0.5f, "%.2f m");
    tooltip("Radius of the emit, erase and push brush (mouse wheel)");
    if (ImGui::BeginCombo("material", sb.material_names()[ps.material].c_str())) {
      for (size_t m = 0; m < sb.material_names().size(); ++m)
        if (ImGui::Selectable(sb.material_names()[m].c_str(), static_cast<int>(m) == ps.material)) {
          ps.material = static_cast<int>(m);
          sb.action("material " + sb.material_names()[m]);
        }
      ImGui::EndCombo();
    }
    tooltip("What left drag emits (+ and - cycle)");
  }

  if (ImGui::CollapsingHeader("Views", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Checkbox("surface", &ps.view.surface);
    ImGui::SameLine();
    ImGui::Checkbox("particles (O)", &ps.view.particles);
    ImGui::SameLine();
    ImGui::Checkbox("density (D)", &ps.view.density);
    ImGui::Checkbox("velocity (V)", &ps.view.velocity);
    ImGui::SameLine();
    ImGui::Checkbox("springs (S)", &ps.view.springs);
    ImGui::SameLine();
    ImGui::Checkbox("grid (G)", &ps.view.grid);
    ImGui::SliderFloat("white at", &ps.view.white_speed, 0.5f, 20.0f, "%.1f m/s");
    tooltip("Speed at which the fluid's colour turns white");
  }

  if (ImGui::CollapsingHeader("Gravity and solver")) {
    Vec2 g = sb.status().gravity;
    if (ImGui::SliderFloat2("gravity", &g.x, -30.0f, 30.0f, "%.2f m/s^2")) sb.set_gravity(g);
    if (ImGui::Button("off")) sb.set_gravity({0, 0});
    ImGui::SameLine();
    if (ImGui::Button("down")) sb.set_gravity({0, -9.81f});
    static int substeps = 0;  // 0 = adaptive
    if (ImGui::SliderInt("substeps", &substeps, 0, 64, substeps == 0 ? "auto" : "%d")) {
      SubstepPolicy p;
      p.fixed = substeps;
      sb.post([p](World& w) { w.set_substeps(p); });
    }
    tooltip("Substeps per 1/60 s step; auto adapts them to the fastest particle and wave speed");
    int threads = sb.status().threads;
    const int most = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (ImGui::SliderInt("threads", &threads, 1, most))
      sb.post([threads](World& w) { w.set_threads(threads); });
    tooltip("Worker threads of the solver (results are the same for any count)");
  }

  if (ImGui::CollapsingHeader("Materials")) {
    for (size_t m = 0; m < ps.materials.size(); ++m) {
      Material& mat = ps.materials[m];
      if (!ImGui::TreeNode(mat.name.c_str())) continue;
      const Material before = mat;
      bool changed = ImGui::ColorEdit3("colour", &mat.color.r);
      for (const MaterialParameter& p : material_parameters()) {
        char format[48];
        std::snprintf(format, sizeof format, "%s %s", p.number_format, ascii_unit(p.unit).c_str());
        changed |= ImGui::SliderFloat(p.label, &(mat.*p.member), p.slider_min, p.slider_max, format,
                                      p.logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
        tooltip(p.help);
      }
      int mode = static_cast<int>(mat.springs);
      if (ImGui::Combo("springs", &mode, "none\0elastic\0plastic\0")) {
        mat.springs = static_cast<SpringMode>(mode);
        changed = true;
      }
      tooltip("none: a plain fluid; elastic: springs made at birth; plastic: springs that yield");
      // A value typed in (Ctrl+click) is held to the scene's ranges: one
      // out of range is refused with a message, and the last good one kept.
      if (changed) {
        if (const std::string problem = material_problem(mat); !problem.empty()) {
          ps.message = mat.name + ": " + problem;
          mat = before;
          sb.action("material value refused");
        } else {
          const Material copy = mat;
          const int index = static_cast<int>(m);
          sb.post([index, copy](World& w) { w.set_material(index, copy); });
        }
      }
      ImGui::TreePop();
    }
  }

  if (ImGui::CollapsingHeader("Bodies")) {
    ImGui::SliderFloat("body density", &ps.body_density, 50, 5000, "%.0f kg/m^3",
                       ImGuiSliderFlags_Logarithmic);
    tooltip("Density of the boxes and circles B, C and the spawn buttons drop (water is 1000)");
    ImGui::SliderFloat("body size", &ps.body_size, 0.04f, 0.6f, "%.2f m");
    const Vec2 top{0.5f * sb.snapshot().width, 0.85f * sb.snapshot().height};
    if (ImGui::Button("drop a box")) sb.spawn_body(false, top);
    ImGui::SameLine();
    if (ImGui::Button("drop a circle")) sb.spawn_body(true, top);
  }

  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) {
    plot("particles", sb.history().particles, "");
    plot("kinetic energy", sb.history().kinetic_energy, "J/m");
    plot("density error", sb.history().density_error, "%");
    plot("step", sb.history().step_ms, "ms");
  }

  if (ImGui::CollapsingHeader("Save and load")) {
    ImGui::InputText("file", ps.scene_path, sizeof ps.scene_path);
    if (ImGui::Button("Save scene")) sb.save_scene_file(ps.scene_path);
    tooltip("Writes the current state (particles, bodies, materials, gravity) as a scene file");
    ImGui::SameLine();
    if (ImGui::Button("Load scene")) sb.load_scene_file(ps.scene_path);
    if (!ps.message.empty()) ImGui::TextWrapped("%s", ps.message.c_str());
  }

  if (ImGui::CollapsingHeader("Help")) {
    for (const auto& b : kBindings) {
      ImGui::TextUnformatted(b[0]);
      ImGui::SameLine(150);
      ImGui::TextWrapped("%s", b[1]);
    }
  }
  ImGui::End();
}

}  // namespace ooze::app
