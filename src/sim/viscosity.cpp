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
// Every pair's impulse is computed from the velocities at the start of the
// pass (Jacobi), once for both its particles, and summed in an order that does
// not depend on the thread count (pair_sweep.hpp). Jacobi can overshoot when the damping of
// a particle's pairs adds up past one (very viscous materials); a first pass
// sums each particle's damping factor F_i = sum_j dt (1 - q)(sigma + beta u)
// m_j / (m_i + m_j), and each pair's impulse is scaled by 1 / max(1, F_i, F_j).
// The scale is symmetric in i and j, so momentum stays conserved, and no
// particle's approach velocity is reversed: the limit of infinite viscosity is
// a locally rigid motion rather than an explosion. The first pass is skipped
// when a bound shows every F_i < 1 (thin fluids such as water).
//
// Both passes compute each pair once, for both its particles, eight candidates
// at a time (pair_sweep.hpp, simd.hpp); the plain
// scalar version is viscosity_reference.cpp, and a test holds the two to float
// rounding.
#include <algorithm>
#include <cmath>

#include "pair_kernels.hpp"
#include "pair_sweep.hpp"
#include "simd.hpp"
#include "world_state.hpp"

namespace ooze::detail {
namespace OOZE_ISA {

namespace {
constexpr size_t kGrain = 1024;
using simd::vfloat;
using simd::vint;

// The lanes' per-pair values of a materials x materials table (0 off the valid lanes).
vfloat gather_pair(const float* table, size_t row, const uint16_t* mat, uint32_t j, vint valid,
                   size_t nm) {
  vfloat v = simd::splat(0.0f);
  for (int k = 0; k < simd::kLanes; ++k)
    v[k] = valid[k] ? table[row * nm + mat[j + k]] : 0.0f;
  return v;
}
}  // namespace

void viscosity_impulses(const NeighbourPassInputs& in, PaddedParticles& padded, ScratchArena& arena,
                        VelocityChanges& out, float dt) {
  const size_t n = in.n();
  const float h = in.settings.h, inv_h = 1.0f / h, h2 = h * h;
  const size_t nm = in.nmat();
  // Positions padded far away: a padded lane is never within h.
  padded_copies(in.pool, {{&in.p.x, &padded.x, kPaddingPosition},
                          {&in.p.y, &padded.y, kPaddingPosition},
                          {&in.p.vx, &padded.vx, 0.0f},
                          {&in.p.vy, &padded.vy, 0.0f}});
  const float* x = padded.x.data();
  const float* y = padded.y.data();
  const float* vx = padded.vx.data();
  const float* vy = padded.vy.data();
  const uint16_t* mat = in.p.material.data();
  const float* pair_sigma = in.derived.pair_sigma.data();
  const float* pair_beta = in.derived.pair_beta.data();
  const std::vector<float> mass = material_masses(in.derived.mc);

  out.dvx.resize(n);
  out.dvy.resize(n);

  // Can any particle's damping reach 1? u <= 2 v_max for every pair.
  // Only the materials present count.
  // Per-chunk maxima and materials, combined after (max and or do not depend on order).
  constexpr size_t kScanGrain = 16384;
  const size_t scan_chunks = ThreadPool::chunk_count(0, n, kScanGrain);
  std::vector<float> chunk_v2(scan_chunks, 0.0f);
  std::vector<char> chunk_present(scan_chunks * nm, 0);
  in.pool.parallel_for(0, n, kScanGrain, [&](size_t begin, size_t end) {
    const size_t c = begin / kScanGrain;
    float m = 0;
    for (size_t i = begin; i < end; ++i)
      m = std::max(m, vx[i] * vx[i] + vy[i] * vy[i]);
    chunk_v2[c] = m;
    for (size_t i = begin; i < end; ++i)
      chunk_present[c * nm + mat[i]] = 1;
  });
  float v2 = 0;
  std::vector<char> present(nm, 0);
  for (size_t c = 0; c < scan_chunks; ++c) {
    v2 = std::max(v2, chunk_v2[c]);
    for (size_t m = 0; m < nm; ++m)
      present[m] |= chunk_present[c * nm + m];
  }
  const bool may_overshoot = viscosity_may_overshoot(in, dt, v2, present);

  const bool one_material = fill_padded_masses(in.p, in.derived.mc, in.pool, padded);
  const float* pmass = padded.mass.data();
  const vfloat zero = simd::splat(0.0f), one = simd::splat(1.0f);
  const vfloat h2v = simd::splat(h2), inv_hv = simd::splat(inv_h), dtv = simd::splat(dt);
  const vfloat half_dtv = simd::splat(0.5f * dt);
  const vfloat tiny = simd::splat(1e-12f);
  // The pair's sigma and beta for eight candidates.
  // One material: the same sigma and beta for every pair, loaded once (in the
  // loop, the compiler cannot prove the table unchanged and reloads it).
  const size_t m0 = n > 0 ? mat[0] : 0;
  const vfloat sigma_one = simd::splat(n > 0 ? pair_sigma[m0 * nm + m0] : 0.0f);
  const vfloat beta_one = simd::splat(n > 0 ? pair_beta[m0 * nm + m0] : 0.0f);
  auto pair_params = [=](auto one_material_flag, size_t mi, uint32_t j, vint valid, vfloat* sigma,
                         vfloat* beta) {
    if constexpr (decltype(one_material_flag)::value) {
      *sigma = sigma_one;
      *beta = beta_one;
    } else {
      *sigma = gather_pair(pair_sigma, mi, mat, j, valid, nm);
      *beta = gather_pair(pair_beta, mi, mat, j, valid, nm);
    }
  };

  // Pass 1: the damping factor F_i of each particle, each pair once: the two
  // particles of a pair get dt (1 - q)(sigma + beta u) times the other's mass share.
  // Padded: pass 2 loads it eight at a time. Only borrowed when needed.
  ScratchArena::Lease damping_lease(arena, may_overshoot ? 1 : 0, n + simd::kLanes);
  float* damping = may_overshoot ? damping_lease[0] : nullptr;
  if (may_overshoot) {
    std::fill(damping, damping + n + simd::kLanes, 0.0f);
    ScratchArena::Lease damping_below(arena, 1, n);  // the sweep's sums from the row below
    float* factor_below = damping_below[0];
    const PairSums<1> factors{{damping}, {factor_below}};
    with_flag(one_material, [&](auto one_material_flag) {
      sweep_pairs_once<1>(in.grid, in.pool, factors, [&](uint32_t i) {
        const size_t mi = mat[i];
        const vfloat mass_i = simd::splat(mass[mi]), xi = simd::splat(x[i]), yi = simd::splat(y[i]),
                     vxi = simd::splat(vx[i]), vyi = simd::splat(vy[i]);
        return [=](uint32_t j, vint valid, vfloat* to_i, vfloat* to_j) {
          const vfloat dx = simd::load(x + j) - xi, dy = simd::load(y + j) - yi;
          const vfloat r2 = dx * dx + dy * dy, r = simd::sqrt(r2);
          const vint on = valid & (r2 < h2v);
          const vfloat a = simd::select(on, one - r * inv_hv, zero);  // 0 beyond h
          const vfloat u = ((vxi - simd::load(vx + j)) * dx + (vyi - simd::load(vy + j)) * dy) /
                           simd::max(r, tiny);
          const vfloat inward = simd::max(u, zero);
          vfloat sigma, beta;
          pair_params(one_material_flag, mi, j, valid, &sigma, &beta);
          const vfloat f = dtv * a * (sigma + beta * inward);
          mass_shares<decltype(one_material_flag)::value>(f, mass_i, pmass, j, &to_i[0], &to_j[0]);
        };
      });
    });
    in.pool.parallel_for(0, n, 8 * kGrain, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i)
        damping[i] = 1.0f / std::max(1.0f, damping[i] + factor_below[i]);  // now 1 / max(1, F_i)
    });
  }

  // Pass 2: the (scaled) impulses, each pair once: -I m_j / (m_i + m_j) to i and
  // +I m_i / (m_i + m_j) to j along the unit vector from i to j.
  ScratchArena::Lease impulse_below(arena, 2, n);
  float* dvx_below = impulse_below[0];
  float* dvy_below = impulse_below[1];
  const PairSums<2> impulses{{out.dvx.data(), out.dvy.data()}, {dvx_below, dvy_below}};
  with_flag(one_material, [&](auto one_material_flag) {
    with_flag(may_overshoot, [&](auto may_overshoot_flag) {
      constexpr bool kOneMaterial = decltype(one_material_flag)::value;
      constexpr bool kMayOvershoot = decltype(may_overshoot_flag)::value;
      sweep_pairs_once<2>(in.grid, in.pool, impulses, [&](uint32_t i) {
        const size_t mi = mat[i];
        const vfloat mass_i = simd::splat(mass[mi]), xi = simd::splat(x[i]), yi = simd::splat(y[i]),
                     vxi = simd::splat(vx[i]), vyi = simd::splat(vy[i]);
        const vfloat limit_i = simd::splat(may_overshoot ? damping[i] : 1.0f);
        return [=](uint32_t j, vint valid, vfloat* to_i, vfloat* to_j) {
          const vfloat dx = simd::load(x + j) - xi, dy = simd::load(y + j) - yi;
          const vfloat r2 = dx * dx + dy * dy;
          const vfloat r = simd::max(simd::sqrt(r2), tiny);
          const vfloat inv_r = one / r;
          const vfloat nx = dx * inv_r, ny = dy * inv_r;
          // Alg. 5 line 5: radial velocity; the quadratic term only for approaching pairs.
          const vfloat u = (vxi - simd::load(vx + j)) * nx + (vyi - simd::load(vy + j)) * ny;
          const vfloat inward = simd::max(u, zero);
          const vint on = valid & (r2 < h2v);
          const vfloat a = simd::select(on, one - r * inv_hv, zero);  // 1 - q, 0 beyond h
          vfloat sigma, beta;
          pair_params(one_material_flag, mi, j, valid, &sigma, &beta);
          vfloat scale = one;
          if constexpr (kMayOvershoot)
            // 1 / max(1, F_i, F_j) as min(1 / max(1, F_i), 1 / max(1, F_j)): the
            // same float (1/x is correctly rounded and decreasing), without a division.
            scale = simd::min(limit_i, simd::load(damping + j));
          // Alg. 5 line 8: I = dt (1 - q)(sigma u + beta u^2) r_ij
          // One material: I/2 at once, the 1/2 folded into dt (a power of two, so
          // the same float as halving I after; a multiplication less per pair).
          const vfloat impulse =
              scale * (kOneMaterial ? half_dtv : dtv) * a * (sigma * u + beta * inward * inward);
          // line 9, mass-aware; half each for equal masses (the paper's I/2)
          opposite_pair_terms<kOneMaterial>(impulse, nx, ny, mass_i, pmass, j, to_i, to_j);
        };
      });
    });
  });
  float* dvx = out.dvx.data();
  float* dvy = out.dvy.data();
  in.pool.parallel_for(0, n, 8 * kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      dvx[i] += dvx_below[i];
      dvy[i] += dvy_below[i];
    }
  });
}

}  // namespace OOZE_ISA
}  // namespace ooze::detail
