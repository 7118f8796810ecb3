#include "cli/scene_loading.hpp"

#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace ooze::cli {

std::optional<LoadedWorld> load_world_reporting(const std::string& scene,
                                                const std::vector<std::string>& overrides,
                                                int threads) {
  try {
    Scene loaded = load_scene(scene, overrides);
    loaded.config.threads = threads;
    World world(loaded.config);
    return LoadedWorld{std::move(loaded), std::move(world)};
  } catch (const SceneLoadError& e) {
    for (const SceneIssue& issue : e.issues())
      std::cerr << issue.format() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << scene << ": " << e.what() << "\n";
  }
  return std::nullopt;
}

bool parse_size(const std::string& text, const char* command, int* width, int* height) {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &extra) == 2 && w >= 16 && h >= 16 &&
      w <= 8192 && h <= 8192) {
    *width = w;
    *height = h;
    return true;
  }
  std::cerr << command << ": --size must be WIDTHxHEIGHT, each 16 to 8192, got \"" << text
            << "\"\n";
  return false;
}

}  // namespace ooze::cli
