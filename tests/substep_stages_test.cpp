// The substep as a table of stages (src/sim/substep.cpp): the order of
// Algorithm 1, and each stage run only where the world needs it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.hpp"

namespace ooze::test {
namespace {

double milliseconds_of(const World& w, const std::string& name) {
  for (const StageTiming& t : w.stage_timings())
    if (t.name == name) return t.milliseconds;
  ADD_FAILURE() << "no stage named " << name;
  return -1;
}

World water_block() {
  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("water"), 0.2f, 0.0f, 0.6f, 0.3f);
  return World(c);
}

// Algorithm 1 with the neighbour sort moved to the front: forces and
// viscosity change velocities before the prediction, springs and the
// relaxation move the predicted positions, and the velocity comes last.
TEST(StageTable, StagesRunInTheOrderOfAlgorithmOne) {
  World w = water_block();
  std::vector<std::string> names;
  for (const StageTiming& t : w.stage_timings())
    names.push_back(t.name);
  const std::vector<std::string> expected = {"emit",       "grid",       "forces",     "viscosity",
                                             "predict",    "springs",    "relaxation", "bodies",
                                             "projection", "collisions", "velocity"};
  EXPECT_EQ(names, expected);
}

TEST(StageTable, AStageRunsOnlyWhereTheWorldNeedsIt) {
  World water = water_block();
  run_seconds(water, 0.1);
  EXPECT_GT(milliseconds_of(water, "relaxation"), 0);
  EXPECT_GT(milliseconds_of(water, "viscosity"), 0);   // water's linear viscosity is not zero
  EXPECT_EQ(milliseconds_of(water, "springs"), 0);     // no spring material in the world
  EXPECT_EQ(milliseconds_of(water, "bodies"), 0);      // no bodies
  EXPECT_EQ(milliseconds_of(water, "projection"), 0);  // off unless a scene asks for it

  WorldConfig c = make_config(1.0f, 1.0f);
  add_rectangle(c, material_index("jelly"), 0.3f, 0.0f, 0.5f, 0.2f);
  World jelly(c);
  run_seconds(jelly, 0.1);
  EXPECT_GT(milliseconds_of(jelly, "springs"), 0);

  jelly.reset_stage_timings();
  EXPECT_EQ(jelly.timed_substeps(), 0);
  EXPECT_EQ(milliseconds_of(jelly, "springs"), 0);
}

}  // namespace
}  // namespace ooze::test
