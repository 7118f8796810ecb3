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

// max |a - b| over max |b|: the difference relative to the largest value.
double relative_difference(const std::vector<float>& a, const std::vector<float>& b, size_t n) {
  double diff = 0, scale = 0;
  for (size_t i = 0; i < n; ++i) {
    diff = std::max(diff, std::fabs(static_cast<double>(a[i]) - b[i]));
    scale = std::max(scale, std::fabs(static_cast<double>(b[i])));
  }
  return scale > 0 ? diff / scale : diff;
}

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
  detail::relaxation_displacements_reference(s, dt);
  const std::vector<float> ref_x = s.disp_x, ref_y = s.disp_y, ref_p = s.pressure;
  detail::relaxation_displacements(s, dt);
  const size_t n = s.n();
  ASSERT_GT(n, 100u);
  EXPECT_LT(relative_difference(s.pressure, ref_p, n), 1e-5);
  EXPECT_LT(relative_difference(s.disp_x, ref_x, n), 1e-4);
  EXPECT_LT(relative_difference(s.disp_y, ref_y, n), 1e-4);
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

TEST_P(ReferencePasses, ViscosityMatchesTheScalarReference) {
  World w = world_in_motion(GetParam(), 30);
  detail::WorldState& s = w.state();
  const float dt = substep_dt(w);
  detail::viscosity_impulses_reference(s, dt);
  const std::vector<float> ref_x = s.dvx, ref_y = s.dvy;
  detail::viscosity_impulses(s, dt);
  const size_t n = s.n();
  EXPECT_LT(relative_difference(s.dvx, ref_x, n), 1e-4);
  EXPECT_LT(relative_difference(s.dvy, ref_y, n), 1e-4);
}

// One fluid, two (the per-pair tables), bodies (the mirror boundary), and a
// viscous material whose damping limiter is on (honey_coil).
INSTANTIATE_TEST_SUITE_P(Scenes, ReferencePasses,
                         ::testing::Values("dam_break", "two_fluids", "floating_boxes",
                                           "honey_coil"));

}  // namespace
}  // namespace ooze::test
