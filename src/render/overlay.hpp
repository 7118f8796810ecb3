// Text and legends over the picture, drawn with Dear ImGui's foreground draw
// list (so an ImGui frame must be in progress): the same in the window and in
// `ooze render`.
#pragma once

#include <string>
#include <vector>

#include "render/renderer.hpp"

namespace ooze::render {

// The density colour bar and the velocity arrow scale, for the views that are on,
// stacked upwards from the bottom-left corner of the region.
void draw_legends(const Renderer& renderer, const ViewOptions& view, Region region);

// Lines of text at the top-left of the region, on a translucent box.
void draw_text_block(const std::vector<std::string>& lines, Region region);

}  // namespace ooze::render
