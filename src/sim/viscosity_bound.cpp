// Whether a viscosity pass can overshoot (viscosity.cpp): the bound that lets
// thin fluids skip the damping pass, shared by the pass and its reference.
#include <algorithm>
#include <cmath>

#include "world_state.hpp"

namespace ooze::detail {

namespace {
// Bound on sum_j (1 - q) in a compressed fluid, as a multiple of its lattice value.
constexpr float kCompressionBound = 4.0f;
}  // namespace

// A particle's damping F_i = sum_j dt (1 - q)(sigma + beta u) m_j / (m_i + m_j)
// is below dt (sigma + beta u_max) sum_j (1 - q), with u <= 2 v_max for every
// pair and m_j / (m_i + m_j) < 1. Only the materials present count.
bool viscosity_may_overshoot(const NeighbourPassInputs& in, float dt, float max_speed_squared,
                             const std::vector<char>& present) {
  float sigma_max = 0, beta_max = 0;
  for (size_t m = 0; m < present.size(); ++m) {
    if (!present[m]) continue;
    sigma_max = std::max(sigma_max, in.derived.mc[m].sigma);
    beta_max = std::max(beta_max, in.derived.mc[m].beta);
  }
  const float kernel_sum = kCompressionBound * lattice_sum_linear(in.settings);
  return dt * (sigma_max + beta_max * 2.0f * std::sqrt(max_speed_squared)) * kernel_sum >= 1.0f;
}

}  // namespace ooze::detail
