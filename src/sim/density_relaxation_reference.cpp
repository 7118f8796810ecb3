// The plain scalar implementation of double density relaxation's displacements
// (Clavet et al. 2005 Algorithm 2, mass-aware), kept as the reference that the
// vectorised pass in density_relaxation.cpp is tested against
// (tests/reference_passes_test.cpp), for the first iteration of a substep.
// Not used by the solver.
//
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
// and each particle moves by it over its own mass (MODEL.md section 4); with
// RelaxationPolicy::pressure_masses off, D_ij is split in inverse proportion
// to mass, x_i -= D_ij m_j / (m_i + m_j). Each
// particle gathers from the state at the start of the pass (Jacobi), so the
// result does not depend on the order or thread count.
//
// A net attraction (D_ij < 0) is scaled by the pair's attraction factor: the
// material's surface tension, and between different materials their cohesion,
// so immiscible fluids keep an interface (MODEL.md section 4).
#include <cmath>

#include "world_state.hpp"

namespace ooze::detail {

namespace {
constexpr size_t kGrain = 1024;
}

void relaxation_displacements_reference(const NeighbourPassInputs& in, BodyBoundary& boundary,
                                        RelaxationScratch& scratch, PositionCorrections& out,
                                        float dt) {
  const size_t n = in.n();
  const float h = in.settings.h, inv_h = 1.0f / h, h2 = h * h;
  const float dt2 = dt * dt;
  const size_t nm = in.nmat();
  const float* x = in.p.x.data();
  const float* y = in.p.y.data();
  const uint16_t* mat = in.p.material.data();
  const uint32_t* id = in.p.id.data();
  scratch.pressure.resize(n);
  scratch.pressure_near.resize(n);
  scratch.pressure_force.resize(n);
  scratch.pressure_force_near.resize(n);
  scratch.strength.resize(n);
  float* pressure = scratch.pressure.data();
  float* pressure_near = scratch.pressure_near.data();
  float* force = scratch.pressure_force.data();
  float* force_near = scratch.pressure_force_near.data();
  out.disp_x.resize(n);
  out.disp_y.resize(n);
  const bool near_bodies = !boundary.empty();
  const bool mirror_walls = in.settings.mirror_walls;

  const std::vector<float> mass = material_masses(in.derived.mc);
  const float* attraction = in.derived.pair_attraction.data();
  const float coincident = kCoincidentFraction * h;
  bool one_material = true;
  for (size_t i = 1; i < n; ++i)
    one_material = one_material && mat[i] == mat[0];
  const bool with_forces = !one_material && in.settings.relaxation.pressure_masses;
  // The cohesion's fixed repulsion between materials (world_state.hpp).
  const bool with_cohesion_repulsion = in.derived.any_cohesion_shortfall && !one_material;
  RestPairPressures& rest = scratch.rest_pair_pressures;
  if (with_cohesion_repulsion)
    rest_pair_pressures(in.derived, in.settings.relaxation, dt2, inv_h, n, 0, &rest);
  const auto pair_cohesion_repulsion = [&](size_t i, size_t j, float a, float scale) {
    const size_t mi = mat[i], mj = mat[j];
    const float w = in.derived.pair_cohesion_shortfall[mi * nm + mj];
    if (!with_cohesion_repulsion || w == 0.0f) return 0.0f;
    return cohesion_repulsion(w, scale * rest.pair_term(i, j, a));
  };

  in.pool.parallel_for(0, n, kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const float xi = x[i], yi = y[i];
      float rho = 0, rho_near = 0, weighted_density = 0, gx = 0, gy = 0;
      for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
        for (uint32_t j = b; j < e; ++j) {
          const float dx = x[j] - xi, dy = y[j] - yi, r2 = dx * dx + dy * dy;
          const float r = std::sqrt(r2);
          const float a = (r2 < h2 && j != i) ? 1.0f - r * inv_h : 0.0f;  // 1 - q
          rho += a * a;                                                   // Alg. 2 line 8
          rho_near += a * a * a;                                          // Alg. 2 line 9
          weighted_density += a * a / mass[mat[j]];
          const float a_over_r = a / (r > coincident ? r : coincident);
          gx += a_over_r * dx;
          gy += a_over_r * dy;
        }
      });
      const float pressure_mass =
          relaxation_pressure_mass(mass[mat[i]], rho, weighted_density, gx * gx + gy * gy);
      if (near_bodies || mirror_walls) add_boundary_density(in, boundary, i, x, y, &rho, &rho_near);
      const MaterialConstants& m = in.derived.mc[mat[i]];
      // The first iteration's normalisation (RelaxationPolicy)
      const float scale =
          in.settings.relaxation.normalised
              ? 1.0f / relaxation_softening(dt2 * pressure_response(m, rho, rho_near, inv_h))
              : 1.0f;
      scratch.strength[i] = scale;
      pressure[i] = relaxation_pressure(m, rho) * scale;  // Alg. 2 line 11
      pressure_near[i] = m.k_near * rho_near * scale;     // Alg. 2 line 12
      force[i] = pressure_mass * pressure[i];
      force_near[i] = pressure_mass * pressure_near[i];
      if (with_cohesion_repulsion) {
        const float weight = with_forces ? pressure_mass : 1.0f;
        rest.force[i] = weight * rest.pressure[mat[i]];
        rest.force_near[i] = weight * rest.pressure_near[mat[i]];
      }
    }
  });

  float* disp_x = out.disp_x.data();
  float* disp_y = out.disp_y.data();
  const auto pressure_arrays = [&]() -> PassPressureArrays {
    return {pressure,
            pressure_near,
            with_forces ? force : nullptr,
            with_forces ? force_near : nullptr,
            with_cohesion_repulsion ? &rest : nullptr,
            scratch.strength.data()};
  };
  in.pool.parallel_for(0, n, kGrain, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const size_t mi = mat[i];
      const float mass_i = mass[mi], xi = x[i], yi = y[i];
      const float p_i = pressure[i], p_near_i = pressure_near[i];
      const float f_i = force[i], f_near_i = force_near[i];
      float dx_sum = 0, dy_sum = 0;
      int coincident_pairs = 0;
      // D_ij for one pair, given its direction (ux, uy) and 1 - q.
      auto share = [&](uint32_t j, float a) {
        const size_t mj = mat[j];
        const float attract = attraction[mi * nm + mj];
        if (!with_forces) {
          // Alg. 2 line 18, both particles' pressures: D_ij
          float d = dt2 * ((p_i + pressure[j]) * a + (p_near_i + pressure_near[j]) * a * a);
          d = (d < 0 ? d * attract : d) + pair_cohesion_repulsion(i, j, a, dt2);
          return d * mass[mj] / (mass_i + mass[mj]);  // lines 19-20, split by mass
        }
        // Alg. 2 line 18 with pressure masses: the pair's impulse J_ij
        float d = 0.5f * dt2 * ((f_i + force[j]) * a + (f_near_i + force_near[j]) * a * a);
        d = (d < 0 ? d * attract : d) + pair_cohesion_repulsion(i, j, a, 0.5f * dt2);
        return d / mass_i;  // lines 19-20: over the particle's own mass
      };
      for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
        for (uint32_t j = b; j < e; ++j) {
          const float dx = x[j] - xi, dy = y[j] - yi, r2 = dx * dx + dy * dy;
          const float r = std::sqrt(r2);
          const float inv_r = 1.0f / (r > coincident ? r : coincident);
          const float a = ((r2 < h2) & (j != i)) ? 1.0f - r * inv_h : 0.0f;  // 1 - q, 0 beyond h
          const float d = share(j, a);
          dx_sum -= d * dx * inv_r;
          dy_sum -= d * dy * inv_r;
          coincident_pairs += (r < coincident) & (j != i);
        }
      });
      if (coincident_pairs > 0) {
        // Rare: particles on top of each other get a fixed pair direction.
        for_each_candidate_range(in.grid, i, [&](uint32_t b, uint32_t e) {
          for (uint32_t j = b; j < e; ++j) {
            const float dx = x[j] - xi, dy = y[j] - yi, r = std::sqrt(dx * dx + dy * dy);
            if (r >= coincident || j == i) continue;
            const Vec2 u = coincident_direction(id[i], id[j]);
            const float d = share(j, 1.0f - r * inv_h);
            dx_sum -= d * u.x - d * dx / coincident;  // replaces the main loop's term
            dy_sum -= d * u.y - d * dy / coincident;
          }
        });
      }
      // The body boundary is shared with the passes, not compared; the wall
      // images are the scalar loops, against the passes' eight-lane ones.
      add_boundary_displacement(in, boundary, i, x, y, pressure_arrays(), dt2, &dx_sum, &dy_sum);
      disp_x[i] = dx_sum;
      disp_y[i] = dy_sum;
    }
  });
  if (boundary.uses_ghosts) ghost_reactions(in, boundary.ghosts, pressure_arrays(), dt2, dt);
}

}  // namespace ooze::detail
