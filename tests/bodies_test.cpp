// Rigid bodies coupled to the fluid both ways (issue 3): displacement, buoyancy
// (Archimedes depths, rising, resting between two fluids, a flat plank), sinking,
// no particle left inside, momentum through an impact, determinism, save/load.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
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

// The box's four corners in world coordinates, counter-clockwise.
std::vector<Vec2> box_corners(const BodyState& b) {
  const Vec2 e = b.def.half_extents;
  std::vector<Vec2> corners;
  for (const Vec2 c : {Vec2{-e.x, -e.y}, Vec2{e.x, -e.y}, Vec2{e.x, e.y}, Vec2{-e.x, e.y}})
    corners.push_back(b.position + rotate(c, b.angle));
  return corners;
}

// Area of a convex polygon below the line y = level (Sutherland-Hodgman clip).
double area_below(const std::vector<Vec2>& polygon, float level) {
  std::vector<Vec2> clipped;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    if (a.y <= level) clipped.push_back(a);
    if ((a.y <= level) != (b.y <= level)) {
      const float t = (level - a.y) / (b.y - a.y);
      clipped.push_back({a.x + t * (b.x - a.x), level});
    }
  }
  double twice = 0;
  for (size_t k = 0; k < clipped.size(); ++k) {
    const Vec2 a = clipped[k], b = clipped[(k + 1) % clipped.size()];
    twice += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  return std::fabs(twice) / 2;
}

// The free surface away from the bodies: the median over columns one spacing
// wide, further than `clearance` from every body, of the top particle's height
// plus half a spacing (the fluid's edge).
float free_surface(const World& w, float clearance) {
  const float s = w.settings().spacing;
  const int columns = static_cast<int>(w.settings().width / s);
  std::vector<float> top(columns, -1.0f);
  for (size_t i = 0; i < w.particle_count(); ++i) {
    const int c = std::clamp(static_cast<int>(w.x()[i] / s), 0, columns - 1);
    top[c] = std::max(top[c], w.y()[i] + 0.5f * s);
  }
  std::vector<float> open;
  for (int c = 0; c < columns; ++c) {
    const float x = (c + 0.5f) * s;
    bool clear = top[c] >= 0;
    for (const BodyState& b : w.bodies())
      clear = clear && std::fabs(x - b.position.x) > clearance;
    if (clear) open.push_back(top[c]);
  }
  std::nth_element(open.begin(), open.begin() + open.size() / 2, open.end());
  return open[open.size() / 2];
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

// Archimedes: a floating box's submerged fraction is its density over the
// water's. The boxes are dropped onto the pool and settle, most of them corner
// down as a square log of these densities should (docs/MODEL.md section 13).
// The water's density is what the pool holds: its particles' mass over the
// area under the free surface that is not a body. The pool is compressed by
// its own weight, some 6% in this soft fluid, and the displaced water weighs
// that much more than at the rest density of 1000; against 1000 itself each
// fraction must be within the 0.05.
TEST(Bodies, FloatingBoxesRestAtTheirArchimedesDepths) {
  WorldConfig c = load_scene("floating_boxes").config;
  c.threads = 2;
  World w(c);
  run_seconds(w, 7.0);
  std::vector<Vec2> before;
  for (const BodyState& b : w.bodies())
    before.push_back(b.position);
  run_seconds(w, 1.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  const float surface = free_surface(w, 0.25f);
  ASSERT_EQ(w.bodies().size(), 3u);
  double water_area = w.settings().width * surface, water_mass = 0;
  for (const BodyState& b : w.bodies())
    water_area -= area_below(box_corners(b), surface);
  for (size_t i = 0; i < w.particle_count(); ++i)
    water_mass += w.particle_mass(w.material_index()[i]);
  const double water_density = water_mass / water_area;
  EXPECT_GT(water_density, 1000.0);  // compressed, not expanded
  EXPECT_LT(water_density, 1100.0);
  for (size_t k = 0; k < w.bodies().size(); ++k) {
    const BodyState& b = w.bodies()[k];
    const std::vector<Vec2> corners = box_corners(b);
    const double submerged =
        area_below(corners, surface) / (4.0 * b.def.half_extents.x * b.def.half_extents.y);
    EXPECT_NEAR(submerged, b.def.density / water_density, 0.1)
        << b.def.name << " in water of " << water_density << " kg/m^3";
    EXPECT_NEAR(submerged, b.def.density / 1000.0, 0.05) << b.def.name;
    // Settled: over the last second it moved less than a centimetre, bar the
    // ripples still crossing the pool. (Its velocity reads 2 to 5 cm/s at
    // rest: the contacts' impulse of a substep over the body's mass, which
    // the boundary's pull takes back the next; MODEL.md section 4, item 10.)
    const Vec2 moved{b.position.x - before[k].x, b.position.y - before[k].y};
    EXPECT_LT(std::hypot(moved.x, moved.y), 0.01f) << b.def.name;
  }
}

// Root-mean-square speed of the particles, weighted by mass, in m/s.
double rms_speed(const World& w) {
  double energy = 0, mass = 0;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    const double m = w.particle_mass(w.material_index()[i]);
    energy += m * (w.vx()[i] * w.vx()[i] + w.vy()[i] * w.vy()[i]);
    mass += m;
  }
  return std::sqrt(energy / mass);
}

// A pool with a box held in it, 0.2 m of its 0.2 m side below the water
// line, settles as the pool without it does. The body boundary made whole
// only the first row of neighbours the body cuts off; the rows behind it,
// which at 4.4 spacings still reach into the body, pulled the fluid in and
// the pool boiled beside the box at 0.05 m/s rms (0.004 without the box).
// At rest is slower than a particle spacing (0.02 m) per second.
TEST(Bodies, APoolWithABodyHeldInItStaysAtRest) {
  for (const float ratio : {3.0f, 4.4f}) {
    SCOPED_TRACE(ratio);
    WorldConfig c = make_config(2.4f, 1.0f);
    c.settings.h = ratio * c.settings.spacing;
    add_rectangle(c, material_index("water"), 0.0f, 0.0f, 2.4f, 0.5f);
    BodyDef held = box("held", {1.2f, 0.4f}, {0.1f, 0.1f}, 500);
    held.dynamic = false;
    c.bodies.push_back(held);
    c.threads = 2;
    World w(c);
    run_seconds(w, 6.0);
    double rms = 0;
    constexpr int kSamples = 8;
    for (int k = 0; k < kSamples; ++k) {
      run_seconds(w, 0.25);
      rms += rms_speed(w) / kSamples;
    }
    ASSERT_FALSE(w.failed()) << w.failure().reason;
    EXPECT_LT(rms, 0.02) << "rms speed from 6 to 8 s, m/s";
  }
}

TEST(Bodies, ALightBodyReleasedUnderWaterRises) {
  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 1.0f, 0.6f);
  c.bodies.push_back(box("float", {0.5f, 0.2f}, {0.06f, 0.06f}, 300));
  c.threads = 2;
  World w(c);  // the box displaces the water it is created in, 0.34 m down
  run_seconds(w, 3.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  Vec2 lo, hi;
  w.body_bounds(0, &lo, &hi);
  const float surface = free_surface(w, 0.15f);
  EXPECT_GT(hi.y, surface);  // it broke the surface
  EXPECT_LT(lo.y, surface);  // and floats in it, not above it
}

// A cork of density 800 dropped onto a light oil (600, the scene's) over water
// (1000) sinks through the oil and comes to rest on the water: partly in each.
// With the built-in oil of 900 a cork of 960 or 980 stays in the oil, held by
// the rest state's yield stress (MODEL.md section 4).
TEST(Bodies, ABodyBetweenTwoFluidDensitiesRestsAtTheirInterface) {
  WorldConfig c = load_scene("interface_float").config;
  c.threads = 2;
  World w(c);
  run_seconds(w, 7.0);
  const Vec2 before = w.bodies()[0].position;
  run_seconds(w, 1.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  const int water = material_index("water"), oil = material_index("oil");
  const BodyState& cork = w.bodies()[0];
  // The interface and the oil's surface, away from the cork.
  float water_top = 0, oil_top = 0;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    if (std::fabs(w.x()[i] - cork.position.x) < 0.3f) continue;
    const int m = w.material_index()[i];
    if (m == water) water_top = std::max(water_top, w.y()[i]);
    if (m == oil) oil_top = std::max(oil_top, w.y()[i]);
  }
  Vec2 lo, hi;
  w.body_bounds(0, &lo, &hi);
  EXPECT_LT(lo.y, water_top);  // in the water
  EXPECT_GT(hi.y, water_top);  // and in the oil above it
  EXPECT_LT(hi.y, oil_top);    // under the oil's surface: it sank through the oil
  // At rest: over the last second it moved less than a centimetre, as the
  // floating boxes above. Its velocity is no measure of that: at rest it
  // reads the contacts' impulse of one substep over the body's mass, which
  // the boundary's pull takes back the next (MODEL.md section 4, item 10).
  EXPECT_LT(std::hypot(cork.position.x - before.x, cork.position.y - before.y), 0.01f);
}

TEST(Bodies, ATiltedPlankSettlesFlat) {
  WorldConfig c = load_scene("plank").config;
  c.threads = 2;
  World w(c);
  EXPECT_NEAR(w.bodies()[0].angle, 0.3f, 1e-6f);  // dropped tilted
  run_seconds(w, 8.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  const BodyState& plank = w.bodies()[0];
  EXPECT_LT(std::fabs(std::sin(plank.angle)), 0.03f);  // flat (either face up)
  const float surface = free_surface(w, 0.65f);
  EXPECT_LT(plank.position.y - plank.def.half_extents.y, surface);  // floats in the water
  EXPECT_GT(plank.position.y + plank.def.half_extents.y, surface);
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
    const Vec2d p = linear_momentum_with_boxes(w);
    return std::array<double, 3>{p.x, p.y, w.bodies()[0].angular_velocity};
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

// The sandbox's mouse joint pulls the grabbed point to the cursor and holds it there.
TEST(Bodies, AGrabbedBodyFollowsItsTarget) {
  WorldConfig c = make_config(2.0f, 2.0f);
  c.bodies.push_back(box("crate", {1.0f, 0.5f}, {0.1f, 0.1f}, 500));
  World w(c);
  EXPECT_EQ(w.body_at({1.05f, 0.45f}), 0);
  EXPECT_EQ(w.body_at({1.5f, 1.5f}), -1);
  BodyGrab grab;
  grab.active = true;
  grab.body = 0;
  grab.local_anchor = {0.05f, 0.0f};  // off-centre: it hangs from there
  grab.target = {1.2f, 1.4f};
  w.set_body_grab(grab);
  run_seconds(w, 3.0);
  ASSERT_FALSE(w.failed());
  const BodyState& b = w.bodies()[0];
  const Vec2 anchor = b.position + rotate(grab.local_anchor, b.angle);
  // Held against gravity by the spring: it sags g / stiffness = 8 cm below the target.
  EXPECT_NEAR(anchor.x, 1.2f, 0.02f);
  EXPECT_NEAR(anchor.y, 1.4f - 9.81f / grab.stiffness, 0.02f);
  w.set_body_grab({});
  run_seconds(w, 1.0);
  EXPECT_LT(w.bodies()[0].position.y, 0.2f);  // let go, it falls to the floor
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

// Box2D aborts on a box thinner than its linear slop: the World refuses it
// first, with a message, and so does every path that makes a body.
TEST(Bodies, ABodyTooSmallForBox2DIsRefusedNotAnAbort) {
  BodyDef thin = box("thin", {0.5f, 0.5f}, {0.1f, 0.001f}, 500);  // 0.2 x 0.002 m
  EXPECT_NE(body_problem(thin).find("Box2D's linear slop"), std::string::npos);
  WorldConfig c = make_config(1.0f, 1.0f);
  c.bodies.push_back(thin);
  EXPECT_THROW(World{c}, std::invalid_argument);
  World w(make_config(1.0f, 1.0f));
  EXPECT_THROW(w.add_body(thin), std::invalid_argument);
  EXPECT_TRUE(w.bodies().empty());
  BodyDef smallest = box("smallest", {0.5f, 0.5f}, {0.0025f, 0.0025f}, 500);  // 5 mm: allowed
  EXPECT_EQ(body_problem(smallest), "");
  w.add_body(smallest);
  w.step();
  EXPECT_FALSE(w.failed());
  BodyDef negative = box("negative", {0.5f, 0.5f}, {0.05f, 0.05f}, -5);  // the panel's density
  EXPECT_EQ(body_problem(negative), "density must be > 0");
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
