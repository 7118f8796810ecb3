// The subcommands of the ooze binary. Each registers its options on the CLI11
// app and returns the function that runs it, giving the process exit code.
#pragma once

#include <functional>

namespace CLI {
class App;
}

namespace ooze::cli {

// Exit codes (README): 0 success, 1 failure at run time, 2 bad usage or scene.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

using Runner = std::function<int()>;

Runner add_run_command(CLI::App& app);
Runner add_check_command(CLI::App& app);
Runner add_scenes_command(CLI::App& app);
Runner add_render_command(CLI::App& app);
Runner add_view_command(CLI::App& app);
Runner add_bench_command(CLI::App& app);
Runner add_dataset_command(CLI::App& app);

}  // namespace ooze::cli
