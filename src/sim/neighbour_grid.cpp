#include "neighbour_grid.hpp"

#include <algorithm>

#include "ooze/thread_pool.hpp"

#include <cmath>

namespace ooze::detail {

void NeighbourGrid::configure(float width, float height, float cell_size) {
  cell_size_ = cell_size;
  inv_cell_ = 1.0f / cell_size;
  inv_cell_width_ = kColumnsPerCell / cell_size;
  nx_ = std::max(1, static_cast<int>(std::ceil(width * inv_cell_width_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(height * inv_cell_)));
  cell_start_.assign(cell_count() + 1, 0);
}

void NeighbourGrid::sort(const float* x, const float* y, size_t n, std::vector<uint32_t>& order,
                         ThreadPool* pool) {
  // Counting sort in chunks: each chunk bins its particles and counts per cell;
  // a cell's slots go to the chunks in order; each chunk scatters its own. The
  // result is the stable sort by cell whatever the chunking, so it is the same
  // for any thread count.
  const size_t threads = pool ? static_cast<size_t>(pool->size()) : 1;
  const size_t grain = std::max<size_t>(8192, (n + threads - 1) / std::max<size_t>(1, threads));
  const size_t chunks = std::max<size_t>(1, ThreadPool::chunk_count(0, n, grain));
  const size_t cells = cell_count();
  unsorted_cell_.resize(n);
  chunk_offset_.assign(chunks * cells, 0u);
  auto each_chunk = [&](auto&& body) {
    if (pool && chunks > 1)
      pool->parallel_for(0, n, grain, [&](size_t b, size_t e) { body(b / grain, b, e); });
    else
      for (size_t c = 0; c < chunks; ++c)
        body(c, c * grain, std::min(n, (c + 1) * grain));
  };
  each_chunk([&](size_t c, size_t b, size_t e) {
    uint32_t* count = chunk_offset_.data() + c * cells;
    for (size_t i = b; i < e; ++i) {
      const uint32_t cell = cell_of(x[i], y[i]);
      unsorted_cell_[i] = cell;
      ++count[cell];
    }
  });
  uint32_t running = 0;
  for (size_t cell = 0; cell < cells; ++cell) {
    cell_start_[cell] = running;
    for (size_t c = 0; c < chunks; ++c) {
      uint32_t& slot = chunk_offset_[c * cells + cell];
      const uint32_t count = slot;
      slot = running;  // now the chunk's first slot in this cell
      running += count;
    }
  }
  cell_start_[cells] = running;
  order.resize(n);
  particle_cell_.resize(n);
  each_chunk([&](size_t c, size_t b, size_t e) {
    uint32_t* next = chunk_offset_.data() + c * cells;
    for (size_t i = b; i < e; ++i) {
      const uint32_t cell = unsorted_cell_[i];
      const uint32_t slot = next[cell]++;
      order[slot] = static_cast<uint32_t>(i);
      particle_cell_[slot] = cell;
    }
  });
}

}  // namespace ooze::detail
