// Loading a scene for a subcommand: every problem printed as file:line:col,
// and nothing returned when the scene is bad (the caller exits with 2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ooze/scene.hpp"
#include "ooze/world.hpp"

namespace ooze::cli {

struct LoadedWorld {
  Scene scene;
  World world;
};

// The scene (a file or a built-in name) with its overrides, and its World with
// the given thread count (0 = all cores).
std::optional<LoadedWorld> load_world_reporting(const std::string& scene,
                                                const std::vector<std::string>& overrides,
                                                int threads);

// "WxH" with both in [16, 8192]; false (and a message naming the flag) otherwise.
bool parse_size(const std::string& text, const char* command, int* width, int* height);

}  // namespace ooze::cli
