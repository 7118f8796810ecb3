// The paper's relaxation pass as the gradient of an energy (docs/MODEL.md
// section 4, "Why a fluid at rest boils: the attraction's clip"). With the
// pressures of Alg. 2, P = k (rho - rho0) and P_near = k_near rho_near, and
// each particle of one material taking half of D_ij, the pass moves particle i
// by -dt^2 grad_i U with
//
//   U = sum_i h k / 8 (rho_i - rho0)^2 + h k_near / 12 rho_near_i^2,
//
// since d rho_i / d r_ij = -2 (1 - q) / h and d rho_near_i / d r_ij =
// -3 (1 - q)^2 / h. A fluid's kinetic energy plus U can then only fall: the
// position-based step dissipates every stable mode. The attraction factor
// (surface_tension or cohesion below 1) scales a pair's D_ij only where it is
// negative; the pass is then not this gradient, and at many substeps or 60
// neighbours it gives a fluid at rest energy. With AttractionLaw::kPressure
// the tension is the pressure's slope below the lattice density instead, and
// the pass is the gradient of the same sum with h k / 8 (rho - rho0)^2
// replaced by h / 4 times the integral of that pressure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/world_state.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

// Kernel densities rho_i = sum (1 - q)^2 and rho_near_i = sum (1 - q)^3, in
// double over all pairs.
struct Densities {
  std::vector<double> rho, rho_near;
};

Densities densities(const World& w) {
  const size_t n = w.particle_count();
  const double h = w.settings().h;
  Densities d{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const double r = std::hypot(static_cast<double>(w.x()[j]) - w.x()[i],
                                  static_cast<double>(w.y()[j]) - w.y()[i]);
      if (r >= h) continue;
      const double a = 1 - r / h;
      d.rho[i] += a * a;
      d.rho[j] += a * a;
      d.rho_near[i] += a * a * a;
      d.rho_near[j] += a * a * a;
    }
  return d;
}

// The relaxation's pressure (relaxation_pressure in double): the paper's
// slope k above rho_soften, the tension's t k below it.
double pressure(const detail::MaterialConstants& m, double rho) {
  const double below = std::min(rho - m.rho_soften, 0.0);
  return m.k * (std::max(rho, static_cast<double>(m.rho_soften)) - m.rho0) +
         m.tension * m.k * below;
}

// The integral of that pressure over the density, from its zero on the
// paper's slope.
double pressure_integral(const detail::MaterialConstants& m, double rho) {
  const double above = std::max(rho, static_cast<double>(m.rho_soften)) - m.rho0;
  const double below = std::min(rho - m.rho_soften, 0.0);
  return m.k / 2 * above * above + m.k * (m.rho_soften - m.rho0) * below +
         m.tension * m.k / 2 * below * below;
}

// U per unit mass (m^2/s^2), for a world of one material.
double relaxation_energy(const World& w) {
  const detail::MaterialConstants& m = w.state().mc[0];
  const double h = w.settings().h;
  const Densities d = densities(w);
  double u = 0;
  for (size_t i = 0; i < d.rho.size(); ++i)
    u += h / 4 * pressure_integral(m, d.rho[i]) + h * m.k_near / 12 * d.rho_near[i] * d.rho_near[i];
  return u;
}

// -grad_i U, the acceleration the energy gives particle i.
std::vector<Vec2> energy_acceleration(const World& w) {
  const detail::MaterialConstants& m = w.state().mc[0];
  const size_t n = w.particle_count();
  const double h = w.settings().h;
  const Densities d = densities(w);
  std::vector<double> ax(n, 0.0), ay(n, 0.0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const double dx = static_cast<double>(w.x()[i]) - w.x()[j];
      const double dy = static_cast<double>(w.y()[i]) - w.y()[j];
      const double r = std::hypot(dx, dy);
      if (r >= h || r == 0) continue;
      const double a = 1 - r / h;
      const double p = pressure(m, d.rho[i]) + pressure(m, d.rho[j]);
      const double p_near = m.k_near * (d.rho_near[i] + d.rho_near[j]);
      const double push = 0.5 * (p * a + p_near * a * a) / r;  // half of D_ij / dt^2 each
      ax[i] += push * dx;
      ay[i] += push * dy;
      ax[j] -= push * dx;
      ay[j] -= push * dy;
    }
  std::vector<Vec2> out(n);
  for (size_t i = 0; i < n; ++i)
    out[i] = {static_cast<float>(ax[i]), static_cast<float>(ay[i])};
  return out;
}

// A 0.4 m square of water in zero gravity at h = ratio spacings, away from the
// walls, its surface tension `tension` acting by `law`, without viscosity:
// only the relaxation acts.
WorldConfig zero_gravity_square(float ratio, float tension,
                                AttractionLaw law = AttractionLaw::kPairs) {
  WorldConfig c = make_config(2.0f, 2.0f, {0, 0});
  c.settings.h = ratio * c.settings.spacing;
  c.settings.relaxation.attraction = law;
  c.materials[0].surface_tension = tension;
  c.materials[0].viscosity_linear = 0;
  c.materials[0].viscosity_quadratic = 0;
  add_rectangle(c, 0, 0.8f, 0.8f, 1.2f, 1.2f);
  return c;
}

// One pass moves each particle by dt^2 times the energy's acceleration,
// largest at the lattice's corners and edges, which pull in.
void expect_the_pass_is_the_energy_gradient(const WorldConfig& config) {
  World w(config);
  detail::WorldState& s = w.state();
  detail::sort_by_cell(s);
  const float dt = 1.0f / 600;
  const detail::NeighbourPassInputs in = detail::neighbour_pass_inputs(s);
  detail::relaxation_displacements(in, s.body_boundary, s.relaxation, s.padded, s.arena,
                                   s.corrections, dt);
  const std::vector<Vec2> a = energy_acceleration(w);
  const double dt2 = static_cast<double>(dt) * dt;
  double diff = 0, scale = 0;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    diff = std::max(diff, std::hypot(s.corrections.disp_x[i] - dt2 * a[i].x,
                                     s.corrections.disp_y[i] - dt2 * a[i].y));
    scale = std::max(scale, dt2 * std::hypot(a[i].x, a[i].y));
  }
  EXPECT_GT(scale, 1e-5) << "m: the square's corners must move";
  EXPECT_LT(diff, 1e-4 * scale) << "largest displacement " << scale << " m";
}

TEST(RelaxationEnergy, ThePapersPassIsTheGradientOfTheRelaxationEnergy) {
  for (const float ratio : {3.0f, 4.4f}) {
    SCOPED_TRACE(ratio);
    WorldConfig c = zero_gravity_square(ratio, 1.0f);
    c.settings.relaxation.normalised = false;
    expect_the_pass_is_the_energy_gradient(c);
  }
}

// At water's tension the pairs' law differs from any gradient by 92% of the
// largest displacement (docs/MODEL.md section 4); with the tension in the
// pressure the pass is the gradient at that tension too.
TEST(RelaxationEnergy, WithTheTensionInThePressureThePassIsTheGradientAtAnyTension) {
  for (const float ratio : {3.0f, 4.4f}) {
    SCOPED_TRACE(ratio);
    WorldConfig c = zero_gravity_square(ratio, 0.08f, AttractionLaw::kPressure);
    c.settings.relaxation.normalised = false;
    expect_the_pass_is_the_energy_gradient(c);
  }
}

// The position-based step (x_{n+1} - 2 x_n + x_{n-1} = dt^2 a(2 x_n - x_{n-1}))
// damps every stable mode, by |z|^2 = 1 - omega^2 dt^2 a substep, so where the
// pass is the energy's gradient a fluid's kinetic energy plus U may only fall,
// at any substep count. Checked where the damping is least: 60 substeps a
// step, a square at 60 neighbours pulling itself round.
void expect_the_fluid_gains_no_energy(const WorldConfig& config) {
  WorldConfig c = config;
  c.settings.substeps.fixed = 60;
  c.settings.relaxation.normalised = false;
  World w(c);
  const auto total = [&] {
    double kinetic = 0;
    for (size_t i = 0; i < w.particle_count(); ++i)
      kinetic += 0.5 * (w.vx()[i] * w.vx()[i] + w.vy()[i] * w.vy()[i]);
    return kinetic + relaxation_energy(w);
  };
  double last = total();
  const double start = last;
  for (int k = 0; k < 20; ++k) {
    run_seconds(w, 0.1);
    ASSERT_FALSE(w.failed()) << w.failure().reason;
    const double now = total();
    // Float rounding of the positions changes U by far less than 1e-6 of it.
    EXPECT_LE(now, last + 1e-6 * std::fabs(start)) << "at " << (k + 1) * 0.1 << " s";
    last = now;
  }
  EXPECT_LT(last, start);
}

TEST(RelaxationEnergy, ThePapersPassNeverGivesAFluidEnergy) {
  expect_the_fluid_gains_no_energy(zero_gravity_square(4.4f, 1.0f));
}

TEST(RelaxationEnergy, WithTheTensionInThePressureWaterNeverGainsEnergy) {
  expect_the_fluid_gains_no_energy(zero_gravity_square(4.4f, 0.08f, AttractionLaw::kPressure));
}

// A settled pool at 60 neighbours and 60 substeps a step, the default water
// (tension 0.08). With the tension in the pairs' attraction it boils there
// (0.24 m/s rms, docs/MODEL.md section 4); with it in the pressure the pool
// is at rest, slower than a particle spacing (0.02 m) per second from 6 to 8 s.
TEST(RelaxationEnergy, WithTheTensionInThePressureAPoolStaysAtRestAtManySubsteps) {
  WorldConfig c = make_config(1.0f, 0.8f);
  c.settings.h = 4.4f * c.settings.spacing;
  c.settings.substeps.fixed = 60;
  c.settings.relaxation.attraction = AttractionLaw::kPressure;
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 1.0f, 0.4f);
  World w(c);
  run_seconds(w, 6.0);
  const double rms = rms_speed_over_steps(w, 120);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  EXPECT_LT(rms, 0.02) << "rms speed from 6 to 8 s, m/s";
}

}  // namespace
}  // namespace ooze::test
