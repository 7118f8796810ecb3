// Whole-fluid behaviour: rest, surface tension, viscosity, layering by density,
// and a long dam break. Each runs the real solver on a real (built-in) scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "ooze/scene.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

World world_from_scene(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return World(load_scene(name, overrides).config);
}

TEST(FluidBehaviour, ASettledTankStaysAtRest) {
  WorldConfig c = make_config(1.0f, 0.8f);
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 1.0f, 0.4f);
  World w(c);
  run_seconds(w, 3.0);  // let the initial lattice settle
  ASSERT_FALSE(w.failed());
  const WorldStats settled = compute_stats(w);
  run_seconds(w, 1.0);
  const WorldStats later = compute_stats(w);
  EXPECT_LT(later.max_speed, 0.05f);
  EXPECT_GT(later.density_samples, 300u);
  EXPECT_LT(later.density_error_mean, 0.05);
  // The surface does not creep: the top of the fluid stays where it settled.
  EXPECT_NEAR(later.materials[0].max.y, settled.materials[0].max.y, 0.01f);
}

// Outermost particle in each of 36 directions from the centre: (max - min) / max.
double outline_spread(const World& w) {
  double cx = 0, cy = 0;
  const size_t n = w.particle_count();
  for (size_t i = 0; i < n; ++i) {
    cx += w.x()[i];
    cy += w.y()[i];
  }
  cx /= n;
  cy /= n;
  std::vector<double> reach(36, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double dx = w.x()[i] - cx, dy = w.y()[i] - cy;
    const int bin = std::min(35, static_cast<int>((std::atan2(dy, dx) + M_PI) / (2 * M_PI) * 36));
    reach[bin] = std::max(reach[bin], std::hypot(dx, dy));
  }
  const auto [lo, hi] = std::minmax_element(reach.begin(), reach.end());
  return (*hi - *lo) / *hi;
}

TEST(FluidBehaviour, ZeroGravitySquareBecomesRound) {
  World w = world_from_scene("zero_g_drop");
  EXPECT_GT(outline_spread(w), 0.25);  // a square: the corners are 41% further out
  run_seconds(w, 3.0);
  ASSERT_FALSE(w.failed());
  // Round to within the particle-scale roughness of its outline (one spacing over
  // a 0.28 m radius is 7%); measured 0.118 at 3 s.
  EXPECT_LT(outline_spread(w), 0.15);
}

// Width of a block of fluid released on the floor after a while.
float spread_width(float viscosity_linear) {
  WorldConfig c = make_config(3.0f, 1.0f);
  c.materials[0].viscosity_linear = viscosity_linear;
  add_rectangle(c, 0, 1.3f, 0.0f, 1.7f, 0.4f);
  World w(c);
  run_seconds(w, 0.5);
  EXPECT_FALSE(w.failed());
  const WorldStats st = compute_stats(w, {0});
  return st.materials[0].max.x - st.materials[0].min.x;
}

TEST(FluidBehaviour, HigherViscositySpreadsADropMoreSlowly) {
  const float water = spread_width(0.0005f);
  const float viscous = spread_width(0.05f);
  const float honey = spread_width(1.0f);
  EXPECT_GT(water, 0.8f);             // the 0.4 m block did spread
  EXPECT_LT(viscous, water);          // a more viscous one less
  EXPECT_LT(honey, viscous - 0.15f);  // and a honey-like one much less
}

// How fast a shear wave dies: a 1.2 x 0.6 m block in zero gravity moving at
// vx = sin(2 pi y / 0.6) m/s, with only the linear viscosity; the rate at which
// its kinetic energy falls over 0.2 s.
double shear_decay_rate(float smoothing_ratio) {
  WorldConfig c = make_config(2.0f, 2.0f, {0, 0});
  c.settings.h = smoothing_ratio * c.settings.spacing;
  c.materials[0].viscosity_linear = 0.1f;
  c.materials[0].viscosity_quadratic = 0.0f;
  const float bottom = 0.7f, height = 0.6f;
  add_rectangle(c, 0, 0.4f, bottom, 1.6f, bottom + height);
  for (ParticleInit& p : c.particles)
    p.velocity = {std::sin(2 * 3.14159265f * (p.position.y - bottom) / height), 0};
  World w(c);
  auto kinetic = [&] {
    double e = 0;
    for (size_t i = 0; i < w.particle_count(); ++i)
      e += w.vx()[i] * w.vx()[i] + w.vy()[i] * w.vy()[i];
    return e;
  };
  const double start = kinetic();
  run_seconds(w, 0.2);
  EXPECT_FALSE(w.failed());
  return -std::log(kinetic() / start) / w.time();
}

// Alg. 5's impulses are summed over the neighbours, so per pair unscaled a
// neighbourhood of 60 (h = 4.4 spacings) is 1.7 times as viscous as one of
// 24 (h = 3); the solver scales sigma and beta by the lattice moments of the
// impulse so a material's viscosity does not depend on it.
TEST(FluidBehaviour, ViscosityDoesNotDependOnTheNeighbourCount) {
  const double few = shear_decay_rate(3.0f), many = shear_decay_rate(4.4f);
  EXPECT_GT(few, 0.5);  // the wave does die
  EXPECT_NEAR(many / few, 1.0, 0.15) << few << " against " << many << " per second";
}

// Water (1000 kg/m^3) poured onto oil (900) sinks through it: within 10 s the
// oil's centre of mass is above the water's.
TEST(FluidBehaviour, TwoFluidsTurnOver) {
  World w = world_from_scene("two_fluids");
  const int oil = material_index("oil"), water = material_index("water");
  ASSERT_EQ(w.materials()[oil].density, 900.0f);                      // a real oil
  EXPECT_LT(material_center(w, oil).y, material_center(w, water).y);  // starts wrong way up
  run_seconds(w, 10.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  EXPECT_LT(material_center(w, water).y, material_center(w, oil).y);
}

// The rms speed over the next second of the particles with a neighbour of
// another material within h (first) and of the rest (second).
std::pair<double, double> interface_and_bulk_speeds(World& w) {
  const float h = w.settings().h;
  double sum[2] = {0, 0};
  long count[2] = {0, 0};
  for (int sample = 0; sample < 10 && !w.failed(); ++sample) {
    run_seconds(w, 0.1);
    const float *x = w.x(), *y = w.y(), *vx = w.vx(), *vy = w.vy();
    const uint16_t* m = w.material_index();
    for (size_t i = 0; i < w.particle_count(); ++i) {
      bool by_interface = false;
      for (size_t j = 0; j < w.particle_count() && !by_interface; ++j)
        by_interface = m[j] != m[i] && std::hypot(x[j] - x[i], y[j] - y[i]) < h;
      sum[by_interface ? 0 : 1] += vx[i] * vx[i] + vy[i] * vy[i];
      ++count[by_interface ? 0 : 1];
    }
  }
  return {std::sqrt(sum[0] / std::max(1L, count[0])), std::sqrt(sum[1] / std::max(1L, count[1]))};
}

// With the cohesion's shortfall as a fixed pair repulsion (the default) an
// interface at rest has no motion of its own: two fluids of one density (oil
// made as dense as water, so nothing sorts) at h = 4.4 spacings, after 8 s,
// move by their interface no faster than elsewhere (measured 0.030 against
// 0.025 m/s). With the net attraction scaled by cohesion x tension
// (relaxation.cohesion_repulsion=false) the clip feeds the interface (0.213
// against 0.087; MODEL.md section 4).
TEST(FluidBehaviour, AnInterfaceAtRestIsNoLivelierThanTheFluidsBesideIt) {
  World w(
      load_scene("two_fluids", {"spacing=0.02", "h=0.088", "materials.oil.density=1000"}).config);
  run_seconds(w, 8.0);
  const auto [by_interface, elsewhere] = interface_and_bulk_speeds(w);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  EXPECT_LT(by_interface, 1.5 * elsewhere) << by_interface << " against " << elsewhere << " m/s";
}

TEST(FluidBehaviour, ThreeLayersSettleInOrderOfDensity) {
  World w = world_from_scene("three_layers");
  const int oil = material_index("oil"), water = material_index("water"),
            mercury = material_index("mercury");
  run_seconds(w, 6.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  EXPECT_LT(material_center(w, mercury).y, material_center(w, water).y);
  EXPECT_LT(material_center(w, water).y, material_center(w, oil).y);
}

// Archimedes at the particle scale: a blob of oil (900 kg/m^3) released at the
// bottom of a pool of mercury (13,600) is pushed up by the mercury's pressure
// with some 15 times its weight, so within 2 s it must have left the pool's
// lower half. With the pair terms split in inverse proportion to mass a light
// particle among heavy ones felt a push of at most twice its weight whatever
// the contrast, and the blob stayed on the floor (MODEL.md section 4). The
// walls are mirror images, as in the layered scenes: Clavet's walls pin a
// film of the lightest fluid to the floor (section 7).
TEST(FluidBehaviour, ABlobOfOilReleasedInMercuryRises) {
  WorldConfig c = make_config(0.8f, 0.8f);
  c.settings.mirror_walls = true;
  const float depth = 0.4f;
  const int mercury = material_index("mercury");
  add_rectangle(c, mercury, 0.0f, 0.0f, 0.32f, depth);  // the pool, around the blob
  add_rectangle(c, mercury, 0.48f, 0.0f, 0.8f, depth);
  add_rectangle(c, mercury, 0.32f, 0.0f, 0.48f, 0.04f);
  add_rectangle(c, mercury, 0.32f, 0.16f, 0.48f, depth);
  add_rectangle(c, material_index("oil"), 0.32f, 0.04f, 0.48f, 0.16f);
  World w(c);
  const int oil = material_index("oil");
  run_seconds(w, 2.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  EXPECT_GT(material_center(w, oil).y, 0.5f * depth);
}

// A world that blows up is stopped and reported. On the way its speeds are
// huge, so the adaptive substep count asks for far more than its maximum, and
// the count is clamped before it becomes an int (out of range, that cast is
// undefined: UBSan found it through a forged state file).
TEST(FluidBehaviour, AnAbsurdGravityIsABlowUpAtTheMostSubsteps) {
  WorldConfig c = make_config(1.0f, 1.0f, {0, -1e30f});
  add_rectangle(c, material_index("water"), 0.2f, 0.2f, 0.4f, 0.4f);
  c.settings.substeps.max = 40;
  World w(c);
  w.step();
  EXPECT_EQ(w.last_substeps(), 40);
  EXPECT_TRUE(w.failed());
  EXPECT_NE(w.failure().reason.find("blow-up"), std::string::npos) << w.failure().reason;
}

TEST(FluidBehaviour, TenSecondDamBreakStaysHealthy) {
  World w = world_from_scene("dam_break");
  const size_t n = w.particle_count();
  run_seconds(w, 10.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  const WorldStats st = compute_stats(w);
  EXPECT_EQ(st.nan_count, 0u);
  EXPECT_EQ(st.outside_count, 0u);
  EXPECT_EQ(st.particles, n);
  EXPECT_LT(st.max_speed, 1.0f);  // and it has come to rest
}

}  // namespace
}  // namespace ooze::test
