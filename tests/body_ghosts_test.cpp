// The body boundary as ghost particles (BodyBoundaryModel::kGhosts,
// src/sim/body_ghosts.cpp): the pass with the ghosts as fixed particles of
// the fluid, a pool with a body held in it at rest under the softened
// pressure, momentum through the ghosts, the same bits for any thread count,
// and save/load.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/body_engine.hpp"
#include "sim/body_shape.hpp"
#include "sim/world_state.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

BodyDef held_box(Vec2 position, Vec2 half) {
  BodyDef b;
  b.name = "held";
  b.half_extents = half;
  b.position = position;
  b.density = 500;
  b.dynamic = false;
  return b;
}

BodyDef held_circle(Vec2 position, float radius) {
  BodyDef b = held_box(position, {radius, radius});
  b.shape = BodyDef::Shape::kCircle;
  b.radius = radius;
  return b;
}

// Water at h = 4.4 spacings with the tension in the pressure and the ghost
// boundary: the settings under which the table's boundary boils (MODEL.md
// section 4).
WorldConfig ghost_pool(const BodyDef& body, float cohesion = 1.0f) {
  WorldConfig c = make_config(2.4f, 1.0f);
  c.settings.h = 4.4f * c.settings.spacing;
  c.settings.relaxation.attraction = AttractionLaw::kPressure;
  c.settings.relaxation.body_boundary = BodyBoundaryModel::kGhosts;
  c.settings.relaxation.body_cohesion = cohesion;
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 2.4f, 0.5f);
  c.bodies.push_back(body);
  c.threads = 2;
  return c;
}

// The rest lattice inside body b within 2 h of its surface, in the world:
// the ghosts that meet the fluid and those their densities count.
std::vector<Vec2> lattice_inside(const BodyState& b, float spacing, float h) {
  const detail::BodyShape shape(b.def, 0.0f);
  const int n = static_cast<int>(std::ceil(shape.reach() / spacing)) + 1;
  std::vector<Vec2> out;
  for (int j = -n; j < n; ++j)
    for (int i = -n; i < n; ++i) {
      const Vec2 local{(i + 0.5f) * spacing, (j + 0.5f) * spacing};
      Vec2 normal;
      const float depth = -shape.distance(local, &normal);
      if (depth > 0 && depth < 2 * h) out.push_back(b.position + rotate(local, b.angle));
    }
  return out;
}

// A 0.2 m box at spacing 0.02 holds a 10 x 10 lattice at s/2, 3s/2, ...
// inside each side; at h = 0.088 all but the four points 0.09 deep meet the
// fluid, and the ghosts at the middle of a side count the lattice down to 2 h
// on their inner side: the whole box, at 0.19 deep, lies within h of them.
TEST(BodyGhosts, TheLatticeIsTheBodysRestLatticeWithinHOfItsSurface) {
  WorldSettings set;
  set.spacing = 0.02f;
  set.h = 0.088f;
  const detail::BodyGhostLattice box =
      detail::build_body_ghosts(held_box({0, 0}, {0.1f, 0.1f}), set);
  ASSERT_EQ(box.local.size(), 96u);
  for (const Vec2 p : box.local) {
    EXPECT_NEAR(std::remainder(p.x / 0.02f - 0.5f, 1.0f), 0.0f, 1e-4f);  // on the lattice
    EXPECT_NEAR(std::remainder(p.y / 0.02f - 0.5f, 1.0f), 0.0f, 1e-4f);
    EXPECT_GT(std::max(std::fabs(p.x), std::fabs(p.y)), 0.02f);  // the centre's four are out
  }
  // A ghost's own sums never count more than a whole lattice's.
  const float whole = lattice_density(set.h, set.spacing);
  for (const float rho : box.self_density)
    EXPECT_LT(rho, whole);
}

// The ghosts are the fluid continued into the body: the pass with them gives
// each particle the pressure and displacement that the scalar reference gives
// it in a world without the body, where the body's lattice is particles of
// the same water.
TEST(BodyGhosts, TheBoundaryIsThePassWithTheGhostsAsParticles) {
  for (const BodyDef& body :
       {held_box({1.2f, 0.4f}, {0.1f, 0.1f}), held_circle({1.2f, 0.4f}, 0.1f)}) {
    SCOPED_TRACE(body.shape == BodyDef::Shape::kCircle ? "circle" : "box");
    WorldConfig c = ghost_pool(body);
    c.settings.relaxation.normalised = false;  // the paper's pass: no scale per particle
    World with_body(c);
    run_seconds(with_body, 0.5);  // in motion: the pool settles round the body
    ASSERT_FALSE(with_body.failed());
    detail::WorldState& s = with_body.state();
    detail::sort_by_cell(s);
    const float dt = c.settings.time_step / static_cast<float>(with_body.last_substeps());
    const detail::NeighbourPassInputs in = detail::neighbour_pass_inputs(s);
    s.engine = std::make_unique<detail::BodyEngine>(s);  // as World::step makes it
    ASSERT_TRUE(detail::find_body_boundaries(in, s.engine.get(), s.body_boundary));
    detail::relaxation_displacements(in, s.body_boundary, s.relaxation, s.padded, s.arena,
                                     s.corrections, dt);

    WorldConfig lattice = c;
    lattice.bodies.clear();
    lattice.particles.clear();
    const size_t n = s.n();
    for (size_t i = 0; i < n; ++i)
      lattice.particles.push_back({{s.p.x[i], s.p.y[i]}, {0, 0}, s.p.material[i]});
    const std::vector<Vec2> ghosts =
        lattice_inside(with_body.bodies()[0], c.settings.spacing, c.settings.h);
    ASSERT_GT(ghosts.size(), 50u);
    for (const Vec2 g : ghosts)
      lattice.particles.push_back({g, {0, 0}, material_index("water")});
    World without_body(lattice);
    detail::WorldState& r = without_body.state();
    detail::sort_by_cell(r);
    const detail::NeighbourPassInputs ref_in = detail::neighbour_pass_inputs(r);
    detail::relaxation_displacements_reference(ref_in, r.body_boundary, r.relaxation, r.corrections,
                                               dt);
    // The reference's values for the fluid particles, by id, in the first
    // world's order (its ids are 0 to n - 1 in that order).
    std::vector<float> pressure(n), dx(n), dy(n);
    for (size_t k = 0; k < r.n(); ++k) {
      const uint32_t id = r.p.id[k];
      if (id >= n) continue;  // a ghost
      pressure[id] = r.relaxation.pressure[k];
      dx[id] = r.corrections.disp_x[k];
      dy[id] = r.corrections.disp_y[k];
    }
    size_t near_body = 0;
    for (size_t i = 0; i < n; ++i)
      near_body += std::hypot(s.p.x[i] - body.position.x, s.p.y[i] - body.position.y) < 0.25f;
    ASSERT_GT(near_body, 50u) << "particles within h of the body";
    EXPECT_LT(relative_difference(s.relaxation.pressure, pressure, n), 1e-5);
    EXPECT_LT(relative_difference(s.corrections.disp_x, dx, n), 1e-4);
    EXPECT_LT(relative_difference(s.corrections.disp_y, dy, n), 1e-4);
  }
}

// Under the softened pressure the table's boundary, which pushes with the
// particle's pressures alone, gives the pool energy beside a held box (0.35
// m/s rms at 4.4 spacings, MODEL.md section 4); with the ghosts, which make
// the boundary the energy's gradient, it settles as a pool without a body.
// At rest is slower than a particle spacing (0.02 m) per second.
TEST(BodyGhosts, APoolWithABodyHeldInItStaysAtRestUnderTheSoftenedPressure) {
  for (const BodyDef& body :
       {held_box({1.2f, 0.4f}, {0.1f, 0.1f}), held_circle({1.2f, 0.4f}, 0.1f)}) {
    SCOPED_TRACE(body.shape == BodyDef::Shape::kCircle ? "circle" : "box");
    World w(ghost_pool(body));
    run_seconds(w, 6.0);
    const double rms = rms_speed_over_steps(w, 120);
    ASSERT_FALSE(w.failed()) << w.failure().reason;
    EXPECT_LT(rms, 0.02) << "rms speed from 6 to 8 s, m/s";
  }
}

// Each (particle, ghost) pair gives the body the opposite of the particle's
// momentum change: a blob thrown at a free box in zero gravity keeps the
// total momentum.
TEST(BodyGhosts, MomentumOfParticlesAndBodyIsConserved) {
  WorldConfig c = make_config(4.0f, 4.0f, {0, 0});
  c.settings.h = 4.4f * c.settings.spacing;
  c.settings.relaxation.attraction = AttractionLaw::kPressure;
  c.settings.relaxation.body_boundary = BodyBoundaryModel::kGhosts;
  c.settings.relaxation.body_cohesion = 0.5f;
  add_circle(c, material_index("water"), {1.6f, 1.92f}, 0.12f, {2.0f, 0.0f});
  BodyDef target = held_box({2.3f, 2.05f}, {0.1f, 0.1f});
  target.dynamic = true;
  target.density = 800;
  c.bodies.push_back(target);
  World w(c);
  const Vec2d before = linear_momentum_with_boxes(w);
  run_seconds(w, 1.0);
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  const Vec2d after = linear_momentum_with_boxes(w);
  EXPECT_GT(std::fabs(w.bodies()[0].linear_velocity.x), 0.1f) << "the blob hit the box";
  // Float rounding of the pair sums: a part in a thousand of the blob's.
  EXPECT_NEAR(after.x, before.x, 1e-3 * std::fabs(before.x));
  EXPECT_NEAR(after.y, before.y, 1e-3 * std::fabs(before.x));
}

TEST(BodyGhosts, SameBitsForAnyThreadCount) {
  auto hash = [](int threads) {
    WorldConfig c = ghost_pool(held_box({0.6f, 0.7f}, {0.1f, 0.1f}), 0.5f);
    c.bodies[0].dynamic = true;  // dropped into the pool
    c.bodies.push_back(held_circle({1.6f, 0.45f}, 0.12f));
    c.threads = threads;
    World w(c);
    for (int k = 0; k < 30; ++k)
      w.step();
    EXPECT_FALSE(w.failed());
    return w.state_hash();
  };
  const uint64_t one = hash(1);
  EXPECT_EQ(hash(2), one);
  EXPECT_EQ(hash(3), one);
}

TEST(BodyGhosts, SaveLoadKeepsTheBoundaryAndContinuesBitIdentically) {
  WorldConfig c = ghost_pool(held_box({0.6f, 0.7f}, {0.1f, 0.1f}), 0.3f);
  c.bodies[0].dynamic = true;
  World straight(c);
  World first(c);
  for (int k = 0; k < 20; ++k) {
    straight.step();
    first.step();
  }
  World resumed = saved_and_loaded(first);
  EXPECT_EQ(resumed.settings().relaxation.body_boundary, BodyBoundaryModel::kGhosts);
  EXPECT_FLOAT_EQ(resumed.settings().relaxation.body_cohesion, 0.3f);
  for (int k = 0; k < 20; ++k) {
    straight.step();
    resumed.step();
  }
  ASSERT_FALSE(straight.failed()) << straight.failure().reason;
  EXPECT_EQ(resumed.state_hash(), straight.state_hash());
}

TEST(BodyGhosts, NeedsOneIteration) {
  WorldConfig c = ghost_pool(held_box({1.2f, 0.4f}, {0.1f, 0.1f}));
  c.settings.relaxation.iterations = 2;
  EXPECT_THROW(World w(c), std::invalid_argument);
  c.settings.relaxation.iterations = 1;
  c.settings.relaxation.body_cohesion = 1.5f;
  EXPECT_THROW(World w(c), std::invalid_argument);
}

}  // namespace
}  // namespace ooze::test
