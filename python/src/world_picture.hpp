// World.render: a PNG of the world through the headless renderer of `ooze render`.
#pragma once

#include <string>

#include "ooze/world.hpp"

namespace ooze::python {

// Throws std::invalid_argument for a bad size or view, std::runtime_error
// when there is no OpenGL context or the file cannot be written.
void render_png(const World& world, const std::string& path, int width, int height,
                const std::string& view, const std::string& caption);

}  // namespace ooze::python
