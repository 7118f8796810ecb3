// Sources emit at their rate up to their limit, particles die at their
// lifetime, drains remove what enters them, and the particle cap holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "test_support.hpp"

namespace ooze::test {
namespace {

Source water_source(float rate) {
  Source s;
  s.position = {0.5f, 0.8f};
  s.direction = {0, -1};
  s.speed = 1.0f;
  s.rate = rate;
  s.material = material_index("water");
  return s;
}

TEST(Sources, EmitAtTheirRate) {
  WorldConfig c = make_config(1.0f, 1.0f);
  c.sources.push_back(water_source(300));
  World w(c);
  run_seconds(w, 1.0);
  EXPECT_NEAR(static_cast<double>(w.particle_count()), 300.0, 1.0);
}

// A nozzle that reaches past a wall would emit particles outside the world;
// the run then failed with a "blow-up". The World refuses it, naming why.
TEST(Sources, ANozzleAcrossAWallIsRefused) {
  WorldConfig c = make_config(1.0f, 1.0f);
  Source s = water_source(300);
  s.position = {0.02f, 0.5f};
  s.width = 0.5f;  // across the downward direction: x from -0.23 to 0.27
  s.name = "tap";
  c.sources.push_back(s);
  try {
    World w(c);
    ADD_FAILURE() << "a nozzle across the wall was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("source \"tap\": the nozzle"), std::string::npos)
        << e.what();
  }
  c.sources[0].width = 0.04f;  // within the wall: fine
  EXPECT_NO_THROW(World{c});
  EXPECT_EQ(source_problem(c.sources[0], 1.0f, 1.0f), "");
  c.sources[0].direction = {1, 0};  // now across is vertical, 0.5 - 0.02 .. 0.5 + 0.02
  c.sources[0].width = 1.2f;
  EXPECT_NE(source_problem(c.sources[0], 1.0f, 1.0f).find("reaches [0.02, -0.1]"),
            std::string::npos)
      << source_problem(c.sources[0], 1.0f, 1.0f);
}

TEST(Sources, StopAtTheirLimit) {
  WorldConfig c = make_config(1.0f, 1.0f);
  c.sources.push_back(water_source(600));
  c.sources[0].limit = 100;
  World w(c);
  run_seconds(w, 1.0);
  EXPECT_EQ(w.particle_count(), 100u);
}

TEST(Sources, ParticlesDieAtTheirLifetime) {
  WorldConfig c = make_config(1.0f, 1.0f);
  c.sources.push_back(water_source(300));
  c.sources[0].lifetime = 0.5f;
  World w(c);
  run_seconds(w, 1.5);
  // Only the last half second's particles are alive.
  EXPECT_NEAR(static_cast<double>(w.particle_count()), 150.0, 3.0);
}

TEST(Drains, RemoveWhatEntersThem) {
  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 0.3f, 0.3f);
  const size_t before = c.particles.size();
  Drain d;
  d.shape = Drain::Shape::kCircle;
  d.center = {0.15f, 0.15f};
  d.radius = 0.05f;
  c.drains.push_back(d);
  World w(c);
  run_seconds(w, 0.5);
  EXPECT_LT(w.particle_count(), before);
  for (size_t i = 0; i < w.particle_count(); ++i)
    EXPECT_GT(std::hypot(w.x()[i] - 0.15f, w.y()[i] - 0.15f), 0.04f);
}

TEST(ParticleCap, StopsEmissionAndIsReportedOnce) {
  WorldConfig c = make_config(1.0f, 1.0f);
  c.settings.particle_cap = 120;
  c.sources.push_back(water_source(600));
  World w(c);
  std::vector<std::string> messages;
  for (int k = 0; k < 60; ++k) {
    w.step();
    for (auto& m : w.take_messages())
      messages.push_back(m);
  }
  EXPECT_EQ(w.particle_count(), 120u);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("cap of 120"), std::string::npos);
  EXPECT_EQ(w.add_particles({{{0.5f, 0.5f}, {}, 0}}), 0u);
}

}  // namespace
}  // namespace ooze::test

namespace ooze::test {
namespace {

TEST(Eraser, RemovesParticlesInACircleAndTheirSprings) {
  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("slime"), 0.2f, 0.0f, 0.8f, 0.3f);
  World w(c);
  w.step();  // makes the springs
  const size_t before = w.particle_count();
  ASSERT_GT(w.spring_count(), before);
  const size_t removed = w.remove_particles_in_circle({0.5f, 0.1f}, 0.1f);
  EXPECT_GT(removed, 50u);
  EXPECT_EQ(w.particle_count(), before - removed);
  for (size_t i = 0; i < w.particle_count(); ++i)
    EXPECT_GT(std::hypot(w.x()[i] - 0.5f, w.y()[i] - 0.1f), 0.1f);
  w.step();
  ASSERT_FALSE(w.failed());
  // No spring is left that names a removed particle.
  std::vector<uint32_t> alive(w.id(), w.id() + w.particle_count());
  std::sort(alive.begin(), alive.end());
  for (const World::SpringRecord& sp : w.springs()) {
    EXPECT_TRUE(std::binary_search(alive.begin(), alive.end(), sp.a));
    EXPECT_TRUE(std::binary_search(alive.begin(), alive.end(), sp.b));
  }
}

}  // namespace
}  // namespace ooze::test
