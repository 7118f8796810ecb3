// Sources emit at their rate up to their limit, particles die at their
// lifetime, drains remove what enters them, and the particle cap holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// A fast jet straight into a drain: tens of thousands of particles pass
// through a world that holds a thousand or so at a time.
WorldConfig jet_into_drain() {
  WorldConfig c = make_config(1.0f, 1.0f);
  Source jet = water_source(10000);
  jet.position = {0.7f, 0.9f};
  jet.speed = 8.0f;
  jet.width = 0.5f;  // 25 lanes at 8 m/s: 10,000 a second at the rest spacing
  c.sources.push_back(jet);
  Drain drain;
  drain.center = {0.7f, 0.25f};  // the jet enters it long before the floor: no splash
  drain.half_extents = {0.3f, 0.25f};
  c.drains.push_back(drain);
  add_rectangle(c, material_index("jelly"), 0.05f, 0.0f, 0.25f, 0.1f);  // elastic springs
  return c;
}

uint32_t largest_id(const World& w) {
  return w.particle_count() ? *std::max_element(w.id(), w.id() + w.particle_count()) : 0;
}

// Ids are never reused. Once the ids issued pass twice the particles alive
// plus kIdSlack (65,536) they are renumbered in their order, so neither the
// id index nor 32-bit ids run out in a long session with a source and a drain;
// the springs follow the renumbering.
TEST(Sources, IdsStayBoundedAndSpringsFollowTheirRenumbering) {
  World w(jet_into_drain());
  std::set<std::pair<uint32_t, uint32_t>> springs_before;
  std::vector<uint32_t> ids_before;
  bool renumbered = false;
  uint64_t issued = 0;
  for (int step = 0; step < 60 * 20 && !renumbered; ++step) {
    ids_before.assign(w.id(), w.id() + w.particle_count());
    springs_before.clear();
    for (const World::SpringRecord& r : w.springs())
      springs_before.insert({r.a, r.b});
    const uint32_t before = largest_id(w);
    w.step();
    ASSERT_FALSE(w.failed()) << w.failure().reason;
    issued = std::max<uint64_t>(issued, before);
    renumbered = largest_id(w) < before;
  }
  ASSERT_TRUE(renumbered) << "no renumbering after " << issued << " ids";
  EXPECT_GT(issued, 65536u);  // not before kIdSlack ids
  // The new ids are the ranks of the old ones among the particles alive.
  std::sort(ids_before.begin(), ids_before.end());
  auto renumbered_id = [&](uint32_t old) {
    return static_cast<uint32_t>(std::lower_bound(ids_before.begin(), ids_before.end(), old) -
                                 ids_before.begin());
  };
  std::set<std::pair<uint32_t, uint32_t>> springs_after, expected;
  for (const World::SpringRecord& r : w.springs())
    springs_after.insert({r.a, r.b});
  for (const auto& [a, b] : springs_before)
    expected.insert({renumbered_id(a), renumbered_id(b)});
  EXPECT_GT(expected.size(), 100u);  // the jelly's springs
  EXPECT_EQ(springs_after, expected);
  // Ids stay unique, and below what the live count allows.
  std::set<uint32_t> unique(w.id(), w.id() + w.particle_count());
  EXPECT_EQ(unique.size(), w.particle_count());
  EXPECT_LT(largest_id(w), 2 * w.particle_count() + 65536u);
}

// The renumbering depends only on the state: it happens at the same step on
// any thread count and after a save and load.
TEST(Sources, RenumberedRunsStayDeterministic) {
  WorldConfig c = jet_into_drain();
  c.threads = 1;
  World one(c);
  c.threads = 2;
  World two(c);
  run_seconds(one, 4.0);
  std::stringstream saved;
  one.save(saved);
  World resumed = World::load(saved);
  run_seconds(one, 5.0);
  run_seconds(two, 9.0);
  run_seconds(resumed, 5.0);
  ASSERT_LT(largest_id(one), 9 * 10000u);  // renumbered on the way
  EXPECT_EQ(one.state_hash(), two.state_hash());
  EXPECT_EQ(one.state_hash(), resumed.state_hash());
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
