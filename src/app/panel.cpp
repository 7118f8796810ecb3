// The sandbox's Dear ImGui panel: scene picker, tools, live materials editor,
// solver settings, gravity, body spawner, plots over time, save and load, and
// the list of every binding.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <thread>

#include "app/sandbox.hpp"

namespace ooze::app {

namespace {

struct MaterialField {
  const char* label;
  float Material::*member;
  float min, max;
  const char* format;
  const char* help;
  bool logarithmic;
};

// Every material parameter, with its unit and meaning (docs/SCENES.md).
const MaterialField kMaterialFields[] = {
    {"density", &Material::density, 100, 20000, "%.0f kg/m^3",
     "Mass density: a particle's mass is density x spacing^2. Denser fluids sink.", true},
    {"stiffness", &Material::stiffness, 1, 2000, "%.0f m^2/s^2",
     "Pressure stiffness of double density relaxation (Alg. 2); wave speed ~ sqrt(stiffness).",
     true},
    {"near stiffness", &Material::near_stiffness, 0, 1000, "%.1f m^2/s^2",
     "Near-pressure stiffness: keeps particles apart and gives surface tension.", false},
    {"surface tension", &Material::surface_tension, 0, 1, "%.3f",
     "Scales the attraction of the relaxation (1 = the paper's full cohesion).", false},
    {"viscosity (linear)", &Material::viscosity_linear, 0, 5, "%.4f m^2/s",
     "Linear viscosity sigma h^2 (Alg. 5): a kinematic viscosity.", true},
    {"viscosity (quadratic)", &Material::viscosity_quadratic, 0, 5, "%.3f",
     "Quadratic viscosity beta h (Alg. 5): damps fast approach.", false},
    {"spring stiffness", &Material::spring_stiffness, 0, 500, "%.2f m^2/s^2",
     "Elastic or plastic springs (Alg. 3, 4): wave speed ~ sqrt(spring stiffness).", true},
    {"yield (stretch)", &Material::yield_stretch, 0, 1, "%.3f",
     "Plastic springs: stretch tolerated before the rest length flows (gamma).", false},
    {"yield (compress)", &Material::yield_compress, 0, 1, "%.3f",
     "Plastic springs: compression tolerated before the rest length flows.", false},
    {"plasticity (stretch)", &Material::plasticity_stretch, 0, 100, "%.2f 1/s",
     "Plastic springs: rate alpha at which the rest length flows when stretched.", false},
    {"plasticity (compress)", &Material::plasticity_compress, 0, 100, "%.2f 1/s",
     "Plastic springs: rate at which the rest length flows when compressed.", false},
    {"tear ratio", &Material::tear_ratio, 0, 10, "%.2f",
     "Elastic springs break beyond this times their rest length; 0 = never.", false},
    {"friction", &Material::friction, 0, 1, "%.2f",
     "Wet friction mu against walls, obstacles and bodies, per 1/30 s of contact.", false},
    {"stickiness", &Material::stickiness, 0, 10000, "%.0f 1/s^2",
     "k_stick: pull towards walls, obstacles and bodies within the stick distance.", false},
    {"stick distance", &Material::stick_distance, 0, 0.2f, "%.3f m",
     "d_stick: the range of stickiness.", false},
};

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
  const ImGuiIO& io = ImGui::GetIO();
  const float width = std::min(360.0f, io.DisplaySize.x * 0.5f);
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - width, 0));
  ImGui::SetNextWindowSize(ImVec2(width, io.DisplaySize.y));
  ImGui::Begin("Ooze", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);

  const auto& scenes = builtin_scenes();
  if (ImGui::BeginCombo("scene", sb.scene_.name.c_str())) {
    for (size_t k = 0; k < scenes.size(); ++k) {
      char label[96];
      std::snprintf(label, sizeof label, "%s%s",
                    k < 9 ? std::to_string(k + 1).append("  ").c_str() : "   ",
                    scenes[k].name.c_str());
      if (ImGui::Selectable(label, scenes[k].name == sb.scene_.name)) {
        sb.load_scene_now(load_scene(scenes[k].name));
        sb.action("scene " + scenes[k].name);
      }
      tooltip(scenes[k].description.c_str());
    }
    ImGui::EndCombo();
  }
  if (ImGui::Button("Reset (R)")) sb.reset();
  ImGui::SameLine();
  if (ImGui::Button(sb.paused_ ? "Resume (P)" : "Pause (P)")) {
    sb.toggle_pause();
  }
  ImGui::SameLine();
  if (ImGui::Button("Step (N)") && sb.paused_) {
    sb.sim_->step_once();
    sb.action("step");
  }

  if (ImGui::CollapsingHeader("Tools", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Tool tools[] = {Tool::kEmit, Tool::kErase, Tool::kPush,
                          Tool::kGrab, Tool::kBox,   Tool::kCircle};
    for (size_t k = 0; k < 6; ++k) {
      if (k % 3) ImGui::SameLine();
      if (ImGui::RadioButton(tool_name(tools[k]), sb.tool_ == tools[k])) {
        sb.tool_ = tools[k];
        sb.action(std::string("tool ") + tool_name(tools[k]));
      }
    }
    ImGui::SliderFloat("brush", &sb.brush_radius_, 0.02f, 0.5f, "%.2f m");
    tooltip("Radius of the emit, erase and push brush (mouse wheel)");
    if (ImGui::BeginCombo("material", sb.material_names_[sb.material_].c_str())) {
      for (size_t m = 0; m < sb.material_names_.size(); ++m)
        if (ImGui::Selectable(sb.material_names_[m].c_str(), static_cast<int>(m) == sb.material_)) {
          sb.material_ = static_cast<int>(m);
          sb.action("material " + sb.material_names_[m]);
        }
      ImGui::EndCombo();
    }
    tooltip("What left drag emits (+ and - cycle)");
  }

  if (ImGui::CollapsingHeader("Views", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Checkbox("surface", &sb.view_.surface);
    ImGui::SameLine();
    ImGui::Checkbox("particles (O)", &sb.view_.particles);
    ImGui::SameLine();
    ImGui::Checkbox("density (D)", &sb.view_.density);
    ImGui::Checkbox("velocity (V)", &sb.view_.velocity);
    ImGui::SameLine();
    ImGui::Checkbox("springs (S)", &sb.view_.springs);
    ImGui::SameLine();
    ImGui::Checkbox("grid (G)", &sb.view_.grid);
    ImGui::SliderFloat("white at", &sb.view_.white_speed, 0.5f, 20.0f, "%.1f m/s");
    tooltip("Speed at which the fluid's colour turns white");
  }

  if (ImGui::CollapsingHeader("Gravity and solver")) {
    Vec2 g = sb.status_.gravity;
    if (ImGui::SliderFloat2("gravity", &g.x, -30.0f, 30.0f, "%.2f m/s^2")) sb.set_gravity(g);
    if (ImGui::Button("off")) sb.set_gravity({0, 0});
    ImGui::SameLine();
    if (ImGui::Button("down")) sb.set_gravity({0, -9.81f});
    static int substeps = 0;  // 0 = adaptive
    if (ImGui::SliderInt("substeps", &substeps, 0, 64, substeps == 0 ? "auto" : "%d")) {
      SubstepPolicy p;
      p.fixed = substeps;
      sb.sim_->post([p](World& w) { w.set_substeps(p); });
    }
    tooltip("Substeps per 1/60 s step; auto adapts them to the fastest particle and wave speed");
    int threads = sb.status_.threads;
    const int most = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (ImGui::SliderInt("threads", &threads, 1, most))
      sb.sim_->post([threads](World& w) { w.set_threads(threads); });
    tooltip("Worker threads of the solver (results are the same for any count)");
  }

  if (ImGui::CollapsingHeader("Materials")) {
    for (size_t m = 0; m < sb.materials_.size(); ++m) {
      Material& mat = sb.materials_[m];
      if (!ImGui::TreeNode(mat.name.c_str())) continue;
      bool changed = ImGui::ColorEdit3("colour", &mat.color.r);
      for (const MaterialField& f : kMaterialFields) {
        changed |= ImGui::SliderFloat(f.label, &(mat.*f.member), f.min, f.max, f.format,
                                      f.logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
        tooltip(f.help);
      }
      int mode = static_cast<int>(mat.springs);
      if (ImGui::Combo("springs", &mode, "none\0elastic\0plastic\0")) {
        mat.springs = static_cast<SpringMode>(mode);
        changed = true;
      }
      tooltip("none: a plain fluid; elastic: springs made at birth; plastic: springs that yield");
      if (changed) {
        const Material copy = mat;
        const int index = static_cast<int>(m);
        sb.sim_->post([index, copy](World& w) { w.set_material(index, copy); });
      }
      ImGui::TreePop();
    }
  }

  if (ImGui::CollapsingHeader("Bodies")) {
    ImGui::SliderFloat("body density", &sb.body_density_, 50, 5000, "%.0f kg/m^3",
                       ImGuiSliderFlags_Logarithmic);
    tooltip("Density of the boxes and circles B, C and the spawn buttons drop (water is 1000)");
    ImGui::SliderFloat("body size", &sb.body_size_, 0.04f, 0.6f, "%.2f m");
    const Vec2 top{0.5f * sb.snapshot_.width, 0.85f * sb.snapshot_.height};
    if (ImGui::Button("drop a box")) sb.spawn_body(false, top);
    ImGui::SameLine();
    if (ImGui::Button("drop a circle")) sb.spawn_body(true, top);
  }

  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) {
    plot("particles", sb.history_.particles, "");
    plot("kinetic energy", sb.history_.kinetic_energy, "J/m");
    plot("density error", sb.history_.density_error, "%");
    plot("step", sb.history_.step_ms, "ms");
  }

  if (ImGui::CollapsingHeader("Save and load")) {
    ImGui::InputText("file", sb.scene_path_, sizeof sb.scene_path_);
    if (ImGui::Button("Save scene")) sb.save_scene_file(sb.scene_path_);
    tooltip("Writes the current state (particles, bodies, materials, gravity) as a scene file");
    ImGui::SameLine();
    if (ImGui::Button("Load scene")) sb.load_scene_file(sb.scene_path_);
    if (!sb.panel_message_.empty()) ImGui::TextWrapped("%s", sb.panel_message_.c_str());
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
