// The vectorised passes against the plain scalar reference implementation of
// each (src/sim/*_reference.cpp), on the same state: equal to float rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ooze/scene.hpp"
#include "sim/world_state.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

// A world in motion, stopped at the start of a substep: sorted, forces and
// prediction applied, as the passes see it.
World world_in_motion(const std::string& scene, int steps,
                      const std::vector<std::string>& overrides = {}) {
  World w(load_scene(scene, overrides).config);
  for (int k = 0; k < steps; ++k)
    w.step();
  EXPECT_FALSE(w.failed());
  detail::sort_by_cell(w.state());
  return w;
}

float substep_dt(const World& w) {
  return w.settings().time_step / static_cast<float>(std::max(1, w.last_substeps()));
}

class ReferencePasses : public ::testing::TestWithParam<const char*> {};

void expect_relaxation_matches_the_reference(World& w) {
  detail::WorldState& s = w.state();
  const float dt = substep_dt(w);
  const detail::NeighbourPassInputs in = detail::neighbour_pass_inputs(s);
  detail::find_body_boundaries(in, s.bodies.empty() ? nullptr : s.engine.get(), s.body_boundary);
  detail::relaxation_displacements_reference(in, s.body_boundary, s.relaxation, s.corrections, dt);
  const std::vector<float> ref_x = s.corrections.disp_x, ref_y = s.corrections.disp_y,
                           ref_p = s.relaxation.pressure;
  detail::relaxation_displacements(in, s.body_boundary, s.relaxation, s.padded, s.arena,
                                   s.corrections, dt);
  const size_t n = s.n();
  ASSERT_GT(n, 100u);
  EXPECT_LT(relative_difference(s.relaxation.pressure, ref_p, n), 1e-5);
  EXPECT_LT(relative_difference(s.corrections.disp_x, ref_x, n), 1e-4);
  EXPECT_LT(relative_difference(s.corrections.disp_y, ref_y, n), 1e-4);
}

TEST_P(ReferencePasses, RelaxationMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30);
  expect_relaxation_matches_the_reference(w);
}

// One iteration without normalisation: the paper's pass, which the reference
// implements as the paper writes it.
TEST_P(ReferencePasses, ThePapersRelaxationMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30, {"relaxation.normalised=false"});
  expect_relaxation_matches_the_reference(w);
}

TEST_P(ReferencePasses, RelaxationWithMirrorWallsMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30, {"domain.mirror_walls=true"});
  expect_relaxation_matches_the_reference(w);
}

// Where materials mix, the pair terms split in inverse proportion to mass
// instead of the pressure masses (and one material, where both are the paper's).
TEST_P(ReferencePasses, MassSplitRelaxationMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30,
                            {"relaxation.pressure_masses=false", "domain.mirror_walls=true"});
  expect_relaxation_matches_the_reference(w);
}

// The surface tension as the pressure's slope below the lattice density.
TEST_P(ReferencePasses, PressureAttractionRelaxationMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30,
                            {"relaxation.attraction=pressure", "domain.mirror_walls=true"});
  expect_relaxation_matches_the_reference(w);
}

TEST_P(ReferencePasses, ViscosityMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30);
  detail::WorldState& s = w.state();
  const float dt = substep_dt(w);
  const detail::NeighbourPassInputs in = detail::neighbour_pass_inputs(s);
  detail::VelocityChanges reference, vectorised;
  detail::viscosity_impulses_reference(in, reference, dt);
  detail::viscosity_impulses(in, s.padded, s.arena, vectorised, dt);
  const size_t n = s.n();
  EXPECT_LT(relative_difference(vectorised.dvx, reference.dvx, n), 1e-4);
  EXPECT_LT(relative_difference(vectorised.dvy, reference.dvy, n), 1e-4);
}

// The spring pass (springs.cpp) against springs_reference.cpp, from two
// copies of one world stopped at the start of a substep: the same springs
// (partners in the same order, rest lengths) and the same positions after.
// With newborns, a block of jelly is added first (its springs are made in
// this pass) and particles of the slime are removed (springs lose partners).
void expect_springs_match_the_reference(const WorldConfig& config, int steps,
                                        bool newborns_and_removals = false) {
  World vectorised(config), reference(config);
  for (int k = 0; k < steps; ++k) {
    vectorised.step();
    reference.step();
  }
  ASSERT_FALSE(vectorised.failed());
  if (newborns_and_removals) {
    WorldConfig block = make_config(2.0f, 1.5f);
    add_rectangle(block, material_index("jelly"), 1.2f, 0.8f, 1.5f, 1.0f);
    for (World* w : {&vectorised, &reference}) {
      ASSERT_EQ(w->add_particles(block.particles), block.particles.size());
      ASSERT_GT(w->remove_particles_in_circle({0.4f, 0.2f}, 0.1f), 10u);
    }
  }
  // At the start of a substep, as the pass sees it: sorted, positions
  // predicted (which also sizes the corrections for the particles added).
  const float dt = substep_dt(vectorised);
  for (World* w : {&vectorised, &reference}) {
    detail::sort_by_cell(w->state());
    detail::predict_positions(w->state().p, w->state().corrections, w->state().threads_pool(), dt);
  }
  // Then the spring pass, and its displacements applied, as the springs stage does.
  detail::WorldState& v = vectorised.state();
  detail::relax_springs(detail::neighbour_pass_inputs(v), v.index_of_id, v.springs, v.padded,
                        v.arena, v.corrections, dt);
  detail::WorldState& r = reference.state();
  detail::relax_springs_reference(detail::neighbour_pass_inputs(r), r.index_of_id, r.springs,
                                  r.corrections, dt);
  for (detail::WorldState* s : {&v, &r})
    detail::apply_displacements(s->p, s->corrections, s->threads_pool());
  const detail::Springs::Flat a = vectorised.state().springs.flatten();
  const detail::Springs::Flat b = reference.state().springs.flatten();
  ASSERT_GT(a.partner.size(), 100u);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.partner, b.partner);
  ASSERT_EQ(a.rest.size(), b.rest.size());
  EXPECT_LT(relative_difference(a.rest, b.rest, a.rest.size()), 1e-6);
  const size_t n = vectorised.particle_count();
  const detail::Particles& pv = vectorised.state().p;
  const detail::Particles& pr = reference.state().p;
  EXPECT_LT(relative_difference(pv.x, pr.x, n), 1e-6);
  EXPECT_LT(relative_difference(pv.y, pr.y, n), 1e-6);
  EXPECT_LT(relative_difference(vectorised.state().corrections.disp_x,
                                reference.state().corrections.disp_x, n),
            1e-4);
  EXPECT_LT(relative_difference(vectorised.state().corrections.disp_y,
                                reference.state().corrections.disp_y, n),
            1e-4);
}

// Elastic (jelly) and plastic (clay) springs in the built-in scenes.
TEST(ReferencePasses, SpringsMatchTheScalarReferenceInJellyAndClay) {
  expect_springs_match_the_reference(load_scene("jelly_drop").config, 30);
  expect_springs_match_the_reference(load_scene("clay").config, 30);
}

// Slime (plastic, flowing), a newborn block of jelly, and removed partners.
TEST(ReferencePasses, SpringsMatchTheScalarReferenceWithNewbornsAndRemovals) {
  WorldConfig c = make_config(2.0f, 1.5f);
  add_rectangle(c, material_index("slime"), 0.0f, 0.0f, 0.8f, 0.5f);
  expect_springs_match_the_reference(c, 20, true);
}

// One fluid, two (the per-pair tables), bodies (the mirror boundary), and a
// viscous material whose damping limiter is on (honey_coil).
INSTANTIATE_TEST_SUITE_P(Scenes, ReferencePasses,
                         ::testing::Values("dam_break", "two_fluids", "floating_boxes",
                                           "honey_coil"));

}  // namespace
}  // namespace ooze::test
