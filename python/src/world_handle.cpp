#include "world_handle.hpp"

#include <stdexcept>

#include "ooze/stats.hpp"

namespace ooze::python {

WorldHandle::WorldHandle(World world, std::vector<int> materials)
    : world_(std::make_shared<World>(std::move(world))), materials_(std::move(materials)) {
  world_->keep_replaced_buffers(true);
}

std::unique_lock<std::mutex> WorldHandle::lock() const {
  std::unique_lock<std::mutex> held(mutex_, std::try_to_lock);
  if (!held.owns_lock()) throw std::runtime_error("this World is busy stepping in another thread");
  if (!world_) throw std::runtime_error("this World is closed");
  return held;
}

std::unique_lock<std::mutex> WorldHandle::wait_lock() const {
  std::unique_lock<std::mutex> held(mutex_);
  if (!world_) throw std::runtime_error("this World is closed");
  return held;
}

void WorldHandle::before_change() {
  densities_.reset();
  if (*live_views_ == 0) world_->release_replaced_buffers();
}

void WorldHandle::after_change() {
  densities_.reset();
}

WorldHandle::ViewOwner* WorldHandle::new_view_owner() {
  ++*live_views_;
  return new ViewOwner{world_, densities_, live_views_};
}

const std::shared_ptr<std::vector<float>>& WorldHandle::densities() {
  if (!densities_) densities_ = std::make_shared<std::vector<float>>(mass_densities(*world_));
  return densities_;
}

void WorldHandle::close() {
  std::lock_guard<std::mutex> held(mutex_);
  world_.reset();
  densities_.reset();
}

}  // namespace ooze::python
