// The simulation thread of the sandbox. The window thread never touches the
// World: it posts commands (run between steps, in order) and reads snapshots,
// so the window stays at the display's rate however slow a step is. The thread
// keeps simulated time in step with the wall clock, and says when it cannot.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "ooze/world.hpp"
#include "render/snapshot.hpp"

namespace ooze::app {

struct SimStatus {
  double sim_time = 0;
  size_t particles = 0;
  size_t bodies = 0;
  int substeps = 0;
  int threads = 1;
  Vec2 gravity;
  double step_ms = 0;         // mean wall milliseconds per step over the last second
  double realtime_ratio = 1;  // simulated seconds per wall second over the last second
  bool paused = false;
  bool failed = false;
  std::string failure;
  uint64_t commands_done = 0;  // commands run so far (see post)
  // Sampled about four times a second.
  double kinetic_energy = 0, density_error = 0;
};

class SimRunner {
 public:
  explicit SimRunner(World world);
  ~SimRunner();
  SimRunner(const SimRunner&) = delete;
  SimRunner& operator=(const SimRunner&) = delete;

  // Runs the command on the simulation thread before its next step; returns its
  // sequence number (SimStatus::commands_done reaches it once it has run).
  uint64_t post(std::function<void(World&)> command);
  void set_paused(bool paused);
  void step_once();  // while paused: one step

  // What the snapshots include (densities and springs cost extra work). When
  // that changes, returns the sequence number after which snapshots have it; else 0.
  uint64_t set_snapshot_options(const render::SnapshotOptions& options);
  // Copies the newest snapshot into out when there is one newer than last time.
  bool take_snapshot(render::Snapshot* out);
  SimStatus status() const;

 private:
  void loop();
  void publish(bool sample_stats);

  World world_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void(World&)>> commands_;
  uint64_t posted_ = 0;
  bool paused_ = false, single_step_ = false, stop_ = false;
  render::SnapshotOptions snapshot_options_;
  render::Snapshot snapshot_;
  bool snapshot_fresh_ = false, snapshot_wanted_ = true;
  SimStatus status_;
  std::thread thread_;
};

}  // namespace ooze::app
