// Structure-of-arrays particle store. Hot arrays are contiguous and reordered
// by cell every substep (docs/ARCHITECTURE.md section 3); ids are stable across
// reorders.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace ooze {
class ThreadPool;
}

namespace ooze::detail {
using std::size_t;

inline constexpr uint32_t kNoIndex = std::numeric_limits<uint32_t>::max();

// Storage that particle arrays outgrew, kept alive for readers outside the
// solver that may still look at it (World::keep_replaced_buffers).
using ReplacedBuffers = std::vector<std::shared_ptr<void>>;

struct Particles {
  std::vector<float> x, y;    // position, m
  std::vector<float> vx, vy;  // velocity, m/s
  std::vector<float> px, py;  // position at the start of the substep (x_prev)
  std::vector<uint16_t> material;
  std::vector<uint32_t> id;
  std::vector<float> life;       // seconds left to live; infinity = forever
  std::vector<uint8_t> newborn;  // 1 until its elastic springs are made
  // Where storage an array outgrows goes instead of being freed; null: freed.
  ReplacedBuffers* replaced = nullptr;

  size_t size() const { return x.size(); }
  void resize(size_t n);
  void reserve(size_t n);
  // Capacity for n particles in every array, handing outgrown storage to replaced.
  void make_room_for(size_t n);
  void push_back(float x0, float y0, float vx0, float vy0, uint16_t mat, uint32_t pid, float life0);
  // Keeps the particles whose keep[i] != 0, in order.
  void compact(const std::vector<uint8_t>& keep);
  // Reorders every array but px and py (dead between substeps):
  // new[i] = old[order[i]], using scratch storage. With a pool (may be null), in parallel.
  void permute(const std::vector<uint32_t>& order, Particles& scratch, ThreadPool* pool);
};

}  // namespace ooze::detail
