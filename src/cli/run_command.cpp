// ooze run: a headless simulation with reports, statistics, dumps, save and load.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "cli/frame_export.hpp"
#include "cli/run_outputs.hpp"
#include "cli/scene_loading.hpp"
#include "ooze/scene.hpp"
#include "thread_flag.hpp"

namespace ooze::cli {

namespace {

struct RunOptions {
  std::string scene;
  double seconds = 5.0;
  int threads = 0;
  std::vector<std::string> overrides;
  std::string report, stats, dump_dir, save, load;
  double dump_every = 0;
  std::string export_dir, export_format = "vtu", export_plane = "xy";
  double export_fps = 0;  // 0: every step
  bool export_springs = false;
  bool quiet = false;
};

// Checks that an output path can be written before any work is done.
bool writable(const std::string& path, const char* flag) {
  if (path.empty()) return true;
  std::ofstream probe(path, std::ios::app);
  if (probe) return true;
  std::cerr << "ooze run: " << flag << " " << path << ": cannot open for writing\n";
  return false;
}

// The --export flags: each needs --export, and --export and --dump exclude
// each other (--dump DIR --dump-every S is --export DIR --export-format csv
// --export-fps 1/S).
bool export_flags_ok(const RunOptions& o) {
  ExportFormat format;
  ExportPlane plane;
  const bool extras =
      o.export_format != "vtu" || o.export_plane != "xy" || o.export_fps != 0 || o.export_springs;
  if (o.export_dir.empty() && extras) {
    std::cerr << "ooze run: --export-format, --export-fps, --export-plane and --export-springs "
                 "need --export DIR\n";
    return false;
  }
  if (!o.export_dir.empty() && !o.dump_dir.empty()) {
    std::cerr << "ooze run: give --export or --dump, not both (--dump is --export with "
                 "--export-format csv)\n";
    return false;
  }
  if (!parse_export_format(o.export_format, &format)) {
    std::cerr << "ooze run: --export-format must be vtu, ply or csv, got \"" << o.export_format
              << "\"\n";
    return false;
  }
  if (!parse_export_plane(o.export_plane, &plane)) {
    std::cerr << "ooze run: --export-plane must be xy or xz, got \"" << o.export_plane << "\"\n";
    return false;
  }
  if (o.export_fps < 0 || !std::isfinite(o.export_fps)) {
    std::cerr << "ooze run: --export-fps must be > 0, got " << o.export_fps << "\n";
    return false;
  }
  if (o.export_springs && format != ExportFormat::kVtu) {
    std::cerr << "ooze run: --export-springs needs --export-format vtu\n";
    return false;
  }
  return true;
}

ExportOptions export_options(const RunOptions& o, double step_rate) {
  ExportOptions e;
  if (!o.dump_dir.empty()) {
    e.dir = o.dump_dir;
    e.format = ExportFormat::kCsv;
    e.fps = 1.0 / o.dump_every;
    return e;
  }
  e.dir = o.export_dir;
  parse_export_format(o.export_format, &e.format);
  parse_export_plane(o.export_plane, &e.plane);
  e.fps = o.export_fps > 0 ? o.export_fps : step_rate;
  e.springs = o.export_springs;
  return e;
}

int run(const RunOptions& o) {
  if (o.scene.empty() == o.load.empty()) {
    std::cerr << "ooze run: give either a SCENE or --load FILE\n";
    return kExitBadInput;
  }
  if (!o.load.empty() && !o.overrides.empty()) {
    std::cerr << "ooze run: --set applies to scene files; it cannot change a --load state\n";
    return kExitBadInput;
  }
  if (!(o.seconds >= 0) || !std::isfinite(o.seconds)) {
    std::cerr << "ooze run: --seconds must be >= 0, got " << o.seconds << "\n";
    return kExitBadInput;
  }
  if (!o.dump_dir.empty() && !(o.dump_every > 0)) {
    std::cerr << "ooze run: --dump needs --dump-every S with S > 0\n";
    return kExitBadInput;
  }
  if (o.dump_dir.empty() && o.dump_every > 0) {
    std::cerr << "ooze run: --dump-every needs --dump DIR\n";
    return kExitBadInput;
  }
  if (!export_flags_ok(o)) return kExitBadInput;
  if (!thread_flag_ok("ooze run", o.threads)) return kExitBadInput;

  std::optional<World> world;
  std::vector<int> materials;
  std::string name;
  if (!o.load.empty()) {
    try {
      world.emplace(World::load_file(o.load));
    } catch (const StateFileError& e) {
      std::cerr << "ooze run: --load " << e.what() << "\n";
      return kExitBadInput;
    }
    materials = world->materials_in_use();
    name = o.load;
  } else {
    std::optional<LoadedWorld> loaded = load_world_reporting(o.scene, o.overrides, o.threads);
    if (!loaded) return kExitBadInput;
    world.emplace(std::move(loaded->world));
    materials = loaded->scene.used_materials;
    name = loaded->scene.name;
  }
  world->set_threads(o.threads);
  // The state changes once a step: a shorter interval would write the same
  // frame again and again.
  if (!o.dump_dir.empty() && o.dump_every < world->settings().time_step * (1 - 1e-6)) {
    std::cerr << "ooze run: --dump-every must be at least the time step ("
              << world->settings().time_step << " s), got " << o.dump_every << "\n";
    return kExitBadInput;
  }
  const double step_rate = 1.0 / world->settings().time_step;
  if (o.export_fps > step_rate * (1 + 1e-6)) {
    std::cerr << "ooze run: --export-fps must be at most the step rate (" << step_rate
              << " per simulated second), got " << o.export_fps << "\n";
    return kExitBadInput;
  }
  if (!writable(o.report, "--report") || !writable(o.stats, "--stats") ||
      !writable(o.save, "--save"))
    return kExitBadInput;
  std::unique_ptr<FrameExporter> exporter;
  if (!o.dump_dir.empty() || !o.export_dir.empty()) {
    const char* flag = o.dump_dir.empty() ? "--export" : "--dump";
    try {
      exporter = std::make_unique<FrameExporter>(export_options(o, step_rate));
    } catch (const std::exception& e) {
      std::cerr << "ooze run: " << flag << " " << e.what() << "\n";
      return kExitBadInput;
    }
  }

  std::unique_ptr<StatsWriter> stats;
  if (!o.stats.empty()) {
    stats = std::make_unique<StatsWriter>(o.stats, *world, materials);
    stats->write_row(*world);
  }
  auto dump_if_due = [&] {
    if (exporter) exporter->maybe_write(*world);
  };

  if (!o.quiet)
    std::fprintf(stderr, "ooze run: %s: %zu particles, %d threads, %.2f s of simulated time\n",
                 name.c_str(), world->particle_count(), world->threads(), o.seconds);
  Progress progress(o.seconds, o.quiet);
  const double end_time = world->time() + o.seconds;
  const auto start = std::chrono::steady_clock::now();
  try {
    dump_if_due();
    // Steps until the end time is reached (within half a step).
    while (world->time() + 0.5 * world->settings().time_step < end_time) {
      world->step();
      for (const std::string& m : world->take_messages())
        std::cerr << "\nooze run: note: " << m << "\n";
      if (world->failed()) break;
      if (stats) stats->write_row(*world);
      dump_if_due();
      progress.update(*world);
    }
    progress.update(*world, true);
    progress.finish();
    if (exporter) exporter->finish();  // ooze.pvd lists the frames written
  } catch (const std::exception& e) {
    std::cerr << "ooze run: " << e.what() << "\n";
    return kExitRunFailed;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  RunSummary summary;
  summary.wall_seconds = wall;
  summary.threads = world->threads();
  if (exporter) {
    summary.export_frames = exporter->frames();
    summary.export_seconds = exporter->seconds();
  }
  try {
    if (stats) stats->finish();
    if (!o.report.empty()) write_report(o.report, *world, materials, summary);
    if (!o.save.empty() && !world->failed()) world->save_file(o.save);
  } catch (const std::exception& e) {
    std::cerr << "ooze run: " << e.what() << "\n";
    return kExitRunFailed;
  }

  const WorldStats st = compute_stats(*world, materials);
  if (world->failed()) {
    const Failure& f = world->failure();
    std::cerr << "ooze run: FAILED in step " << f.step << " (t = " << world->time()
              << " s): " << f.reason << "; particles:";
    for (uint32_t id : f.particle_ids)
      std::cerr << " " << id;
    std::cerr << (o.report.empty() ? "" : "; report written to " + o.report) << "\n";
    return kExitRunFailed;
  }
  if (!o.quiet) {
    std::printf("steps %lld, simulated %.3f s in %.2f s wall (%.2fx real time), %d threads\n",
                static_cast<long long>(world->step_count()), world->time(), wall,
                wall > 0 ? o.seconds / wall : 0.0, world->threads());
    std::printf("particles %zu, springs %zu, substeps %d, max speed %.3f m/s\n", st.particles,
                world->spring_count(), world->last_substeps(), st.max_speed);
    std::printf("density error mean %.4f max %.4f, nan %zu, outside %zu\n", st.density_error_mean,
                st.density_error_max, st.nan_count, st.outside_count);
    if (exporter)
      std::printf("exported %d frames in %.2f s of the wall time\n", exporter->frames(),
                  exporter->seconds());
    std::printf("state hash %s\n", hex_hash(world->state_hash()).c_str());
  }
  return kExitOk;
}

}  // namespace

Runner add_run_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("run", "Run a scene headless and report on it");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("scene", o->scene, "Scene file or built-in scene name (see 'ooze scenes')");
  cmd->add_option("--seconds", o->seconds, "Simulated seconds to run (default 5)");
  cmd->add_option("--threads", o->threads, "Worker threads, 0 = all cores (results do not change)");
  cmd->add_option("--set", o->overrides, "Override a scene value by JSON path: KEY=VALUE");
  cmd->add_option("--report", o->report, "Write a JSON report to FILE at the end");
  cmd->add_option("--stats", o->stats, "Write per-frame CSV statistics to FILE");
  cmd->add_option("--export", o->export_dir,
                  "Write frames into DIR for ParaView, Blender or Houdini (see --export-format)");
  cmd->add_option("--export-format", o->export_format,
                  "vtu (with DIR/ooze.pvd), ply or csv (default vtu)");
  cmd->add_option("--export-fps", o->export_fps,
                  "Frames per simulated second (default: every step)");
  cmd->add_option("--export-plane", o->export_plane,
                  "xy, or xz to put the simulation's y on z (Blender is Z-up); default xy");
  cmd->add_flag("--export-springs", o->export_springs, "vtu: also DIR/springs_NNNNNN.vtu");
  cmd->add_option("--dump", o->dump_dir,
                  "Write particle CSV snapshots into DIR (= --export DIR --export-format csv)");
  cmd->add_option("--dump-every", o->dump_every,
                  "Simulated seconds between snapshots (= --export-fps 1/S)");
  cmd->add_option("--save", o->save, "Save the whole state to FILE at the end");
  cmd->add_option("--load", o->load, "Continue from a state saved with --save");
  cmd->add_flag("--quiet", o->quiet, "No progress and no summary");
  return [o] { return run(*o); };
}

}  // namespace ooze::cli
