#include "neighbour_grid.hpp"

#include <cmath>

namespace ooze::detail {

void NeighbourGrid::configure(float width, float height, float cell_size) {
  cell_size_ = cell_size;
  inv_cell_ = 1.0f / cell_size;
  nx_ = std::max(1, static_cast<int>(std::ceil(width * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(height * inv_cell_)));
  cell_start_.assign(cell_count() + 1, 0);
}

void NeighbourGrid::sort(const float* x, const float* y, size_t n, std::vector<uint32_t>& order) {
  // Counting sort: histogram, exclusive prefix sum, stable scatter.
  unsorted_cell_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t c = cell_of(x[i], y[i]);
    unsorted_cell_[i] = c;
    ++cell_start_[c + 1];
  }
  for (size_t c = 0; c < cell_count(); ++c)
    cell_start_[c + 1] += cell_start_[c];
  order.resize(n);
  particle_cell_.resize(n);
  std::vector<uint32_t>& cursor = scratch_cursor();
  cursor.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t c = unsorted_cell_[i];
    const uint32_t slot = cursor[c]++;
    order[slot] = static_cast<uint32_t>(i);
    particle_cell_[slot] = c;
  }
}

}  // namespace ooze::detail
