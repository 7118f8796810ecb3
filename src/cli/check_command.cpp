// ooze check SCENE: validate a scene and print its problems or a summary.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "ooze/scene.hpp"

namespace ooze::cli {

Runner add_check_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("check", "Validate a scene file (or built-in scene)");
  auto scene = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  cmd->add_option("scene", *scene, "Scene file or built-in scene name")->required();
  cmd->add_option("--set", *overrides, "Override a scene value: KEY=VALUE (JSON path)");
  return [scene, overrides] {
    try {
      const Scene s = load_scene(*scene, *overrides);
      std::string mats;
      for (int m : s.used_materials) {
        if (!mats.empty()) mats += ", ";
        mats += s.config.materials[m].name;
      }
      const WorldSettings& set = s.config.settings;
      std::printf(
          "%s: ok: %zu particles, materials: %s; domain %g x %g m, h %g m, %zu sources, %zu "
          "drains, %zu obstacles, %zu bodies\n",
          scene->c_str(), s.config.particles.size(), mats.empty() ? "none" : mats.c_str(),
          set.width, set.height, set.h, s.config.sources.size(), s.config.drains.size(),
          s.config.obstacles.size(), s.config.bodies.size());
      return kExitOk;
    } catch (const SceneLoadError& e) {
      for (const SceneIssue& issue : e.issues())
        std::cerr << issue.format() << "\n";
      return kExitBadInput;
    }
  };
}

}  // namespace ooze::cli
