// The checked invariants (src/sim/invariants.hpp): a healthy world passes
// them after substeps, and each broken on purpose is found and named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sim/invariants.hpp"
#include "sim/world_state.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

using detail::world_invariant_problem;

// Jelly (springs) beside water, stepped so that the grid, the spring rows and
// the padded copies are those of a real substep.
World stepped_world() {
  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("water"), 0.1f, 0.0f, 0.5f, 0.2f);
  add_rectangle(c, material_index("jelly"), 0.6f, 0.0f, 0.8f, 0.2f);
  World w(c);
  run_seconds(w, 0.1);
  return w;
}

bool names(const std::string& problem, const std::string& part) {
  return problem.find(part) != std::string::npos;
}

TEST(Invariants, AHealthyWorldKeepsThemAfterEverySubstep) {
  World w = stepped_world();
  EXPECT_EQ(world_invariant_problem(w.state()), "");
  for (int k = 0; k < 10; ++k) {
    w.step();
    ASSERT_EQ(world_invariant_problem(w.state()), "") << "after step " << k;
  }
}

TEST(Invariants, ADuplicateIdIsFound) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  s.p.id[5] = s.p.id[6];
  EXPECT_TRUE(names(world_invariant_problem(s), "duplicate id")) << world_invariant_problem(s);
}

TEST(Invariants, AParticleOutOfCellOrderIsFound) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  detail::sort_by_cell(s);
  ASSERT_EQ(detail::sort_problem(s), "");
  // Swap a particle of the first occupied cell with one of the last: the
  // index map is kept right, so only the order is wrong.
  const size_t last = s.n() - 1;
  ASSERT_NE(s.grid.particle_cell(0), s.grid.particle_cell(last));
  std::vector<uint32_t> order(s.n());
  for (size_t i = 0; i < s.n(); ++i)
    order[i] = static_cast<uint32_t>(i);
  std::swap(order[0], order[last]);
  s.p.permute(order, s.scratch, nullptr);
  detail::rebuild_id_index(s);
  EXPECT_TRUE(names(detail::sort_problem(s), "out of the grid's cell order"))
      << detail::sort_problem(s);
}

TEST(Invariants, ASpringToAParticleThatIsGoneIsFound) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  ASSERT_GT(s.springs.stored(), 0u);
  // Remove a spring's partner without the spring pass that would drop the
  // spring: what a removal that skipped it would leave.
  uint32_t partner = detail::kNoIndex;
  for (uint32_t a = 0; a < s.springs.ids() && partner == detail::kNoIndex; ++a)
    if (s.springs.row(a).count > 0) partner = s.springs.row(a).partner[0];
  std::vector<uint8_t> keep(s.n(), 1);
  keep[s.index_of_id[partner]] = 0;
  detail::remove_particles(s, keep);
  detail::rebuild_id_index(s);
  const std::string problem = world_invariant_problem(s);
  EXPECT_TRUE(names(problem, "partner " + std::to_string(partner) + " is gone")) << problem;
}

TEST(Invariants, OverwrittenPaddingIsFound) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  ASSERT_EQ(s.padded.x.size(), s.n() + 8);
  s.padded.x[s.n() + 3] = 0.5f;
  EXPECT_TRUE(names(world_invariant_problem(s), "padding of padded.x"))
      << world_invariant_problem(s);
}

TEST(Invariants, AScratchArrayStillLentIsFound) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  {
    detail::ScratchArena::Lease lease(s.arena, 2, s.n());
    EXPECT_TRUE(names(world_invariant_problem(s), "still lent")) << world_invariant_problem(s);
  }
  EXPECT_EQ(world_invariant_problem(s), "");
}

TEST(Invariants, ANonFiniteStateIsFoundUnlessTheWorldHasFailed) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  s.p.vy[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(names(world_invariant_problem(s), "not finite")) << world_invariant_problem(s);
  s.failed = true;  // a failed world keeps its NaN, reported as the failure
  EXPECT_EQ(world_invariant_problem(s), "");
}

TEST(Invariants, AMaterialPastTheTableIsFound) {
  World w = stepped_world();
  detail::WorldState& s = w.state();
  s.p.material[3] = static_cast<uint16_t>(s.nmat());
  EXPECT_TRUE(names(world_invariant_problem(s), "material index")) << world_invariant_problem(s);
}

// Where they are checked (the sanitizer build, OOZE_CHECK_INVARIANTS), a
// substep that leaves one broken stops the program and says which.
TEST(Invariants, ASubstepStopsOnABrokenInvariantWhereTheyAreChecked) {
  if (!detail::kCheckInvariants) GTEST_SKIP() << "built without OOZE_CHECK_INVARIANTS";
  World w = stepped_world();
  w.state().p.id[5] = w.state().p.id[6];
  EXPECT_DEATH(w.step(), "invariant broken");
}

}  // namespace
}  // namespace ooze::test
