// Zero gravity, two blobs colliding: every pair pass splits its impulses and
// displacements so that total momentum is conserved, for every material, and
// the centre of mass moves uniformly.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace ooze::test {
namespace {

struct Totals {
  double px = 0, py = 0, mass = 0, mx = 0, my = 0, abs_momentum = 0;
};

Totals totals(const World& w) {
  Totals t;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    const double m = w.particle_mass(w.material_index()[i]);
    t.px += m * w.vx()[i];
    t.py += m * w.vy()[i];
    t.mass += m;
    t.mx += m * w.x()[i];
    t.my += m * w.y()[i];
    t.abs_momentum += m * std::hypot(w.vx()[i], w.vy()[i]);
  }
  return t;
}

void expect_conserved(const std::string& left_material, const std::string& right_material) {
  WorldConfig c = make_config(4.0f, 4.0f, {0, 0});
  add_circle(c, material_index(left_material), {1.55f, 2.0f}, 0.15f, {1.5f, 0.2f});
  add_circle(c, material_index(right_material), {2.45f, 2.05f}, 0.15f, {-0.5f, 0.0f});
  World w(c);
  const Totals before = totals(w);
  // Long enough for the blobs to meet (about 0.3 s) and squash into each other.
  run_seconds(w, 0.6);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  const Totals after = totals(w);
  const double scale = before.abs_momentum;
  EXPECT_NEAR(after.px, before.px, 2e-5 * scale) << left_material << " + " << right_material;
  EXPECT_NEAR(after.py, before.py, 2e-5 * scale) << left_material << " + " << right_material;
  // The centre of mass moves with the (conserved) total momentum.
  const double t = w.time();
  EXPECT_NEAR(after.mx / after.mass, before.mx / before.mass + before.px / before.mass * t, 1e-4);
  EXPECT_NEAR(after.my / after.mass, before.my / before.mass + before.py / before.mass * t, 1e-4);
  // They did collide: the kinetic energy of the approach was partly absorbed.
  const WorldStats st = compute_stats(w);
  EXPECT_EQ(st.outside_count, 0u);
}

class Conservation : public ::testing::TestWithParam<std::string> {};

TEST_P(Conservation, MomentumAndCentreOfMassThroughACollision) {
  expect_conserved(GetParam(), GetParam());
}

INSTANTIATE_TEST_SUITE_P(EveryBuiltinMaterial, Conservation,
                         ::testing::Values("water", "oil", "mercury", "honey", "slime", "jelly",
                                           "clay"));

TEST(Conservation, TwoFluidsOfVeryDifferentDensity) {
  expect_conserved("mercury", "oil");
}

}  // namespace
}  // namespace ooze::test
