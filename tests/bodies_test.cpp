// Rigid bodies coupled to the fluid both ways (issue 3). The Archimedes depth
// tests are not here yet: see docs/MODEL.md section 13 for the known error.
#include <gtest/gtest.h>

#include <sstream>

#include "ooze/scene.hpp"
#include "sim/body_shape.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

BodyDef box(const std::string& name, Vec2 position, Vec2 half, float density) {
  BodyDef b;
  b.name = name;
  b.half_extents = half;
  b.position = position;
  b.density = density;
  return b;
}

// Deepest penetration of any particle into any body, in metres.
float deepest_penetration(const World& w) {
  float deepest = 0;
  for (size_t k = 0; k < w.bodies().size(); ++k) {
    const BodyState& b = w.bodies()[k];
    const detail::BodyShape shape(b.def, 0.0f);
    for (size_t i = 0; i < w.particle_count(); ++i) {
      const Vec2 local = rotate(Vec2{w.x()[i], w.y()[i]} - b.position, -b.angle);
      Vec2 n;
      deepest = std::max(deepest, -shape.distance(local, &n));
    }
  }
  return deepest;
}

TEST(Bodies, ABodyDisplacesTheFluidItIsPlacedIn) {
  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 1.0f, 0.5f);
  c.bodies.push_back(box("stone", {0.5f, 0.25f}, {0.1f, 0.1f}, 2000));
  const size_t filled = c.particles.size();
  World w(c);
  EXPECT_LT(w.particle_count(), filled - 80);  // about 0.2 x 0.2 m of particles
  EXPECT_EQ(deepest_penetration(w), 0.0f);
  const size_t before = w.particle_count();
  w.add_body(box("pebble", {0.25f, 0.25f}, {0.05f, 0.05f}, 2000));
  EXPECT_LT(w.particle_count(), before - 20);
  EXPECT_EQ(deepest_penetration(w), 0.0f);
}

TEST(Bodies, ADenseBoxSinksToTheFloor) {
  World w(load_scene("sinking_box").config);
  run_seconds(w, 4.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  Vec2 lo, hi;
  w.body_bounds(0, &lo, &hi);
  // On the floor under 0.6 m of water, bar a film of two particle layers.
  EXPECT_LT(lo.y, 2.5f * w.settings().spacing);
}

TEST(Bodies, AFastBoxThrownThroughFluidLeavesNoParticleInside) {
  WorldConfig c = make_config(2.4f, 1.2f);
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 2.4f, 0.5f);
  BodyDef b = box("bullet", {0.3f, 0.8f}, {0.08f, 0.05f}, 3000);
  b.linear_velocity = {10.0f, -6.0f};  // into the pool and along it
  c.bodies.push_back(b);
  World w(c);
  const float h = w.settings().h;
  for (int k = 0; k < 40 && !w.failed(); ++k) {
    w.step();
    ASSERT_LT(deepest_penetration(w), 0.1f * h) << "step " << k;
  }
  EXPECT_FALSE(w.failed());
}

TEST(Bodies, MomentumOfParticlesAndBodiesIsConservedInZeroGravity) {
  WorldConfig c = make_config(4.0f, 4.0f, {0, 0});
  add_circle(c, material_index("water"), {1.6f, 1.92f}, 0.08f, {2.0f, 0.0f});
  c.bodies.push_back(box("target", {2.3f, 2.05f}, {0.1f, 0.1f}, 800));
  World w(c);
  auto momentum = [&w] {
    double px = 0, py = 0, ang = 0;
    for (size_t i = 0; i < w.particle_count(); ++i) {
      const double m = w.particle_mass(w.material_index()[i]);
      px += m * w.vx()[i];
      py += m * w.vy()[i];
    }
    const BodyState& b = w.bodies()[0];
    const double mass = b.def.density * 4 * b.def.half_extents.x * b.def.half_extents.y;
    px += mass * b.linear_velocity.x;
    py += mass * b.linear_velocity.y;
    ang = b.angular_velocity;
    return std::array<double, 3>{px, py, ang};
  };
  const auto before = momentum();
  run_seconds(w, 1.0);  // the blob hits the box off-centre (above its middle)
  ASSERT_FALSE(w.failed());
  const auto after = momentum();
  const double scale = std::fabs(before[0]);
  EXPECT_NEAR(after[0], before[0], 1e-3 * scale);
  EXPECT_NEAR(after[1], before[1], 1e-3 * scale);
  // The box was pushed, and the hit below its centre (the blob is centred 13 cm
  // below it) set it turning counter-clockwise.
  EXPECT_GT(w.bodies()[0].linear_velocity.x, 0.1f);
  EXPECT_GT(w.bodies()[0].angular_velocity, 0.05f);
}

uint64_t hash_with_bodies(int threads, int steps) {
  WorldConfig c = load_scene("dam_break_obstacle").config;
  c.threads = threads;
  World w(c);
  for (int k = 0; k < steps; ++k)
    w.step();
  EXPECT_FALSE(w.failed());
  return w.state_hash();
}

TEST(Bodies, SameStateHashFor1_2_3And8Threads) {
  const uint64_t one = hash_with_bodies(1, 30);
  EXPECT_EQ(hash_with_bodies(2, 30), one);
  EXPECT_EQ(hash_with_bodies(3, 30), one);
  EXPECT_EQ(hash_with_bodies(8, 30), one);
}

TEST(Bodies, SaveLoadAndContinueWithBodiesIsBitIdentical) {
  const WorldConfig c = load_scene("box_splash").config;
  World straight(c);
  for (int k = 0; k < 40; ++k)
    straight.step();
  World first(c);
  for (int k = 0; k < 20; ++k)
    first.step();
  std::stringstream file;
  first.save(file);
  World resumed = World::load(file);
  for (int k = 0; k < 20; ++k)
    resumed.step();
  EXPECT_EQ(resumed.state_hash(), straight.state_hash());
  EXPECT_EQ(resumed.bodies()[0].position.y, straight.bodies()[0].position.y);
}

}  // namespace
}  // namespace ooze::test
