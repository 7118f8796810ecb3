// Elastic springs give a material memory of its shape; plastic springs let it
// keep a new one (Clavet et al. 2005 section 5).
#include <gtest/gtest.h>

#include "ooze/scene.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

struct Box {
  float width, height;
};

Box bounds(const World& w) {
  const WorldStats st = compute_stats(w);
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (const MaterialStats& m : st.materials) {
    if (m.count == 0) continue;
    x0 = std::min(x0, m.min.x);
    x1 = std::max(x1, m.max.x);
    y0 = std::min(y0, m.min.y);
    y1 = std::max(y1, m.max.y);
  }
  return {x1 - x0, y1 - y0};
}

TEST(Springs, JellyBlobSpringsBackAfterAnImpact) {
  World w(load_scene("jelly_drop").config);
  const Box start = bounds(w);
  EXPECT_GT(w.particle_count(), 0u);
  float widest = 0;
  for (int k = 0; k < 180 && !w.failed(); ++k) {  // 3 s: fall, impact, bounce, rest
    w.step();
    widest = std::max(widest, bounds(w).width);
  }
  ASSERT_FALSE(w.failed()) << w.failure().reason;
  EXPECT_GT(w.spring_count(), w.particle_count());  // a spring network was made
  EXPECT_GT(widest, start.width * 1.05f);           // the impact squashed it
  const Box end = bounds(w);
  EXPECT_NEAR(end.width, start.width, 0.08f * start.width);
  EXPECT_NEAR(end.height, start.height, 0.08f * start.height);
}

// How far the middle of a block's top lies below its top near the ends.
float dent(const World& w) {
  float middle = 0, ends = 0;
  for (size_t i = 0; i < w.particle_count(); ++i) {
    const float x = w.x()[i], y = w.y()[i];
    if (std::fabs(x - 1.0f) < 0.04f) middle = std::max(middle, y);
    if (std::fabs(x - 0.75f) < 0.04f || std::fabs(x - 1.25f) < 0.04f) ends = std::max(ends, y);
  }
  return ends - middle;
}

struct Dent {
  float made;  // dent while pushed, beyond the settled shape
  float kept;  // dent left 1.5 s after letting go
};

// Pushes down on the middle of a settled block's top, lets go, and measures.
Dent push_dent(const std::string& material, float smoothing_ratio = kDefaultSmoothingRatio) {
  WorldConfig c = make_config(2.0f, 1.0f);
  c.settings.h = smoothing_ratio * c.settings.spacing;
  add_rectangle(c, material_index(material), 0.6f, 0.0f, 1.4f, 0.3f);
  World w(c);
  run_seconds(w, 0.5);
  UserForce push;
  push.active = true;
  push.center = {1.0f, 0.36f};
  push.radius = 0.16f;
  push.strength = 1500.0f;  // m/s^2 away from the centre: down into the block
  const float settled = dent(w);
  w.set_user_force(push);
  run_seconds(w, 0.4);
  const float pushed = dent(w);
  w.set_user_force({});
  run_seconds(w, 1.5);
  EXPECT_FALSE(w.failed());
  return {pushed - settled, dent(w) - settled};
}

TEST(Springs, ClayKeepsItsDentJellyDoesNot) {
  const Dent clay = push_dent("clay");
  const Dent jelly = push_dent("jelly");
  EXPECT_GT(clay.made, 0.03f);
  EXPECT_GT(jelly.made, 0.03f);
  EXPECT_GT(clay.kept, 0.5f * clay.made);    // clay flowed: most of the dent stays
  EXPECT_LT(jelly.kept, 0.2f * jelly.made);  // jelly springs back
}

// spring_stiffness is a modulus (m^2/s^2): the solver divides it by the rest
// lattice's sum_j (1 - q_j) r_j^2, so jelly is as stiff with 60 neighbours
// (h = 4.4 spacings) as with 24 (h = 3). Per pair unscaled, the larger
// neighbourhood would be 4.6 times stiffer and dent about half as far.
TEST(Springs, JellyIsAsStiffWhateverTheNeighbourCount) {
  const Dent few = push_dent("jelly", 3.0f);
  const Dent many = push_dent("jelly", 4.4f);
  EXPECT_GT(few.made, 0.03f);
  EXPECT_NEAR(many.made / few.made, 1.0, 0.2) << few.made << " against " << many.made;
}

}  // namespace
}  // namespace ooze::test
