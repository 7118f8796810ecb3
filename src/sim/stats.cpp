#include "ooze/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "neighbour_grid.hpp"
#include "world_state.hpp"

namespace ooze {

std::vector<float> kernel_densities(const World& world, std::vector<int>* neighbour_counts) {
  const size_t n = world.particle_count();
  const WorldSettings& set = world.settings();
  const float h = set.h, h2 = h * h;
  detail::NeighbourGrid grid;
  grid.configure(set.width, set.height, h);
  ThreadPool& pool = *world.state().pool;
  std::vector<uint32_t> order;
  grid.sort(world.x(), world.y(), n, order, &pool);
  std::vector<float> sx(n), sy(n);
  pool.parallel_for(0, n, 16384, [&](size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      sx[k] = world.x()[order[k]];
      sy[k] = world.y()[order[k]];
    }
  });
  std::vector<float> rho(n, 0.0f);
  if (neighbour_counts) neighbour_counts->assign(n, 0);
  // Each particle's sum is its own, in a fixed order: the same for any thread
  // count (the exports call this every frame).
  std::vector<int>* counts = neighbour_counts;
  pool.parallel_for(0, n, 2048, [&](size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      float sum = 0;
      int count = 0;
      grid.for_each_neighbour_range(grid.particle_cell(k), [&](uint32_t begin, uint32_t end) {
        for (uint32_t j = begin; j < end; ++j) {
          if (j == k) continue;
          const float dx = sx[j] - sx[k], dy = sy[j] - sy[k], r2 = dx * dx + dy * dy;
          if (r2 >= h2) continue;
          const float a = 1.0f - std::sqrt(r2) / h;
          sum += a * a;
          ++count;
        }
      });
      rho[order[k]] = sum;
      if (counts) (*counts)[order[k]] = count;
    }
  });
  return rho;
}

WorldStats compute_stats(const World& world, const std::vector<int>& wanted) {
  WorldStats st;
  const size_t n = world.particle_count();
  const WorldSettings& set = world.settings();
  st.particles = n;
  std::vector<int> indices = wanted;
  if (indices.empty())
    for (size_t m = 0; m < world.materials().size(); ++m)
      indices.push_back(static_cast<int>(m));
  std::vector<int> slot(world.materials().size(), -1);
  for (size_t k = 0; k < indices.size(); ++k) {
    MaterialStats ms;
    ms.index = indices[k];
    ms.name = world.materials().at(indices[k]).name;
    ms.density = world.materials()[indices[k]].density;
    ms.min = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
    ms.max = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
    st.materials.push_back(ms);
    slot[indices[k]] = static_cast<int>(k);
  }
  std::vector<double> sum_x(indices.size(), 0), sum_y(indices.size(), 0);
  double mass_total = 0, mx = 0, my = 0, px = 0, py = 0;
  for (size_t i = 0; i < n; ++i) {
    const float x = world.x()[i], y = world.y()[i], vx = world.vx()[i], vy = world.vy()[i];
    const int mat = world.material_index()[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(vx) || !std::isfinite(vy)) {
      ++st.nan_count;
      continue;
    }
    if (x < 0 || y < 0 || x > set.width || y > set.height) ++st.outside_count;
    const double m = world.particle_mass(mat);
    const double v2 = static_cast<double>(vx) * vx + static_cast<double>(vy) * vy;
    st.kinetic_energy += 0.5 * m * v2;
    st.max_speed = std::max(st.max_speed, static_cast<float>(std::sqrt(v2)));
    mass_total += m;
    mx += m * x;
    my += m * y;
    px += m * vx;
    py += m * vy;
    const int k = slot[mat];
    if (k < 0) continue;
    MaterialStats& ms = st.materials[k];
    ++ms.count;
    sum_x[k] += x;
    sum_y[k] += y;
    ms.min = {std::min(ms.min.x, x), std::min(ms.min.y, y)};
    ms.max = {std::max(ms.max.x, x), std::max(ms.max.y, y)};
  }
  st.momentum = {static_cast<float>(px), static_cast<float>(py)};
  if (mass_total > 0)
    st.center_of_mass = {static_cast<float>(mx / mass_total), static_cast<float>(my / mass_total)};
  for (size_t k = 0; k < st.materials.size(); ++k) {
    MaterialStats& ms = st.materials[k];
    if (ms.count == 0) {
      ms.min = ms.max = {0, 0};
      continue;
    }
    ms.center_of_mass = {static_cast<float>(sum_x[k] / ms.count),
                         static_cast<float>(sum_y[k] / ms.count)};
  }

  if (st.nan_count == 0 && n > 0) {
    std::vector<int> counts;
    const std::vector<float> rho = kernel_densities(world, &counts);
    const float rho0 = world.rest_kernel_density();
    const int full = static_cast<int>(std::ceil(0.8f * world.rest_neighbour_count()));
    const float h = set.h;
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
      const float x = world.x()[i], y = world.y()[i];
      if (counts[i] < full || x < h || y < h || x > set.width - h || y > set.height - h) continue;
      const double err = std::fabs(rho[i] - rho0) / rho0;
      sum += err;
      st.density_error_max = std::max(st.density_error_max, err);
      ++st.density_samples;
    }
    if (st.density_samples) st.density_error_mean = sum / st.density_samples;
  }
  return st;
}

std::vector<float> mass_densities(const World& world) {
  std::vector<float> rho = kernel_densities(world);
  const float rho0 = world.rest_kernel_density();
  for (size_t i = 0; i < rho.size(); ++i)
    rho[i] = world.materials()[world.material_index()[i]].density * rho[i] / rho0;
  return rho;
}

}  // namespace ooze
