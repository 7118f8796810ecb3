// ooze scenes: the built-in scenes, one line each.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/commands.hpp"
#include "ooze/scene.hpp"

namespace ooze::cli {

Runner add_scenes_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("scenes", "List the built-in scenes");
  (void)cmd;
  return [] {
    size_t width = 0;
    for (const BuiltinScene& s : builtin_scenes())
      width = std::max(width, s.name.size());
    for (const BuiltinScene& s : builtin_scenes())
      std::printf("%-*s  %s\n", static_cast<int>(width), s.name.c_str(), s.description.c_str());
    return kExitOk;
  };
}

}  // namespace ooze::cli
