// The relaxation policy (docs/MODEL.md section 9): the normalised pass holds
// where the paper's explicit pass blows up, iterations bring the fluid closer
// to rest, and both keep results independent of the thread count and of a
// save and load.
#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"

namespace ooze::test {
namespace {

// The dam break tank (3 x 2 m, a 1 x 1.2 m column) at spacing 0.01 (12,000
// particles), with a fixed substep count well past the paper's pass's
// acoustic bound: its adaptive count is 30 substeps per step.
WorldConfig fast_dam_break(bool normalised, int iterations = 1, int substeps = 8) {
  WorldConfig c = make_config(3.0f, 2.0f);
  c.settings.spacing = 0.01f;
  c.settings.h = kDefaultSmoothingRatio * c.settings.spacing;
  c.settings.substeps.fixed = substeps;
  c.settings.relaxation.normalised = normalised;
  c.settings.relaxation.iterations = iterations;
  add_rectangle(c, material_index("water"), 0.0f, 0.0f, 1.0f, 1.2f);
  return c;
}

// Kinetic plus potential energy above the floor, J per metre of depth.
double mechanical_energy(const World& w) {
  const double g = -w.settings().gravity.y, area = w.settings().spacing * w.settings().spacing;
  double e = 0;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    const double m = w.materials()[w.material_index()[i]].density * area;
    e += m * (0.5 * (w.vx()[i] * w.vx()[i] + w.vy()[i] * w.vy()[i]) + g * w.y()[i]);
  }
  return e;
}

TEST(RelaxationPolicy, ThePapersPassBlowsUpWhereTheNormalisedOneHolds) {
  World paper(fast_dam_break(false));
  run_seconds(paper, 1.0);
  EXPECT_TRUE(paper.failed());

  World normalised(fast_dam_break(true));
  // Released from rest, the column can only give up energy: viscosity, the
  // collisions and its own compression take it. More than it started with
  // would come from the solver.
  const double start = mechanical_energy(normalised);
  for (int k = 0; k < 60 && !normalised.failed(); ++k) {
    normalised.step();
    ASSERT_LE(mechanical_energy(normalised), start) << "step " << k + 1;
  }
  ASSERT_FALSE(normalised.failed()) << normalised.failure().reason;
  const WorldStats st = compute_stats(normalised);
  EXPECT_EQ(st.nan_count, 0u);
  EXPECT_EQ(st.outside_count, 0u);
}

TEST(RelaxationPolicy, IterationsBringTheFluidCloserToItsRestDensity) {
  // At 8 substeps a normalised pass moves each density only part of the way
  // to rest; further iterations converge towards the backward-Euler
  // relaxation, whose compression is the fluid's own.
  auto density_error = [](int iterations) {
    World w(fast_dam_break(true, iterations));
    run_seconds(w, 1.0);
    EXPECT_FALSE(w.failed());
    return compute_stats(w).density_error_mean;
  };
  const double one = density_error(1), three = density_error(3);
  EXPECT_LT(three, one);
}

// Chebyshev's acceleration converges to the same backward-Euler relaxation
// in fewer iterations: with as many iterations, the fluid ends closer to its
// rest density. Extrapolating the pressure increments must not make the
// relaxation a source of energy either: released from rest, the column's
// energy may only fall.
TEST(RelaxationPolicy, ChebyshevIterationsBringTheFluidCloserToRestWithoutAddingEnergy) {
  auto run = [](bool chebyshev) {
    WorldConfig c = fast_dam_break(true, 3);
    c.settings.relaxation.chebyshev = chebyshev;
    World w(c);
    const double start = mechanical_energy(w);
    double highest = start;
    for (int k = 0; k < 60 && !w.failed(); ++k) {
      w.step();
      highest = std::max(highest, mechanical_energy(w));
    }
    EXPECT_FALSE(w.failed()) << w.failure().reason;
    EXPECT_LE(highest, start) << (chebyshev ? "chebyshev" : "plain");
    return compute_stats(w).density_error_mean;
  };
  const double plain = run(false), chebyshev = run(true);
  EXPECT_LT(chebyshev, plain);
}

// A 1 m square of water at rest in zero gravity (2,500 particles), one step
// at the given substep count (0: adaptive); the relaxation's reported strength.
float strength_after_one_step(bool normalised, int substeps) {
  WorldConfig c = make_config(2.0f, 2.0f, {0, 0});
  c.settings.relaxation.normalised = normalised;
  c.settings.substeps.fixed = substeps;
  add_rectangle(c, material_index("water"), 0.5f, 0.5f, 1.5f, 1.5f);
  World w(c);
  EXPECT_EQ(w.relaxation_strength(), 1.0f);  // nothing relaxed yet
  w.step();
  EXPECT_FALSE(w.failed());
  return w.relaxation_strength();
}

TEST(RelaxationPolicy, StrengthReportsHowMuchTheNormalisationSoftensThePass) {
  // The paper's pass applies its pressures whole at any substep.
  EXPECT_EQ(strength_after_one_step(false, 4), 1.0f);
  // The adaptive count keeps a fluid at rest at the paper's limit, where the
  // normalised pass is the paper's (MODEL.md section 9).
  EXPECT_GT(strength_after_one_step(true, 0), 0.99f);
  // Far past that limit the pass is softened by 1 + 4 (dt^2 kappa - 0.35),
  // about 4 dt^2 kappa: twice the substeps, four times the strength, less
  // the offset (4.1 for the lattice's own density at 2 and 4 substeps).
  const float at2 = strength_after_one_step(true, 2), at4 = strength_after_one_step(true, 4);
  EXPECT_LT(at2, 0.1f);
  EXPECT_NEAR(at4 / at2, 4.0f, 0.5f);
}

TEST(RelaxationPolicy, SameStateHashFor1_2And3ThreadsWithIterations) {
  auto hash = [](int threads, bool chebyshev) {
    WorldConfig c = fast_dam_break(true, 3, 4);
    c.settings.relaxation.chebyshev = chebyshev;
    c.threads = threads;
    World w(c);
    for (int k = 0; k < 10; ++k)
      w.step();
    EXPECT_FALSE(w.failed());
    return w.state_hash();
  };
  for (const bool chebyshev : {false, true}) {
    const uint64_t one = hash(1, chebyshev);
    EXPECT_EQ(hash(2, chebyshev), one);
    EXPECT_EQ(hash(3, chebyshev), one);
  }
}

TEST(RelaxationPolicy, SaveLoadKeepsThePolicyAndContinuesBitIdentically) {
  // The paper's pass, iterated, at its own adaptive substep count.
  WorldConfig c = fast_dam_break(false, 2, 0);
  c.settings.relaxation.tolerance = 1.5f;
  c.settings.relaxation.chebyshev = true;
  c.settings.relaxation.attraction = AttractionLaw::kPressure;
  World straight(c);
  World first(c);
  for (int k = 0; k < 10; ++k) {
    straight.step();
    first.step();
  }
  World resumed = saved_and_loaded(first);
  EXPECT_EQ(resumed.settings().relaxation.iterations, 2);
  EXPECT_FALSE(resumed.settings().relaxation.normalised);
  EXPECT_FLOAT_EQ(resumed.settings().relaxation.tolerance, 1.5f);
  EXPECT_TRUE(resumed.settings().relaxation.chebyshev);
  EXPECT_EQ(resumed.settings().relaxation.attraction, AttractionLaw::kPressure);
  for (int k = 0; k < 10; ++k) {
    straight.step();
    resumed.step();
  }
  ASSERT_FALSE(straight.failed()) << straight.failure().reason;
  EXPECT_EQ(resumed.state_hash(), straight.state_hash());
}

}  // namespace
}  // namespace ooze::test
