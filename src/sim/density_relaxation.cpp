// Double density relaxation, Clavet et al. 2005 Algorithm 2, mass-aware.
//
// Pass 1 computes, for each particle, the density rho_i = sum_j (1 - q)^2 and the
// near-density rho_near_i = sum_j (1 - q)^3 (Alg. 2 lines 5-9), then the pressure
// P_i = k (rho_i - rho0) and near-pressure P_near_i = k_near rho_near_i (lines 11-12).
//
// Pass 2 moves each particle by the displacements of all its pairs. In the
// paper, particle i pushes every neighbour j by D = dt^2 (P_i (1 - q) + P_near_i
// (1 - q)^2) r_ij, half to each side (lines 18-20); summed over both particles of
// a pair this is D_ij = dt^2 ((P_i + P_j)(1 - q) + (P_near_i + P_near_j)(1 - q)^2),
// which each particle of one material takes half of. Where materials mix each
// particle's pressures are weighted by its pressure mass M_i
// (relaxation_pressure_mass), the pair's term is the impulse
// J_ij = dt^2 / 2 ((M_i P_i + M_j P_j)(1 - q) + (M_i P_near_i + M_j P_near_j)(1 - q)^2),
// and each particle moves by it over its own mass: the pressure is continuous
// across an interface, and a light particle among heavy ones feels Archimedes'
// force (MODEL.md section 4); with RelaxationPolicy::pressure_masses off D_ij
// is split in inverse proportion to mass instead, x_i -= D_ij m_j / (m_i + m_j).
// Each particle gathers from the state at the start of the pass (Jacobi), so the result does not
// depend on the order or thread count.
//
// A net attraction (D_ij < 0) is scaled by the pair's attraction factor, the
// materials' surface tension; with AttractionLaw::kPressure the tension is in
// each particle's pressure instead (relaxation_pressure) and the factor is 1. Between materials
// whose cohesion is below 1 a fixed pair repulsion takes back the shortfall of the pull at rest, so
// immiscible fluids keep an interface (MODEL.md section 4, "Cohesion between
// materials"); with RelaxationPolicy::cohesion_repulsion off the factor is
// cohesion x tension instead.
//
// Iterations and normalisation (RelaxationPolicy, MODEL.md section 9). The
// relaxation's displacement grows as dt^2 times the pressure, so past a
// substep length set by the pressure wave speed a pass overshoots and the
// fluid blows up. A normalised pass scales each particle's pressure by
// 1 / relaxation_softening(dt^2 kappa_i) (pressure_response), after the
// denominator of position-based fluids: where the paper's pass is stable it is
// the paper's pass, and beyond that each pass moves the density at most the way
// to rest. Later iterations of a
// substep apply only the change of the pressures since the earlier ones
// (applied_pressure), so the iterations converge to the relaxation with the
// pressures of the positions they end with (backward Euler); with
// RelaxationPolicy::chebyshev each increment is extrapolated by Chebyshev's
// semi-iterative method, which converges there in fewer iterations (MODEL.md
// section 9, item 9). One iteration without normalisation is exactly the
// paper's pass.
//
// Both passes compute each pair once, for both its particles, eight candidates
// at a time (pair_sweep.hpp, simd.hpp); the plain
// scalar version is density_relaxation_reference.cpp, and a test holds the two
// to float rounding. A world of one material takes a path without the
// per-pair table lookups.
#include <algorithm>
#include <cmath>
#include <type_traits>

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

// The weight of iteration k of Chebyshev's semi-iterative method for a
// fixed-point iteration whose spectral radius is rho (Wang 2015, "A Chebyshev
// semi-iterative approach for accelerating projective and position-based
// dynamics"):
// omega_0 = 1, omega_1 = 2 / (2 - rho^2), omega_k = 4 / (4 - rho^2 omega_(k-1)).
float chebyshev_weight(float rho, int iteration) {
  float omega = 1.0f;
  for (int k = 1; k <= iteration; ++k)
    omega = k == 1 ? 2.0f / (2.0f - rho * rho) : 4.0f / (4.0f - rho * rho * omega);
  return omega;
}

// How a pair's term is shared between its particles (MODEL.md section 4): half
// each for one material (the paper's); where materials mix, as an impulse of
// the pressure-mass-weighted pressures over each particle's own mass, or with
// RelaxationPolicy::pressure_masses off split in inverse proportion to mass.
enum class PairMassLaw { kOneMaterial, kMassSplit, kPressureMasses };

template <class F>
void with_mass_law(PairMassLaw law, F&& f) {
  using L = PairMassLaw;
  switch (law) {
    case L::kOneMaterial:
      return f(std::integral_constant<L, L::kOneMaterial>{});
    case L::kMassSplit:
      return f(std::integral_constant<L, L::kMassSplit>{});
    case L::kPressureMasses:
      return f(std::integral_constant<L, L::kPressureMasses>{});
  }
}

// The pressures a pass applies (Alg. 2 lines 11-12, and the iterations and
// normalisation above), from particle i's density and near-density.
struct PassPressures {
  const RelaxationPolicy& policy;
  int iteration;
  float dt2, inv_h;
  float* applied;
  float* applied_near;
  float* last;  // the last iteration's increments, with policy.chebyshev
  float* last_near;
  float* strength;  // each particle's scale in the first iteration

  void operator()(size_t i, const MaterialConstants& m, float rho_i, float rho_near_i,
                  float* pressure, float* pressure_near) const {
    float p = relaxation_pressure(m, rho_i);  // Alg. 2 line 11
    float p_near = m.k_near * rho_near_i;     // Alg. 2 line 12
    if (policy.iterations > 1 || policy.normalised) {
      const float scale =
          policy.normalised
              ? 1.0f / relaxation_softening(dt2 * pressure_response(m, rho_i, rho_near_i, inv_h))
              : 1.0f;
      if (iteration == 0) {
        applied[i] = applied_near[i] = 0.0f;
        strength[i] = scale;
      }
      p = (p - applied[i]) * scale;
      p_near = (p_near - applied_near[i]) * scale;
      if (policy.chebyshev) {
        // The slowest error of the iterations, the part of the pressure not
        // yet applied, shrinks by 1 - scale an iteration: the spectral radius.
        if (iteration == 0) last[i] = last_near[i] = 0.0f;
        const float omega = chebyshev_weight(1.0f - scale, iteration);
        p = omega * p + (omega - 1.0f) * last[i];
        p_near = omega * p_near + (omega - 1.0f) * last_near[i];
        last[i] = p;
        last_near[i] = p_near;
      }
      applied[i] += p;
      applied_near[i] += p_near;
    }
    *pressure = p;
    *pressure_near = p_near;
  }
};

}  // namespace

void relaxation_displacements(const NeighbourPassInputs& in, BodyBoundary& boundary,
                              RelaxationScratch& scratch, PaddedParticles& padded,
                              ScratchArena& arena, PositionCorrections& out, float dt,
                              int iteration) {
  const size_t n = in.n();
  const float h = in.settings.h, inv_h = 1.0f / h, h2 = h * h;
  const float dt2 = dt * dt;
  const size_t nm = in.nmat();
  // Far-away padding: a padded lane is never within h of anything.
  padded_copies(in.pool,
                {{&in.p.x, &padded.x, kPaddingPosition}, {&in.p.y, &padded.y, kPaddingPosition}});
  const float* x = padded.x.data();
  const float* y = padded.y.data();
  const uint16_t* mat = in.p.material.data();
  const uint32_t* id = in.p.id.data();
  // Padded with zeros: the displacement pass loads them eight at a time.
  scratch.pressure.resize(n + simd::kLanes);
  scratch.pressure_near.resize(n + simd::kLanes);
  std::fill(scratch.pressure.begin() + n, scratch.pressure.end(), 0.0f);
  std::fill(scratch.pressure_near.begin() + n, scratch.pressure_near.end(), 0.0f);
  out.disp_x.resize(n);
  out.disp_y.resize(n);
  const bool near_bodies = !boundary.empty();
  const bool mirror_walls = in.settings.mirror_walls;
  float* pressure = scratch.pressure.data();
  float* pressure_near = scratch.pressure_near.data();
  const RelaxationPolicy& policy = in.settings.relaxation;
  const bool iterative = policy.iterations > 1 || policy.normalised;
  scratch.applied_pressure.resize(iterative ? n : 0);
  scratch.applied_pressure_near.resize(iterative ? n : 0);
  scratch.last_increment.resize(iterative && policy.chebyshev ? n : 0);
  scratch.last_increment_near.resize(iterative && policy.chebyshev ? n : 0);
  // An iterative or normalised pass writes each particle's strength below;
  // the paper's pass applies its pressures whole.
  if (iterative)
    scratch.strength.resize(n);
  else if (iteration == 0)
    scratch.strength.assign(n, 1.0f);
  const PassPressures pass_pressures{policy,
                                     iteration,
                                     dt2,
                                     inv_h,
                                     scratch.applied_pressure.data(),
                                     scratch.applied_pressure_near.data(),
                                     scratch.last_increment.data(),
                                     scratch.last_increment_near.data(),
                                     scratch.strength.data()};

  const std::vector<float> mass = material_masses(in.derived.mc);
  const float* attraction = in.derived.pair_attraction.data();
  const bool one_material = fill_padded_masses(in.p, in.derived.mc, in.pool, padded);
  const PairMassLaw law = one_material             ? PairMassLaw::kOneMaterial
                          : policy.pressure_masses ? PairMassLaw::kPressureMasses
                                                   : PairMassLaw::kMassSplit;
  const bool with_forces = law == PairMassLaw::kPressureMasses;
  const float* pmass = padded.mass.data();
  const vfloat h2v = simd::splat(h2), inv_hv = simd::splat(inv_h), one = simd::splat(1.0f);
  const vfloat zero = simd::splat(0.0f);
  const float coincident = kCoincidentFraction * h;
  const vfloat coincident_v = simd::splat(coincident);
  // With several materials each particle's pressures act with its pressure
  // mass (pressure_mass below), padded with zeros for the eight-wide loads.
  scratch.pressure_force.resize(with_forces ? n + simd::kLanes : 0);
  scratch.pressure_force_near.resize(with_forces ? n + simd::kLanes : 0);
  float* force = scratch.pressure_force.data();
  float* force_near = scratch.pressure_force_near.data();
  // The cohesion's fixed repulsion acts once a substep, not again with each
  // iteration's pressure increments.
  const bool with_cohesion_repulsion =
      in.derived.any_cohesion_shortfall && iteration == 0 && !one_material;
  RestPairPressures& rest = scratch.rest_pair_pressures;
  if (with_cohesion_repulsion)
    rest_pair_pressures(in.derived, policy, dt2, inv_h, n, simd::kLanes, &rest);

  with_mass_law(law, [&](auto law_constant) {
    constexpr bool kForces = decltype(law_constant)::value == PairMassLaw::kPressureMasses;
    // Pass 1: density and near-density, each pair once. Both particles of a
    // pair get the same (1 - q)^2 and (1 - q)^3 (Alg. 2 lines 8-9); they are
    // summed into pressure and pressure_near, which hold the densities until
    // the pressures replace them below. With pressure masses three more
    // sums give each particle's pressure mass: sum_j (1 - q)^2 / m_j and the
    // vector sum_j (1 - q) r_ij_hat, the density's gradient.
    constexpr int K = kForces ? 5 : 2;
    ScratchArena::Lease below(arena, K, n);  // the sweep's sums from the row below
    ScratchArena::Lease mass_sums(arena, K - 2, n);
    PairSums<K> densities;
    for (int k = 0; k < K; ++k) {
      densities.row[k] = k == 0 ? pressure : k == 1 ? pressure_near : mass_sums[k - 2];
      densities.below[k] = below[k];
    }
    sweep_pairs_once<K>(in.grid, in.pool, densities, [&](uint32_t i) {
      const vfloat xi = simd::splat(x[i]), yi = simd::splat(y[i]);
      const vfloat inv_mass_i = simd::splat(1.0f / mass[mat[i]]);
      return [=](uint32_t j, vint valid, vfloat* to_i, vfloat* to_j) {
        const vfloat dx = simd::load(x + j) - xi, dy = simd::load(y + j) - yi;
        const vfloat r2 = dx * dx + dy * dy;
        const vint on = valid & (r2 < h2v);
        const vfloat r = simd::sqrt(r2);
        const vfloat a = simd::select(on, one - r * inv_hv, zero);  // 1 - q
        const vfloat a2 = a * a;
        to_i[0] = to_j[0] = a2;      // Alg. 2 line 8
        to_i[1] = to_j[1] = a2 * a;  // Alg. 2 line 9
        if constexpr (kForces) {
          to_i[2] = a2 / simd::load(pmass + j);
          to_j[2] = a2 * inv_mass_i;
          const vfloat a_over_r = a / simd::max(r, coincident_v);
          to_i[3] = a_over_r * dx;
          to_j[3] = -to_i[3];
          to_i[4] = a_over_r * dy;
          to_j[4] = -to_i[4];
        }
      };
    });
    in.pool.parallel_for(0, n, kGrain, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        float rho_i = pressure[i] + below[0][i];
        float rho_near_i = pressure_near[i] + below[1][i];
        float pressure_mass = 0;
        if constexpr (kForces) {
          const float gx = mass_sums[1][i] + below[3][i], gy = mass_sums[2][i] + below[4][i];
          pressure_mass = relaxation_pressure_mass(
              mass[mat[i]], rho_i, mass_sums[0][i] + below[2][i], gx * gx + gy * gy);
        }
        // What the neighbourhood counts besides particles (body_boundary.cpp,
        // wall_images.cpp): the body's side of it, then the walls' images.
        if (near_bodies) add_body_boundary_density(in, boundary, i, &rho_i, &rho_near_i);
        if (mirror_walls && near_a_wall(in.settings, x[i], y[i]))
          add_wall_images_eight_lanes(in, i, x, y, &rho_i, &rho_near_i);
        pass_pressures(i, in.derived.mc[mat[i]], rho_i, rho_near_i, &pressure[i],
                       &pressure_near[i]);
        if constexpr (kForces) {
          force[i] = pressure_mass * pressure[i];
          force_near[i] = pressure_mass * pressure_near[i];
        }
        if (with_cohesion_repulsion) {
          const float weight = kForces ? pressure_mass : 1.0f;
          rest.force[i] = weight * rest.pressure[mat[i]];
          rest.force_near[i] = weight * rest.pressure_near[mat[i]];
        }
      }
    });
  });
  if (with_forces) {
    std::fill(scratch.pressure_force.begin() + n, scratch.pressure_force.end(), 0.0f);
    std::fill(scratch.pressure_force_near.begin() + n, scratch.pressure_force_near.end(), 0.0f);
  }

  // Pass 2: the displacements, each pair once.
  const vfloat half_dt2v = simd::splat(0.5f * dt2);
  const vfloat uniform_attraction = simd::splat(n > 0 ? attraction[mat[0] * nm + mat[0]] : 1.0f);
  ScratchArena::Lease displacement_below(arena, 2, n);
  float* dx_below = displacement_below[0];
  float* dy_below = displacement_below[1];
  const PairSums<2> displacements{{out.disp_x.data(), out.disp_y.data()}, {dx_below, dy_below}};
  const vfloat dt2v = simd::splat(dt2);
  with_mass_law(law, [&](auto law_constant) {
    constexpr PairMassLaw kLaw = decltype(law_constant)::value;
    constexpr bool kOneMaterial = kLaw == PairMassLaw::kOneMaterial;
    constexpr bool kForces = kLaw == PairMassLaw::kPressureMasses;
    // With pressure masses the pressures times the pressure masses, so that
    // the pair's term is an impulse, which each particle takes over its own
    // mass; otherwise the pressures as the paper has them.
    const float* p = kForces ? force : pressure;
    const float* p_near = kForces ? force_near : pressure_near;
    // Each particle's rest pressures for the cohesion's repulsion (padded).
    const float* rest_force = with_cohesion_repulsion ? rest.force.data() : pressure;
    const float* rest_force_near = with_cohesion_repulsion ? rest.force_near.data() : pressure_near;
    const float* shortfall = in.derived.pair_cohesion_shortfall.data();
    sweep_pairs_once<2>(in.grid, in.pool, displacements, [&](uint32_t i) {
      const size_t mi = mat[i];
      const vfloat xi = simd::splat(x[i]), yi = simd::splat(y[i]);
      const vfloat p_i = simd::splat(p[i]), p_near_i = simd::splat(p_near[i]);
      const vfloat mass_i = simd::splat(mass[mi]), inv_mass_i = simd::splat(1.0f / mass[mi]);
      const vfloat rest_i = simd::splat(rest_force[i]),
                   rest_near_i = simd::splat(rest_force_near[i]);
      return [=](uint32_t j, vint valid, vfloat* to_i, vfloat* to_j) {
        const vfloat dx = simd::load(x + j) - xi, dy = simd::load(y + j) - yi;
        const vfloat r2 = dx * dx + dy * dy;
        const vfloat r = simd::sqrt(r2);
        const vint on = valid & (r2 < h2v);
        const vfloat inv_r = one / simd::max(r, coincident_v);
        const vfloat a = simd::select(on, one - r * inv_hv, zero);  // 1 - q, 0 beyond h
        // Alg. 2 line 18, both particles' pressures: D_ij, of which each
        // particle of one material gets half (the 1/2 folded into dt^2: a
        // power of two, so the same float as halving D after). With pressure
        // masses the same half sum of the weighted pressures is the pair's
        // impulse J_ij.
        vfloat d = (kLaw == PairMassLaw::kMassSplit ? dt2v : half_dt2v) *
                   ((p_i + simd::load(p + j)) * a + (p_near_i + simd::load(p_near + j)) * a * a);
        vfloat attract = uniform_attraction, cohesion_shortfall = zero;
        if constexpr (!kOneMaterial) {
          for (int k = 0; k < simd::kLanes; ++k) {
            if (!valid[k]) continue;  // past the range: mat has no entry there
            const size_t pair = mi * nm + mat[j + k];
            attract[k] = attraction[pair];
            cohesion_shortfall[k] = shortfall[pair];
          }
        }
        d = simd::select(d < zero, d * attract, d);
        if constexpr (!kOneMaterial) {
          // The cohesion's fixed repulsion (world_state.hpp, cohesion_repulsion).
          if (with_cohesion_repulsion) {
            const vfloat rest_d = (kLaw == PairMassLaw::kMassSplit ? dt2v : half_dt2v) *
                                  ((rest_i + simd::load(rest_force + j)) * a +
                                   (rest_near_i + simd::load(rest_force_near + j)) * a * a);
            d += cohesion_shortfall * simd::max(zero, zero - rest_d);
          }
        }
        // The unit vector from i to j; particles on top of each other (rare)
        // get a fixed direction for the pair instead.
        vfloat ux = dx * inv_r, uy = dy * inv_r;
        if (simd::any(on & (r < coincident_v))) {
          for (int k = 0; k < simd::kLanes; ++k) {
            if (!on[k] || r[k] >= coincident) continue;
            const Vec2 u = coincident_direction(id[i], id[j + k]);
            ux[k] = u.x;
            uy[k] = u.y;
          }
        }
        // lines 19-20: half each for one material (the paper's D/2), split by
        // mass, or with pressure masses the impulse over each particle's own mass
        if constexpr (kForces)
          opposite_terms(d * inv_mass_i, d / simd::load(pmass + j), ux, uy, to_i, to_j);
        else
          opposite_pair_terms<kOneMaterial>(d, ux, uy, mass_i, pmass, j, to_i, to_j);
      };
    });
  });
  float* disp_x = out.disp_x.data();
  float* disp_y = out.disp_y.data();
  const PassPressureArrays pressure_arrays{pressure,
                                           pressure_near,
                                           with_forces ? force : nullptr,
                                           with_forces ? force_near : nullptr,
                                           with_cohesion_repulsion ? &rest : nullptr,
                                           scratch.strength.data()};
  in.pool.parallel_for(0, n, kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      float dx_sum = disp_x[i] + dx_below[i], dy_sum = disp_y[i] + dy_below[i];
      if (near_bodies)
        add_body_boundary_displacement(in, boundary, i, pressure_arrays, dt2, &dx_sum, &dy_sum);
      if (mirror_walls && near_a_wall(in.settings, x[i], y[i])) {
        const Vec2 wall = wall_image_push_eight_lanes(in, i, x, y, pressure_arrays, dt2,
                                                      law == PairMassLaw::kOneMaterial);
        dx_sum += wall.x;
        dy_sum += wall.y;
      }
      disp_x[i] = dx_sum;
      disp_y[i] = dy_sum;
    }
  });
  if (boundary.uses_ghosts) ghost_reactions(in, boundary.ghosts, pressure_arrays, dt2, dt);
}

}  // namespace OOZE_ISA
}  // namespace ooze::detail
