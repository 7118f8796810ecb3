// ooze: the headless command-line tool. See README.md for each subcommand.
#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "cli/commands.hpp"
#include "ooze/memory_budget.hpp"

namespace {

// "4G", "500M", "64K" or a plain number of bytes ("1e9"); 0 when it is none.
double parse_byte_size(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return 0;
  }
  const std::string unit = text.substr(used);
  const double scale = unit.empty()  ? 1
                       : unit == "K" ? 1e3
                       : unit == "M" ? 1e6
                       : unit == "G" ? 1e9
                                     : 0;
  const double bytes = value * scale;
  return std::isfinite(bytes) ? bytes : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ooze: a 2D particle-based viscoelastic fluid simulator (Clavet et al. 2005)"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "ooze 0.1.0");
  // Given before or after the command; every scene and world is held to it.
  app.fallthrough();
  std::string max_memory;
  app.add_option("--max-memory", max_memory,
                 "Refuse a world that needs more memory than this, in bytes or with K, M or G "
                 "(default 75% of physical memory)");
  std::map<CLI::App*, ooze::cli::Runner> runners;
  auto add = [&](ooze::cli::Runner (*make)(CLI::App&), const char* name) {
    (void)name;
    ooze::cli::Runner runner = make(app);
    runners[app.get_subcommands({}).back()] = runner;
  };
  add(ooze::cli::add_run_command, "run");
  add(ooze::cli::add_check_command, "check");
  add(ooze::cli::add_scenes_command, "scenes");
  add(ooze::cli::add_render_command, "render");
  add(ooze::cli::add_view_command, "view");
  add(ooze::cli::add_bench_command, "bench");
  add(ooze::cli::add_dataset_command, "dataset");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return ooze::cli::kExitBadInput;
  }
  if (!max_memory.empty()) {
    const double bytes = parse_byte_size(max_memory);
    if (!(bytes > 0)) {
      std::cerr << "ooze: --max-memory must be a size such as 4G, 500M or 1e9, got \"" << max_memory
                << "\"\n";
      return ooze::cli::kExitBadInput;
    }
    ooze::set_memory_limit(bytes);
  }
  for (auto& [sub, runner] : runners)
    if (sub->parsed()) return runner();
  // No subcommand: the sandbox on the default scene.
  for (auto& [sub, runner] : runners)
    if (sub->get_name() == "view") return runner();
  return ooze::cli::kExitOk;
}
