// ooze bench: throughput of the solver on the workloads of bench_workloads.hpp.
// Each run (workload, particle count, thread count) happens in a child process
// of its own, so that its peak resident memory is its own.
#include <sys/wait.h>
#include <unistd.h>
#include <cstdint>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/bench_common.hpp"
#include "cli/bench_realtime.hpp"
#include "cli/bench_workloads.hpp"
#include "cli/commands.hpp"
#include "ooze/instruction_set.hpp"
#include "ooze/stats.hpp"
#include "ooze/world.hpp"

namespace ooze::cli {

namespace {

struct BenchOptions {
  std::string workload = "water";
  std::vector<int64_t> particles{10000, 100000};  // signed, so that -5 is read as -5
  std::vector<int> threads;                       // empty: 1 and 2, or 2 for realtime
  std::vector<double> spacings;                   // realtime only; empty: its default list
  double seconds = 2.0;                           // realtime only
  std::vector<std::string> overrides;             // realtime only
  int substeps = 0;
  int repeat = 3;
  int warmup_steps = 10;
  int min_substeps = 60;
  std::string json;
  std::string instruction_set;  // empty: the fastest this CPU runs
};

// Mean number of neighbours within h, by a grid of cells of h.
double mean_neighbours(const World& w) {
  const float h = w.settings().h, h2 = h * h;
  const int nx = std::max(1, static_cast<int>(std::ceil(w.settings().width / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil(w.settings().height / h)));
  const size_t n = w.particle_count();
  std::vector<std::vector<uint32_t>> cells(static_cast<size_t>(nx) * ny);
  auto cell = [&](size_t i, int* cx, int* cy) {
    *cx = std::clamp(static_cast<int>(w.x()[i] / h), 0, nx - 1);
    *cy = std::clamp(static_cast<int>(w.y()[i] / h), 0, ny - 1);
  };
  for (size_t i = 0; i < n; ++i) {
    int cx, cy;
    cell(i, &cx, &cy);
    cells[cy * nx + cx].push_back(static_cast<uint32_t>(i));
  }
  double pairs = 0;
  for (size_t i = 0; i < n; ++i) {
    int cx, cy;
    cell(i, &cx, &cy);
    for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x)
        for (uint32_t j : cells[y * nx + x]) {
          const float dx = w.x()[j] - w.x()[i], dy = w.y()[j] - w.y()[i];
          if (j != i && dx * dx + dy * dy < h2) ++pairs;
        }
  }
  return n ? pairs / n : 0;
}

// One run, in the child process: warm up, then time `repeat` spans of at least
// min_substeps substeps each.
nlohmann::json run_one(const BenchOptions& o, Workload workload, size_t particles, int threads) {
  using Clock = std::chrono::steady_clock;
  World world(make_bench_config(workload, particles, threads, o.substeps));
  for (int k = 0; k < o.warmup_steps && !world.failed(); ++k)
    world.step();
  world.reset_stage_timings();
  std::vector<double> ms_per_substep;
  int64_t substeps_total = 0, steps_total = 0;
  for (int r = 0; r < o.repeat && !world.failed(); ++r) {
    int substeps = 0;
    const auto start = Clock::now();
    while (substeps < o.min_substeps && !world.failed()) {
      world.step();
      substeps += world.last_substeps();
      ++steps_total;
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    ms_per_substep.push_back(ms / std::max(1, substeps));
    substeps_total += substeps;
  }
  const WorldStats st = compute_stats(world);
  nlohmann::json j;
  j["workload"] = workload_name(workload);
  j["particles"] = world.particle_count();
  j["threads"] = world.threads();
  j["substeps"] = steps_total ? static_cast<double>(substeps_total) / steps_total : 0.0;
  j["substep_policy"] = o.substeps > 0 ? std::to_string(o.substeps) + " fixed" : "adaptive";
  const double med = ms_per_substep.empty() ? 0 : median(ms_per_substep);
  j["ms_per_substep"] = {
      {"median", med},
      {"min", ms_per_substep.empty()
                  ? 0
                  : *std::min_element(ms_per_substep.begin(), ms_per_substep.end())},
      {"max", ms_per_substep.empty()
                  ? 0
                  : *std::max_element(ms_per_substep.begin(), ms_per_substep.end())},
      {"samples", ms_per_substep}};
  j["particle_substeps_per_second"] = med > 0 ? world.particle_count() / (med / 1000.0) : 0.0;
  j["neighbors_per_particle"] = mean_neighbours(world);
  j["rest_neighbors"] = world.rest_neighbour_count();
  const double per = 1.0 / std::max<int64_t>(1, world.timed_substeps());
  // The stages that dominate by name, the rest as "other"; then every stage.
  const std::vector<std::string> named = {"grid", "viscosity", "springs", "relaxation", "bodies"};
  double other = 0;
  j["stages"] = nlohmann::json::object();
  for (const StageTiming& stage : world.stage_timings()) {
    const double ms = stage.milliseconds * per;
    j["stages_detail"][stage.name] = ms;
    if (std::find(named.begin(), named.end(), stage.name) != named.end())
      j["stages"][stage.name] = ms;
    else
      other += ms;
  }
  j["stages"]["other"] = other;
  j["peak_rss_bytes"] = peak_rss_bytes();
  j["nan_count"] = st.nan_count;
  j["outside_count"] = st.outside_count;
  j["density_error_mean"] = st.density_error_mean;
  const std::string why = physics_failure(world, st);
  j["failed"] = !why.empty();
  j["failure"] = why;
  return j;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

int realtime_bench(const BenchOptions& o, bool particles_given) {
  if (particles_given) {
    std::cerr << "ooze bench: --particles does not apply to --workload realtime, whose "
                 "particle counts follow --spacings\n";
    return kExitBadInput;
  }
  RealtimeOptions r;
  if (!o.spacings.empty()) r.spacings = o.spacings;
  if (!o.threads.empty()) r.threads = o.threads;
  r.seconds = o.seconds;
  r.repeat = o.repeat;
  r.overrides = o.overrides;
  r.json = o.json;
  return run_realtime_bench(r);
}

int bench(BenchOptions o, bool particles_given) {
  const char* cmd = "ooze bench";
  if (!o.instruction_set.empty() && !use_instruction_set(o.instruction_set)) {
    std::cerr << cmd << ": --instruction-set must be one this CPU runs:";
    for (const std::string& name : runnable_instruction_sets())
      std::cerr << " " << name;
    std::cerr << "; got \"" << o.instruction_set << "\"\n";
    return kExitBadInput;
  }
  if (o.workload == "realtime") return realtime_bench(o, particles_given);
  if (!o.spacings.empty() || !o.overrides.empty()) {
    std::cerr << cmd << ": --spacings and --set apply to --workload realtime only\n";
    return kExitBadInput;
  }
  if (o.threads.empty()) o.threads = {1, 2};
  Workload workload;
  if (!parse_workload(o.workload, &workload)) {
    std::cerr << cmd << ": --workload must be water, slime, bodies or realtime, got \""
              << o.workload << "\"\n";
    return kExitBadInput;
  }
  for (int64_t n : o.particles)
    if (n < 100 || n > 20000000) {
      std::cerr << cmd << ": --particles must each be 100 to 20,000,000, got " << n << "\n";
      return kExitBadInput;
    }
  if (!thread_counts_ok(o.threads)) return kExitBadInput;
  if (o.repeat < 1 || o.substeps < 0 || o.min_substeps < 1 || o.warmup_steps < 0) {
    std::cerr << cmd << ": --repeat and --min-substeps must be >= 1, --substeps and "
              << "--warmup-steps >= 0\n";
    return kExitBadInput;
  }
  if (!o.json.empty()) {
    std::ofstream probe(o.json, std::ios::app);
    if (!probe) {
      std::cerr << cmd << ": --json " << o.json << ": cannot open for writing\n";
      return kExitBadInput;
    }
  }
  std::printf(
      "ooze bench: %s, %s (%u hardware threads, %s pair kernels); substeps %s; %d repeats of "
      ">= %d substeps after %d warm-up steps\n",
      o.workload.c_str(), cpu_model().c_str(), std::thread::hardware_concurrency(),
      instruction_set().c_str(), o.substeps > 0 ? std::to_string(o.substeps).c_str() : "adaptive",
      o.repeat, o.min_substeps, o.warmup_steps);
  std::printf("%10s %7s %9s %10s %10s %8s %9s %9s %10s  %s\n", "particles", "threads", "substeps",
              "ms/substep", "Mpart-sub/s", "neighb.", "dens.err", "RSS MB", "B/particle", "status");
  nlohmann::json runs = nlohmann::json::array();
  bool any_failed = false;
  for (const int64_t count : o.particles)
    for (int t : o.threads) {
      const auto n = static_cast<size_t>(count);
      const nlohmann::json r =
          run_in_child([&] { return run_one(o, workload, n, t); },
                       {{"workload", workload_name(workload)}, {"particles", n}, {"threads", t}});
      runs.push_back(r);
      const bool failed = r.value("failed", true);
      any_failed = any_failed || failed;
      if (r.contains("ms_per_substep")) {
        std::printf("%10zu %7d %9.1f %10.3f %10.2f %8.1f %9.4f %9.1f %10.0f  %s\n",
                    r["particles"].get<size_t>(), r["threads"].get<int>(),
                    r["substeps"].get<double>(), r["ms_per_substep"]["median"].get<double>(),
                    r["particle_substeps_per_second"].get<double>() / 1e6,
                    r["neighbors_per_particle"].get<double>(),
                    r["density_error_mean"].get<double>(),
                    r["peak_rss_bytes"].get<double>() / 1048576.0,
                    r["peak_rss_bytes"].get<double>() / r["particles"].get<double>(),
                    failed ? ("FAILED: " + r["failure"].get<std::string>()).c_str() : "ok");
      } else {
        std::printf("%10zu %7d  FAILED: %s\n", n, t, r["failure"].get<std::string>().c_str());
      }
      std::fflush(stdout);
    }
  if (!runs.empty() && runs[0].contains("rest_neighbors"))
    std::printf("rest neighbours per particle (lattice): %d; stages in the JSON\n",
                runs[0]["rest_neighbors"].get<int>());
  if (!o.json.empty()) {
    nlohmann::json out{{"machine",
                        {{"cpu", cpu_model()},
                         {"hardware_threads", std::thread::hardware_concurrency()},
                         {"instruction_set", instruction_set()}}},
                       {"runs", runs}};
    std::ofstream f(o.json);
    f << out.dump(2) << "\n";
    f.flush();  // a full disk shows only when the buffer is written
    if (!f) {
      std::cerr << cmd << ": --json " << o.json << ": cannot write\n";
      return kExitRunFailed;
    }
  }
  return any_failed ? kExitRunFailed : kExitOk;
}

}  // namespace

Runner add_bench_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("bench", "Measure solver throughput (particle-substeps/s)");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--workload", o->workload,
                  "water, slime, bodies, or realtime: the dam_break tank at --spacings, in "
                  "simulated seconds per wall second (default water)");
  CLI::Option* particles =
      cmd->add_option("--particles", o->particles, "Particle counts, comma-separated")
          ->delimiter(',');
  cmd->add_option("--spacings", o->spacings,
                  "realtime: particle spacings in m, comma-separated (default "
                  "0.02,0.015,0.01,0.008,0.007,0.006,0.005,0.004)")
      ->delimiter(',');
  cmd->add_option("--seconds", o->seconds, "realtime: simulated seconds per run (default 2)");
  cmd->add_option("--set", o->overrides, "realtime: override a scene value, KEY=VALUE");
  cmd->add_option("--threads", o->threads,
                  "Thread counts, comma-separated (default 1,2; realtime 2)")
      ->delimiter(',');
  cmd->add_option("--substeps", o->substeps, "Fixed substeps per step (default: adaptive)");
  cmd->add_option("--repeat", o->repeat, "Timed repeats per run; the median is reported");
  cmd->add_option("--warmup-steps", o->warmup_steps, "Steps before timing (default 10)");
  cmd->add_option("--min-substeps", o->min_substeps, "Substeps per timed repeat (default 60)");
  cmd->add_option("--json", o->json, "Write the results as JSON to FILE");
  cmd->add_option("--instruction-set", o->instruction_set,
                  "The copy of the pair kernels to run: x86-64, avx2 or avx512 (default: the "
                  "fastest this CPU runs; all give the same results)");
  return [o, particles] { return bench(*o, particles->count() > 0); };
}

}  // namespace ooze::cli
