// Uniform grid of cell size h for the neighbour search (paper section 7.1).
//
// Particles are counting-sorted by cell (row-major), so the particles of a cell
// are contiguous and the three cells of a row of the 3x3 neighbourhood form one
// contiguous index range: a neighbour loop is three linear scans.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace ooze {
class ThreadPool;
}

namespace ooze::detail {

// Cells are h high and h / kColumnsPerCell wide, sorted row by row. A row's
// neighbour range then spans 2.5 h instead of the 3 h of square cells: a sixth
// fewer candidates, and about a quarter fewer eight-lane iterations.
class NeighbourGrid {
 public:
  static constexpr int kColumnsPerCell = 2;

  // The cell index of v (a coordinate in cells) among count cells: outside
  // them, the nearest one, and NaN the first, so that a particle flying off in
  // a blow-up is still binned (a float-to-int cast out of range is undefined).
  static int clamped_cell(float v, int count) {
    return v >= 0 ? (v < static_cast<float>(count) ? static_cast<int>(v) : count - 1) : 0;
  }

  void configure(float width, float height, float cell_size);

  uint32_t cell_of(float x, float y) const {
    const int cx = clamped_cell(x * inv_cell_width_, nx_);
    const int cy = clamped_cell(y * inv_cell_, ny_);
    return static_cast<uint32_t>(cy * nx_ + cx);
  }

  // Computes each particle's cell and the stable order that sorts them by cell
  // (order[new] = old). After the caller permutes its arrays with it, the grid
  // describes the sorted particles.
  // With a pool, the binning and the scatter run in parallel (same result).
  void sort(const float* x, const float* y, size_t n, std::vector<uint32_t>& order,
            ThreadPool* pool = nullptr);

  // Calls fn(begin, end) for the (up to) three contiguous particle ranges
  // that hold every particle within h of a particle in cell: in the rows above,
  // at and below, the columns from h to the left to h to the right.
  template <class Fn>
  void for_each_neighbour_range(uint32_t cell, Fn&& fn) const {
    for_each_neighbour_range(static_cast<int>(cell) % nx_, static_cast<int>(cell) / nx_, fn);
  }
  // The same for the cell in column cx of row cy (no division).
  template <class Fn>
  void for_each_neighbour_range(int cx, int cy, Fn&& fn) const {
    const int x0 = std::max(cx - kColumnsPerCell, 0);
    const int x1 = std::min(cx + kColumnsPerCell, nx_ - 1);
    for (int row = std::max(cy - 1, 0); row <= std::min(cy + 1, ny_ - 1); ++row) {
      const uint32_t begin = cell_start_[row * nx_ + x0];
      const uint32_t end = cell_start_[row * nx_ + x1 + 1];
      if (begin < end) fn(begin, end);
    }
  }

  // The forward half of a cell's neighbourhood, for visiting each pair once
  // (pair_sweep.hpp): the candidates after a particle in its own row, up to
  // row_end, and the whole range of the row above, [up_begin, up_end). The
  // limits are the first particle of the next row and of the row after the one
  // above: accumulators at and past a limit belong to another row.
  struct ForwardRanges {
    uint32_t row_end, row_limit;
    uint32_t up_begin, up_end, up_limit;
  };
  ForwardRanges forward_ranges(int cx, int cy) const {
    const int x0 = std::max(cx - kColumnsPerCell, 0);
    const int x1 = std::min(cx + kColumnsPerCell, nx_ - 1);
    ForwardRanges r;
    r.row_end = cell_start_[cy * nx_ + x1 + 1];
    r.row_limit = row_begin(cy + 1);
    if (cy + 1 < ny_) {
      r.up_begin = cell_start_[(cy + 1) * nx_ + x0];
      r.up_end = cell_start_[(cy + 1) * nx_ + x1 + 1];
      r.up_limit = row_begin(cy + 2);
    } else {
      r.up_begin = r.up_end = r.up_limit = r.row_limit;
    }
    return r;
  }
  // First sorted particle of a row of cells; row_begin(ny()) is the count.
  uint32_t row_begin(int row) const { return cell_start_[std::min(row, ny_) * nx_]; }

  uint32_t particle_cell(size_t sorted_index) const { return particle_cell_[sorted_index]; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  float cell_size() const { return cell_size_; }
  size_t cell_count() const { return static_cast<size_t>(nx_) * ny_; }
  uint32_t cell_begin(size_t cell) const { return cell_start_[cell]; }
  uint32_t cell_end(size_t cell) const { return cell_start_[cell + 1]; }

 private:
  int nx_ = 1, ny_ = 1;
  float cell_size_ = 1.0f, inv_cell_ = 1.0f, inv_cell_width_ = 1.0f;
  std::vector<uint32_t> cell_start_;     // cell_count + 1 offsets into the sorted particles
  std::vector<uint32_t> particle_cell_;  // cell of each sorted particle
  std::vector<uint32_t> unsorted_cell_;  // scratch: cell of each particle before sorting
  std::vector<uint32_t> chunk_offset_;   // per chunk and cell, its count, then its slot
  // The cells [first, last] a chunk's particles fell in at the last sort:
  // its counts are zero outside them.
  struct Band {
    uint32_t first = UINT32_MAX, last = 0;
  };
  std::vector<Band> band_;
  std::vector<uint32_t> block_total_;  // scratch: particles before each block of cells
};

}  // namespace ooze::detail
