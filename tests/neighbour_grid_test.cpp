// The cell grid finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <utility>

#include "ooze/thread_pool.hpp"
#include "sim/neighbour_grid.hpp"

namespace {

using Pairs = std::set<std::pair<uint32_t, uint32_t>>;

Pairs grid_pairs(const std::vector<float>& x, const std::vector<float>& y, float w, float h,
                 float radius) {
  ooze::detail::NeighbourGrid grid;
  grid.configure(w, h, radius);
  std::vector<uint32_t> order;
  grid.sort(x.data(), y.data(), x.size(), order);
  std::vector<float> sx(x.size()), sy(y.size());
  for (size_t k = 0; k < x.size(); ++k) {
    sx[k] = x[order[k]];
    sy[k] = y[order[k]];
  }
  // The sort is by cell, stable, and every particle's cell is the one it lies in.
  for (size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(grid.particle_cell(k), grid.cell_of(sx[k], sy[k]));
    if (k > 0) {
      EXPECT_LE(grid.particle_cell(k - 1), grid.particle_cell(k));
      if (grid.particle_cell(k - 1) == grid.particle_cell(k)) {
        EXPECT_LT(order[k - 1], order[k]);
      }
    }
  }
  Pairs pairs;
  for (size_t i = 0; i < x.size(); ++i)
    grid.for_each_neighbour_range(grid.particle_cell(i), [&](uint32_t b, uint32_t e) {
      for (uint32_t j = b; j < e; ++j) {
        if (j == i) continue;
        const float dx = sx[j] - sx[i], dy = sy[j] - sy[i];
        if (dx * dx + dy * dy < radius * radius) pairs.insert({order[i], order[j]});
      }
    });
  return pairs;
}

Pairs brute_pairs(const std::vector<float>& x, const std::vector<float>& y, float radius) {
  Pairs pairs;
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < x.size(); ++j) {
      if (i == j) continue;
      const float dx = x[j] - x[i], dy = y[j] - y[i];
      if (dx * dx + dy * dy < radius * radius) pairs.insert({uint32_t(i), uint32_t(j)});
    }
  return pairs;
}

TEST(NeighbourGrid, MatchesBruteForceOnRandomParticles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(0.0f, 1.3f), uy(0.0f, 0.7f);
  std::vector<float> x(3000), y(3000);
  for (size_t i = 0; i < x.size(); ++i) {
    x[i] = ux(rng);
    y[i] = uy(rng);
  }
  const Pairs expected = brute_pairs(x, y, 0.05f);
  EXPECT_GT(expected.size(), 10000u);
  EXPECT_EQ(grid_pairs(x, y, 1.3f, 0.7f, 0.05f), expected);
}

TEST(NeighbourGrid, ParticlesExactlyOnCellEdgesAndDomainBorders) {
  // A lattice whose spacing is half the cell size puts every other particle
  // exactly on a cell edge, including the domain's borders at 0 and at the far end.
  const float cell = 0.0625f;  // exact in binary, so edges are exact
  std::vector<float> x, y;
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i) {
      x.push_back(i * cell / 2);
      y.push_back(j * cell / 2);
    }
  const float size = 8 * cell;  // particles on the far border sit on the last edge
  const Pairs expected = brute_pairs(x, y, cell);
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(grid_pairs(x, y, size, size, cell), expected);
}

TEST(NeighbourGrid, ParticlesOutsideTheDomainAreClampedIntoBorderCells) {
  std::vector<float> x = {-0.01f, 0.0f, 1.005f, 0.99f}, y = {0.5f, 0.5f, 0.5f, 0.5f};
  const Pairs expected = brute_pairs(x, y, 0.05f);
  EXPECT_EQ(grid_pairs(x, y, 1.0f, 1.0f, 0.05f), expected);
}

// A particle flying off in a blow-up (far away, infinite or NaN, before the
// step's end notices) is still binned in a border cell: a float-to-int cast
// out of range would be undefined behaviour (UBSan found it through a forged
// state file).
TEST(NeighbourGrid, FarInfiniteAndNaNCoordinatesFallInBorderCells) {
  ooze::detail::NeighbourGrid grid;
  grid.configure(1.0f, 1.0f, 0.1f);  // 20 columns, 10 rows
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(grid.cell_of(4e21f, 0.01f), 19u);
  EXPECT_EQ(grid.cell_of(-inf, 0.01f), 0u);
  EXPECT_EQ(grid.cell_of(nan, nan), 0u);
  EXPECT_EQ(grid.cell_of(0.01f, inf), 9u * 20u);
  EXPECT_EQ(grid.cell_of(0.99f, 0.99f), 9u * 20u + 19u);  // in range: as before
}

// The parallel sort keeps each chunk's counts between sorts and reads them
// only in the band of cells the chunk used (neighbour_grid.cpp). Sort after
// sort, with particles moving a little or jumping anywhere and their number
// changing (so the chunks change), it must stay the stable sort by cell.
TEST(NeighbourGrid, RepeatedParallelSortsStayTheStableSortByCell) {
  ooze::ThreadPool pool(2);
  ooze::detail::NeighbourGrid grid;
  grid.configure(2.0f, 1.0f, 0.05f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(0.0f, 2.0f), uy(0.0f, 1.0f), jitter(-0.02f, 0.02f);
  std::vector<float> x, y;
  auto resize = [&](size_t n) {
    while (x.size() < n) {
      x.push_back(ux(rng));
      y.push_back(uy(rng) * 0.3f);  // the lower part of the domain, like a pool
    }
    x.resize(n);
    y.resize(n);
  };
  const size_t sizes[] = {40000, 40000, 40000, 20000, 60000, 60000, 9000, 30000};
  std::vector<uint32_t> order;
  for (int round = 0; round < 8; ++round) {
    resize(sizes[round]);
    for (size_t i = 0; i < x.size(); ++i) {
      if (round % 3 == 2) {
        x[i] = ux(rng);  // anywhere
        y[i] = uy(rng);
      } else {
        x[i] = std::clamp(x[i] + jitter(rng), 0.0f, 2.0f);
        y[i] = std::clamp(y[i] + jitter(rng), 0.0f, 1.0f);
      }
    }
    grid.sort(x.data(), y.data(), x.size(), order, &pool);
    std::vector<uint32_t> expected(x.size());
    for (uint32_t i = 0; i < expected.size(); ++i)
      expected[i] = i;
    std::stable_sort(expected.begin(), expected.end(), [&](uint32_t a, uint32_t b) {
      return grid.cell_of(x[a], y[a]) < grid.cell_of(x[b], y[b]);
    });
    ASSERT_EQ(order, expected) << "round " << round;
    for (size_t cell = 0; cell < grid.cell_count(); ++cell)
      for (uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k)
        ASSERT_EQ(grid.cell_of(x[order[k]], y[order[k]]), cell) << "round " << round;
    // The next round starts from the sorted order, as in a substep.
    std::vector<float> sx(x.size()), sy(y.size());
    for (size_t k = 0; k < x.size(); ++k) {
      sx[k] = x[order[k]];
      sy[k] = y[order[k]];
    }
    x.swap(sx);
    y.swap(sy);
  }
}

}  // namespace
