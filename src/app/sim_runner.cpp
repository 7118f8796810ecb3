#include "app/sim_runner.hpp"

#include <chrono>

#include "ooze/stats.hpp"

namespace ooze::app {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
// Behind the wall clock by more than this, the simulation stops catching up
// (it runs as fast as it can, and the HUD says it is slower than real time).
constexpr double kMaxLag = 0.1;
}  // namespace

SimRunner::SimRunner(World world) : world_(std::move(world)) {
  publish(true);
  thread_ = std::thread([this] { loop(); });
}

SimRunner::~SimRunner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

uint64_t SimRunner::post(std::function<void(World&)> command) {
  std::lock_guard<std::mutex> lock(mutex_);
  commands_.push_back(std::move(command));
  wake_.notify_all();
  return ++posted_;
}

void SimRunner::set_paused(bool paused) {
  std::lock_guard<std::mutex> lock(mutex_);
  paused_ = paused;
  status_.paused = paused;
  wake_.notify_all();
}

void SimRunner::step_once() {
  std::lock_guard<std::mutex> lock(mutex_);
  single_step_ = true;
  wake_.notify_all();
}

uint64_t SimRunner::set_snapshot_options(const render::SnapshotOptions& options) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (options.densities == snapshot_options_.densities &&
      options.springs == snapshot_options_.springs)
    return 0;
  snapshot_options_ = options;
  snapshot_wanted_ = true;
  commands_.push_back([](World&) {});  // re-take the snapshot even while paused
  wake_.notify_all();
  return ++posted_;
}

bool SimRunner::take_snapshot(render::Snapshot* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  snapshot_wanted_ = true;
  if (!snapshot_fresh_) return false;
  std::swap(*out, snapshot_);
  snapshot_fresh_ = false;
  return true;
}

SimStatus SimRunner::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

// Called on the simulation thread with the mutex NOT held: the snapshot is
// taken outside the lock into a local, then swapped in.
void SimRunner::publish(bool sample_stats) {
  render::SnapshotOptions options;
  bool wanted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    options = snapshot_options_;
    wanted = snapshot_wanted_;
  }
  render::Snapshot fresh;
  if (wanted) render::take_snapshot(world_, options, &fresh);
  WorldStats stats;
  if (sample_stats) stats = compute_stats(world_);
  std::lock_guard<std::mutex> lock(mutex_);
  if (wanted) {
    std::swap(snapshot_, fresh);
    snapshot_fresh_ = true;
    snapshot_wanted_ = false;
  }
  status_.sim_time = world_.time();
  status_.particles = world_.particle_count();
  status_.bodies = world_.bodies().size();
  status_.substeps = world_.last_substeps();
  status_.threads = world_.threads();
  status_.gravity = world_.settings().gravity;
  status_.failed = world_.failed();
  status_.failure = world_.failed() ? world_.failure().reason : "";
  if (sample_stats) {
    status_.kinetic_energy = stats.kinetic_energy;
    status_.density_error = stats.density_error_mean;
  }
}

void SimRunner::loop() {
  Clock::time_point wall_origin = Clock::now();
  double sim_origin = world_.time();
  Clock::time_point window_start = Clock::now(), last_sample = Clock::now();
  double window_sim_start = world_.time(), window_step_seconds = 0;
  int window_steps = 0;
  for (;;) {
    std::deque<std::function<void(World&)>> commands;
    bool paused, single;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (stop_) return;
      commands.swap(commands_);
      paused = paused_;
      single = single_step_;
      single_step_ = false;
    }
    for (auto& command : commands)
      command(world_);
    if (!commands.empty()) {
      publish(false);  // before counting them done: a waiting status line sees their effect
      {
        std::lock_guard<std::mutex> lock(mutex_);
        status_.commands_done += commands.size();
      }
      wall_origin = Clock::now();  // a reset or a new scene restarts the clock
      sim_origin = world_.time();
    }
    const Clock::time_point now = Clock::now();
    const bool due = world_.time() - sim_origin < seconds_between(wall_origin, now);
    if (world_.failed() || (paused && !single) || (!paused && !due)) {
      if (paused || world_.failed()) {
        wall_origin = now;
        sim_origin = world_.time();
      }
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(2),
                     [this] { return stop_ || !commands_.empty() || single_step_; });
      continue;
    }
    const Clock::time_point before = Clock::now();
    world_.step();
    const Clock::time_point after = Clock::now();
    window_step_seconds += seconds_between(before, after);
    ++window_steps;
    // Too far behind: give up the lost time rather than run flat out forever.
    if (seconds_between(wall_origin, after) - (world_.time() - sim_origin) > kMaxLag) {
      wall_origin = after;
      sim_origin = world_.time();
    }
    const bool sample = seconds_between(last_sample, after) > 0.25;
    if (sample) last_sample = after;
    publish(sample);
    const double window = seconds_between(window_start, after);
    if (window >= 1.0) {
      std::lock_guard<std::mutex> lock(mutex_);
      status_.step_ms = 1000.0 * window_step_seconds / std::max(1, window_steps);
      status_.realtime_ratio = (world_.time() - window_sim_start) / window;
      window_start = after;
      window_sim_start = world_.time();
      window_step_seconds = 0;
      window_steps = 0;
    }
  }
}

}  // namespace ooze::app
