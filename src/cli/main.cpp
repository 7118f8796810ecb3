// ooze: the headless command-line tool. See README.md for each subcommand.
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Ooze: a 2D particle-based viscoelastic fluid simulator (Clavet et al. 2005)"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "ooze 0.1.0");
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
  for (auto& [sub, runner] : runners)
    if (sub->parsed()) return runner();
  // No subcommand: the sandbox on the default scene.
  for (auto& [sub, runner] : runners)
    if (sub->get_name() == "view") return runner();
  return ooze::cli::kExitOk;
}
