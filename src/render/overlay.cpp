#include "render/overlay.hpp"

#include <imgui.h>

#include <cstdio>

#include "render/colormap.hpp"

namespace ooze::render {

namespace {
ImU32 to_u32(Rgb c, float alpha = 1) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha));
}
}  // namespace

void draw_legends(const Renderer& renderer, const ViewOptions& view, Region region) {
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const ImU32 text = IM_COL32(230, 230, 235, 255), box = IM_COL32(0, 0, 0, 150);
  float y = static_cast<float>(region.y + region.height) - 12;
  const float x = static_cast<float>(region.x) + 12;
  char label[96];
  if (view.density) {
    const float bar_w = 180, bar_h = 12;
    y -= 40;
    draw->AddRectFilled(ImVec2(x - 6, y - 4), ImVec2(x + bar_w + 70, y + 36), box, 4);
    const int steps = 36;
    for (int k = 0; k < steps; ++k) {
      const float t0 = static_cast<float>(k) / steps, t1 = static_cast<float>(k + 1) / steps;
      draw->AddRectFilled(ImVec2(x + t0 * bar_w, y), ImVec2(x + t1 * bar_w + 0.5f, y + bar_h),
                          to_u32(viridis(0.5f * (t0 + t1))));
    }
    std::snprintf(label, sizeof label, "%.2f", view.density_low);
    draw->AddText(ImVec2(x, y + bar_h + 3), text, label);
    std::snprintf(label, sizeof label, "%.2f", view.density_high);
    draw->AddText(ImVec2(x + bar_w - 24, y + bar_h + 3), text, label);
    draw->AddText(ImVec2(x + bar_w + 8, y - 1), text, "rho/rho0");
    y -= 12;
  }
  if (view.velocity) {
    const float length = renderer.arrow_cell_pixels();
    y -= 28;
    std::snprintf(label, sizeof label, "= %g m/s", renderer.arrow_reference_speed());
    draw->AddRectFilled(ImVec2(x - 6, y - 8), ImVec2(x + length + 90, y + 14), box, 4);
    const ImU32 arrow = to_u32(viridis(1.0f));
    draw->AddLine(ImVec2(x, y + 3), ImVec2(x + length, y + 3), arrow, 2);
    draw->AddTriangleFilled(ImVec2(x + length, y + 3), ImVec2(x + length - 7, y - 1),
                            ImVec2(x + length - 7, y + 7), arrow);
    draw->AddText(ImVec2(x + length + 8, y - 4), text, label);
  }
}

void draw_text_block(const std::vector<std::string>& lines, Region region) {
  if (lines.empty()) return;
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const float line_h = ImGui::GetTextLineHeight() + 2;
  float width = 0;
  for (const std::string& l : lines)
    width = std::max(width, ImGui::CalcTextSize(l.c_str()).x);
  const ImVec2 origin(static_cast<float>(region.x) + 10, static_cast<float>(region.y) + 10);
  draw->AddRectFilled(ImVec2(origin.x - 6, origin.y - 4),
                      ImVec2(origin.x + width + 6, origin.y + line_h * lines.size() + 2),
                      IM_COL32(0, 0, 0, 140), 4);
  for (size_t k = 0; k < lines.size(); ++k)
    draw->AddText(ImVec2(origin.x, origin.y + line_h * k), IM_COL32(235, 235, 240, 255),
                  lines[k].c_str());
}

}  // namespace ooze::render
