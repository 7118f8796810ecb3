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
  chunk_offset_.clear();  // new cells: the counts start again from zero
  band_.clear();
}

void NeighbourGrid::sort(const float* x, const float* y, size_t n, std::vector<uint32_t>& order,
                         ThreadPool* pool) {
  // Counting sort in chunks: each chunk bins its particles and counts per cell;
  // a cell's slots go to the chunks in order; each chunk scatters its own. The
  // result is the stable sort by cell whatever the chunking, so it is the same
  // for any thread count.
  //
  // The particles arrive sorted by the last substep's cells, so a chunk's
  // particles lie in a narrow band of cells. Each chunk's counts are kept zero
  // outside the band it used last (its dirty range), which is all it clears,
  // and the prefix sum reads a chunk's counts only inside its band: the work
  // over cells is about one pass over the cells, not one per chunk (with all
  // chunks' counts cleared and summed, two threads sorted no faster than one).
  const size_t threads = pool ? static_cast<size_t>(pool->size()) : 1;
  const size_t grain = std::max<size_t>(8192, (n + threads - 1) / std::max<size_t>(1, threads));
  const size_t chunks = std::max<size_t>(1, ThreadPool::chunk_count(0, n, grain));
  const size_t cells = cell_count();
  if (chunk_offset_.size() != chunks * cells) {
    chunk_offset_.assign(chunks * cells, 0u);
    band_.assign(chunks, Band{});
  }
  unsorted_cell_.resize(n);
  auto each_chunk = [&](auto&& body) {
    if (pool && chunks > 1)
      pool->parallel_for(0, n, grain, [&](size_t b, size_t e) { body(b / grain, b, e); });
    else
      for (size_t c = 0; c < chunks; ++c)
        body(c, c * grain, std::min(n, (c + 1) * grain));
  };
  each_chunk([&](size_t c, size_t b, size_t e) {
    uint32_t* count = chunk_offset_.data() + c * cells;
    Band& band = band_[c];
    if (band.first <= band.last) std::fill(count + band.first, count + band.last + 1, 0u);
    uint32_t first = UINT32_MAX, last = 0;
    for (size_t i = b; i < e; ++i) {
      const uint32_t cell = cell_of(x[i], y[i]);
      unsorted_cell_[i] = cell;
      ++count[cell];
      first = std::min(first, cell);
      last = std::max(last, cell);
    }
    band = {first, last};  // empty (first > last) for a chunk without particles
  });
  // The exclusive prefix sum over (cell, chunk), in parallel over blocks of
  // cells: each block's total, a short serial scan of the totals, then each
  // block's offsets. Integer sums, so the same for any split.
  const size_t block = std::max<size_t>(4096, (cells + 63) / 64);
  const size_t blocks = (cells + block - 1) / block;
  block_total_.assign(blocks + 1, 0u);
  auto each_block = [&](auto&& body) {
    auto run = [&](size_t b, size_t e) {
      for (size_t k = b; k < e; ++k)
        body(k, k * block, std::min(cells, (k + 1) * block));
    };
    if (pool && blocks > 1)
      pool->parallel_for(0, blocks, 1, run);
    else
      run(0, blocks);
  };
  each_block([&](size_t k, size_t cb, size_t ce) {
    uint32_t total = 0;
    for (size_t c = 0; c < chunks; ++c) {
      const uint32_t* count = chunk_offset_.data() + c * cells;
      const size_t from = std::max<size_t>(cb, band_[c].first);
      const size_t to = std::min<size_t>(ce, static_cast<size_t>(band_[c].last) + 1);
      for (size_t cell = from; cell < to; ++cell)
        total += count[cell];
    }
    block_total_[k + 1] = total;
  });
  for (size_t k = 0; k < blocks; ++k)
    block_total_[k + 1] += block_total_[k];
  each_block([&](size_t k, size_t cb, size_t ce) {
    uint32_t running = block_total_[k];
    for (size_t cell = cb; cell < ce; ++cell) {
      cell_start_[cell] = running;
      for (size_t c = 0; c < chunks; ++c) {
        if (cell < band_[c].first || cell > band_[c].last) continue;  // count 0 there
        uint32_t& slot = chunk_offset_[c * cells + cell];
        const uint32_t count = slot;
        slot = running;  // now the chunk's first slot in this cell
        running += count;
      }
    }
  });
  cell_start_[cells] = block_total_[blocks];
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
