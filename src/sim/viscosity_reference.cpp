// The plain scalar implementation of the viscosity impulses (Clavet et al.
// 2005 Algorithm 5), kept as the reference that the vectorised pass in
// viscosity.cpp is tested against (tests/reference_passes_test.cpp). Not used
// by the solver.
//
// Viscosity impulses, Clavet et al. 2005 Algorithm 5, in gather form.
//
// For each neighbour pair with radial velocity u = (v_i - v_j) . r_ij the pair
// impulse is I = dt (1 - q) (sigma u + beta u^2) r_ij (Alg. 5 line 8). The paper
// applies it only to approaching pairs (u > 0). We keep that for the quadratic
// term, which damps impacts, but apply the linear term to separating pairs too:
// with it on approaching pairs only, a hundredfold viscosity hardly slows a
// spreading drop (a spreading drop is mostly separation), and honey spreads
// like water (docs/MODEL.md section 5 has the measurements).
// The paper gives I/2 to each particle; with masses it is split in inverse
// proportion to mass, v_i -= I m_j / (m_i + m_j), v_j += I m_i / (m_i + m_j),
// so momentum is conserved (MODEL.md section 4).
//
// Every particle gathers the impulses of all its pairs from the velocities at
// the start of the pass (Jacobi), which is order-independent and so
// deterministic for any thread count. Jacobi can overshoot when the damping of
// a particle's pairs adds up past one (very viscous materials); a first pass
// sums each particle's damping factor F_i = sum_j dt (1 - q)(sigma + beta u)
// m_j / (m_i + m_j), and each pair's impulse is scaled by 1 / max(1, F_i, F_j).
// The scale is symmetric in i and j, so momentum stays conserved, and no
// particle's approach velocity is reversed: the limit of infinite viscosity is
// a locally rigid motion rather than an explosion. The first pass is skipped
// when a bound shows every F_i < 1 (thin fluids such as water).
#include <algorithm>
#include <cmath>

#include "world_state.hpp"

namespace ooze::detail {

namespace {
constexpr size_t kGrain = 1024;
}  // namespace

void viscosity_impulses_reference(const NeighbourPassInputs& in, VelocityChanges& out, float dt) {
  const size_t n = in.n();
  const float h = in.settings.h, inv_h = 1.0f / h, h2 = h * h;
  const size_t nm = in.nmat();
  const float* x = in.p.x.data();
  const float* y = in.p.y.data();
  const float* vx = in.p.vx.data();
  const float* vy = in.p.vy.data();
  const uint16_t* mat = in.p.material.data();
  const float* pair_sigma = in.derived.pair_sigma.data();
  const float* pair_beta = in.derived.pair_beta.data();
  const std::vector<float> mass = material_masses(in.derived.mc);
  std::vector<float> damping(n);
  out.dvx.resize(n);
  out.dvy.resize(n);

  // Can any particle's damping reach 1? u <= 2 v_max for every pair.
  // Only the materials present count.
  float v2 = 0;
  std::vector<char> present(nm, 0);
  for (size_t i = 0; i < n; ++i) {
    v2 = std::max(v2, vx[i] * vx[i] + vy[i] * vy[i]);
    present[mat[i]] = 1;
  }
  const bool may_overshoot = viscosity_may_overshoot(in, dt, v2, present);

  // Pass 1: the damping factor F_i of each particle.
  if (may_overshoot) {
    in.pool.parallel_for(0, n, kGrain, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const size_t mi = mat[i];
        const float mass_i = mass[mi], xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i];
        float f = 0;
        for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
          for (uint32_t j = b; j < e; ++j) {
            const float dx = x[j] - xi, dy = y[j] - yi, r2 = dx * dx + dy * dy;
            const float r = std::sqrt(r2);
            const float a = std::max(0.0f, 1.0f - r * inv_h);  // 0 beyond h
            const float u = ((vxi - vx[j]) * dx + (vyi - vy[j]) * dy) / (r > 1e-12f ? r : 1e-12f);
            const float inward = u > 0.0f ? u : 0.0f;
            const size_t pair = mi * nm + mat[j];
            const float on = ((r2 < h2) & (j != i)) ? 1.0f : 0.0f;
            f += on * dt * a * (pair_sigma[pair] + pair_beta[pair] * inward) * mass[mat[j]] /
                 (mass_i + mass[mat[j]]);
          }
        });
        damping[i] = f;
      }
    });
  }

  // Pass 2: gather the (scaled) impulses.
  in.pool.parallel_for(0, n, kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const size_t mi = mat[i];
      const float mass_i = mass[mi], xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i];
      const float damping_i = may_overshoot ? damping[i] : 0.0f;
      float dvxi = 0, dvyi = 0;
      for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
        for (uint32_t j = b; j < e; ++j) {
          const float dx = x[j] - xi, dy = y[j] - yi, r2 = dx * dx + dy * dy;
          const float r = std::max(std::sqrt(r2), 1e-12f);
          const float nx = dx / r, ny = dy / r;
          // Alg. 5 line 5: radial velocity; the quadratic term only for approaching pairs.
          const float u = (vxi - vx[j]) * nx + (vyi - vy[j]) * ny;
          const float inward = u > 0.0f ? u : 0.0f;
          const float a = (r2 < h2) ? 1.0f - r * inv_h : 0.0f;  // 1 - q, 0 beyond h
          const size_t mj = mat[j];
          const size_t pair = mi * nm + mj;
          const float scale = may_overshoot ? 1.0f / std::max({1.0f, damping_i, damping[j]}) : 1.0f;
          // Alg. 5 line 8: I = dt (1 - q)(sigma u + beta u^2) r_ij
          const float impulse =
              scale * dt * a * (pair_sigma[pair] * u + pair_beta[pair] * inward * inward);
          const float share = impulse * mass[mj] / (mass_i + mass[mj]);  // line 9, mass-aware
          // j == i has dx = dy = 0, so it adds nothing.
          dvxi -= share * nx;
          dvyi -= share * ny;
        }
      });
      out.dvx[i] = dvxi;
      out.dvy[i] = dvyi;
    }
  });
}

}  // namespace ooze::detail
