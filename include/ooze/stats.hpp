// Measurements of a World for reports, CSV statistics and tests.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ooze/world.hpp"

namespace ooze {

struct MaterialStats {
  int index = 0;
  std::string name;
  float density = 0;  // kg/m^3
  size_t count = 0;
  Vec2 center_of_mass;  // (0, 0) when count == 0
  Vec2 min, max;        // bounding box of the particles
};

struct WorldStats {
  size_t particles = 0;
  double kinetic_energy = 0;  // J per metre of depth: sum of m v^2 / 2
  Vec2 momentum;              // sum of m v
  Vec2 center_of_mass;
  float max_speed = 0;
  size_t nan_count = 0;      // particles with a non-finite position or velocity
  size_t outside_count = 0;  // particles outside the domain
  // |rho - rho0| / rho0 over particles with a full neighbourhood: at least 80%
  // of the rest neighbour count and at least h from every wall.
  double density_error_mean = 0;
  double density_error_max = 0;
  size_t density_samples = 0;
  std::vector<MaterialStats> materials;
};

// Statistics of the world; per-material entries for the given material indices
// (all materials when empty).
WorldStats compute_stats(const World& world, const std::vector<int>& materials = {});

// The density rho_i = sum_j (1 - r_ij/h)^2 (Clavet Alg. 2) of every particle,
// in the world's current particle order, found by brute force over a fresh grid.
std::vector<float> kernel_densities(const World& world,
                                    std::vector<int>* neighbour_counts = nullptr);

// Each particle's density in kg/m^3: its material's density scaled by
// rho_i / rho0, in the world's current particle order (what the exports write).
std::vector<float> mass_densities(const World& world);

}  // namespace ooze
