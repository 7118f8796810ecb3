// The C++ side of ooze.World: a World that Python threads share, that NumPy
// views may outlive, and that can be closed.
//
// Three rules keep a view from ever reading freed memory:
// - a view holds the World itself (a shared_ptr), so neither closing the
//   handle nor dropping it frees what the view points into;
// - while views are alive, buffers the particle arrays outgrow are kept
//   (World::keep_replaced_buffers), and released only when none is left;
// - every use of the World takes its lock. A step (and close) waits for it
//   with the GIL released and holds it while the solver runs; any other call
//   only tries it, holding the GIL, and fails cleanly if a step holds it. No
//   one who holds the lock waits for the GIL, so the two cannot deadlock.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ooze/world.hpp"

namespace ooze::python {

class WorldHandle {
 public:
  // materials: the scene's materials, for the report's per-material entries.
  WorldHandle(World world, std::vector<int> materials);

  // The lock that every call but a step holds while it uses the world. Throws
  // std::runtime_error when the world is closed, or busy stepping in another thread.
  std::unique_lock<std::mutex> lock() const;
  // The lock a step takes: it waits for it. Call with the GIL released.
  // Throws std::runtime_error when the world is closed.
  std::unique_lock<std::mutex> wait_lock() const;
  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const std::vector<int>& report_materials() const { return materials_; }

  // Call with the lock held, before anything that changes the particles:
  // frees the kept buffers once no view is left, and drops the density cache
  // (so that a change that throws half-way leaves no stale one).
  void before_change();
  // Call with the lock held, after a change: the density cache is stale.
  void after_change();

  // What a view holds: the world (and the density buffer) it points into.
  struct ViewOwner {
    std::shared_ptr<World> world;
    std::shared_ptr<std::vector<float>> density;
    std::shared_ptr<std::atomic<int>> live_views;
    ~ViewOwner() { --*live_views; }
  };
  // Call with the lock held. The owner counts as a live view until deleted.
  ViewOwner* new_view_owner();
  // Each particle's density (kg/m^3), computed once per state; call with the lock held.
  const std::shared_ptr<std::vector<float>>& densities();

  // Frees the world once no view holds it; every later call but closed()
  // throws. Waits for a step in progress: call with the GIL released.
  void close();
  bool closed() const { return !world_; }

  // The wall time spent stepping, for the report.
  double wall_seconds = 0;

 private:
  std::shared_ptr<World> world_;
  std::vector<int> materials_;
  std::shared_ptr<std::atomic<int>> live_views_ = std::make_shared<std::atomic<int>>(0);
  std::shared_ptr<std::vector<float>> densities_;
  mutable std::mutex mutex_;
};

}  // namespace ooze::python
