// "points" blocks and save_scene: points load bit-exactly, their errors name
// file:line:col and path, and a saved world loads back into the same state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "ooze/scene.hpp"
#include "ooze/world.hpp"
#include "sim/world_state.hpp"

namespace ooze {
namespace {

std::vector<SceneIssue> issues_of(const std::string& text) {
  try {
    parse_scene(text, "test.json");
  } catch (const SceneLoadError& e) {
    return e.issues();
  }
  ADD_FAILURE() << "scene loaded but should not have:\n" << text;
  return {};
}

// The single issue text must produce, formatted.
std::string error_of(const std::string& text) {
  const auto issues = issues_of(text);
  std::string all;
  for (const auto& i : issues)
    all += "\n  " + i.format();
  EXPECT_EQ(issues.size(), 1u) << all;
  return issues.empty() ? std::string() : issues[0].format();
}

Scene parse_ok(const std::string& text, const std::string& origin = "test.json") {
  try {
    return parse_scene(text, origin);
  } catch (const SceneLoadError& e) {
    ADD_FAILURE() << e.what();
    return {};
  }
}

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// "%.9g": enough digits for any float. (JSON's "-0" is the integer 0: a
// negative zero needs a fraction.)
std::string nine(float f) {
  if (f == 0 && std::signbit(f)) return "-0.0";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", static_cast<double>(f));
  return buffer;
}

// ---- points blocks ------------------------------------------------------

TEST(ScenePoints, LoadExactlyOneParticlePerPoint) {
  // Awkward floats: none is a short decimal, some are on the domain's edges.
  std::vector<float> px, py, vx, vy;
  for (int i = 0; i < 50; ++i) {
    px.push_back(static_cast<float>(0.0137 + i * 0.0571));
    py.push_back(static_cast<float>(1.93 - i * 0.0383));
    vx.push_back(static_cast<float>(-1.0 / (i + 3)));
    vy.push_back(i % 2 ? -0.0f : static_cast<float>(i * 1e-7));
  }
  px[0] = 0.0f;
  py[1] = 2.0f;
  px[2] = 3.0f;
  std::string positions, velocities;
  for (std::size_t i = 0; i < px.size(); ++i) {
    positions += (i ? ", [" : "[") + nine(px[i]) + ", " + nine(py[i]) + "]";
    velocities += (i ? ", [" : "[") + nine(vx[i]) + ", " + nine(vy[i]) + "]";
  }
  const std::string text =
      R"({"domain": {"width": 3, "height": 2}, "spacing": 0.5, "h": 0.6, "blocks": [
    {"shape": "points", "material": "honey", "positions": [)" +
      positions + R"(], "velocities": [)" + velocities + R"(]},
    {"shape": "points", "material": "oil", "positions": [[1, 1], [1, 1]], "velocity": [0.5, -2]}
  ]})";
  const Scene s = parse_ok(text);
  ASSERT_EQ(s.config.particles.size(), px.size() + 2);  // no lattice fill, spacing unused
  for (std::size_t i = 0; i < px.size(); ++i) {
    const ParticleInit& p = s.config.particles[i];
    EXPECT_EQ(bits(p.position.x), bits(px[i])) << i;
    EXPECT_EQ(bits(p.position.y), bits(py[i])) << i;
    EXPECT_EQ(bits(p.velocity.x), bits(vx[i])) << i;
    EXPECT_EQ(bits(p.velocity.y), bits(vy[i])) << i;
    EXPECT_EQ(p.material, 3);  // honey
  }
  // Without "velocities", "velocity" moves every point; coincident points are kept.
  for (std::size_t i = px.size(); i < px.size() + 2; ++i) {
    const ParticleInit& p = s.config.particles[i];
    EXPECT_EQ(p.material, 1);
    EXPECT_FLOAT_EQ(p.position.x, 1.0f);
    EXPECT_FLOAT_EQ(p.velocity.x, 0.5f);
    EXPECT_FLOAT_EQ(p.velocity.y, -2.0f);
  }
  EXPECT_EQ(s.used_materials, (std::vector<int>{1, 3}));
}

TEST(ScenePoints, AtRestWithoutAnyVelocity) {
  const Scene s = parse_ok(R"({"domain": {"width": 3, "height": 2},
    "blocks": [{"shape": "points", "material": "water", "positions": [[0.5, 0.25]]}]})");
  ASSERT_EQ(s.config.particles.size(), 1u);
  EXPECT_EQ(s.config.particles[0].velocity.x, 0.0f);
  EXPECT_EQ(s.config.particles[0].velocity.y, 0.0f);
}

TEST(ScenePoints, ComeInBlockOrderAmongOtherBlocks) {
  const Scene s = parse_ok(R"({"domain": {"width": 3, "height": 2}, "blocks": [
    {"shape": "rectangle", "material": "water", "min": [0, 0], "max": [0.04, 0.02]},
    {"shape": "points", "material": "oil", "positions": [[2, 1]]},
    {"shape": "circle", "material": "water", "center": [1, 1], "radius": 0.001}]})");
  ASSERT_EQ(s.config.particles.size(), 4u);
  EXPECT_EQ(s.config.particles[2].material, 1);
  EXPECT_FLOAT_EQ(s.config.particles[2].position.x, 2.0f);
  EXPECT_FLOAT_EQ(s.config.particles[3].position.x, 1.0f);
}

TEST(ScenePoints, VelocitiesOfTheWrongLength) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
 "blocks": [{"shape": "points", "material": "water",
   "positions": [[1, 1], [2, 1]],
   "velocities": [[0, 0]]}]})";
  EXPECT_EQ(error_of(text),
            "test.json:4:18: blocks[0].velocities: must have one velocity per position (2), got 1");
}

TEST(ScenePoints, PointOutsideTheDomainIsNamedByIndex) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
 "blocks": [{"shape": "points", "material": "water",
   "positions": [[1, 1], [2, 1],
                 [3.5, 1]]}]})";
  EXPECT_EQ(error_of(text),
            "test.json:4:18: blocks[0].positions[2]: lies outside the domain [0, 3] x [0, 2], got "
            "[3.5, 1]");
}

TEST(ScenePoints, ManyPointsOutsideAreCounted) {
  std::string positions = "[1, 1]";
  for (int i = 0; i < 12; ++i)
    positions += ", [1, -" + std::to_string(i + 1) + "]";
  const auto issues = issues_of(R"({"domain": {"width": 3, "height": 2},
    "blocks": [{"shape": "points", "material": "water", "positions": [)" +
                                positions + "]}]}");
  ASSERT_EQ(issues.size(), 11u);
  EXPECT_EQ(issues[0].path, "blocks[0].positions");
  EXPECT_EQ(issues[0].message,
            "12 points lie outside the domain [0, 3] x [0, 2] (the first 10 are listed)");
  EXPECT_EQ(issues[1].path, "blocks[0].positions[1]");
  EXPECT_EQ(issues[10].path, "blocks[0].positions[10]");
}

TEST(ScenePoints, PositionThatIsNotAnArray) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
 "blocks": [{"shape": "points", "material": "water",
   "positions": [[1, 1], 7, [2, 1]]}]})";
  EXPECT_EQ(error_of(text),
            "test.json:3:26: blocks[0].positions[1]: must be an array of 2 numbers [x, y], got 7");
}

TEST(ScenePoints, OtherErrors) {
  const auto block = [](const std::string& members) {
    return R"({"domain": {"width": 3, "height": 2}, "blocks": [{"shape": "points", )" + members +
           "}]}";
  };
  EXPECT_EQ(error_of(block(R"("material": "water")")),
            "test.json:1:50: blocks[0]: missing required key \"positions\"");
  EXPECT_EQ(error_of(block(R"("material": "water", "positions": {"x": 1})")),
            "test.json:1:104: blocks[0].positions: must be an array of [x, y] points, got an "
            "object");
  EXPECT_EQ(error_of(block(R"("material": "water", "positions": [])")),
            "test.json:1:104: blocks[0].positions: must contain at least one point, got an empty "
            "array");
  EXPECT_EQ(
      error_of(block(R"("material": "water", "positions": [[1, 1]], "velocities": 3)")),
      "test.json:1:128: blocks[0].velocities: must be an array of [vx, vy] velocities, got 3");
  EXPECT_EQ(
      error_of(block(R"("material": "water", "positions": [[1, 1]], "velocities": [[1, "a"]])")),
      "test.json:1:133: blocks[0].velocities[0][1]: must be a number, got string \"a\"");
  EXPECT_EQ(
      error_of(block(
          R"("material": "water", "positions": [[1, 1]], "velocities": [[1, 0]], "velocity": [0, 1])")),
      "test.json:1:138: blocks[0]: key \"velocity\" cannot be combined with \"velocities\" (a "
      "points block gives either one velocity for every point or one per point)");
  EXPECT_EQ(error_of(block(R"("material": "water", "positions": [[1, 1]], "radius": 1)")),
            "test.json:1:114: blocks[0]: key \"radius\" does not apply to a points block");
  EXPECT_EQ(error_of(R"({"domain": {"width": 3, "height": 2}, "blocks": [
    {"shape": "circle", "material": "water", "center": [1, 1], "radius": 0.1,
     "positions": [[1, 1]]}]})"),
            "test.json:3:6: blocks[0]: key \"positions\" does not apply to a circle block");
  EXPECT_EQ(error_of(block(R"("material": "wter", "positions": [[1, 1]])")),
            "test.json:1:82: blocks[0].material: unknown material \"wter\" (did you mean "
            "\"water\"?)");
}

TEST(ScenePoints, RespectTheParticleCap) {
  EXPECT_EQ(error_of(R"({"domain": {"width": 3, "height": 2}, "particle_cap": 3, "blocks": [
    {"shape": "points", "material": "water", "positions": [[1, 1], [2, 1]]},
    {"shape": "points", "material": "oil", "positions": [[1, 1], [2, 1]]}]})"),
            "test.json:1:68: blocks: the blocks make 4 particles, more than particle_cap 3");
  EXPECT_EQ(parse_ok(R"({"domain": {"width": 3, "height": 2}, "particle_cap": 4, "blocks": [
    {"shape": "points", "material": "water", "positions": [[1, 1], [2, 1]]},
    {"shape": "points", "material": "oil", "positions": [[1, 1], [2, 1]]}]})")
                .config.particles.size(),
            4u);
}

// ---- save_scene round trips ---------------------------------------------

struct ParticleKey {
  uint32_t x, y, vx, vy;
  std::string material;
  bool operator<(const ParticleKey& o) const {
    return std::tie(x, y, vx, vy, material) < std::tie(o.x, o.y, o.vx, o.vy, o.material);
  }
  bool operator==(const ParticleKey& o) const {
    return std::tie(x, y, vx, vy, material) == std::tie(o.x, o.y, o.vx, o.vy, o.material);
  }
};

std::vector<ParticleKey> particle_keys(const World& w) {
  std::vector<ParticleKey> keys;
  for (std::size_t i = 0; i < w.particle_count(); ++i)
    keys.push_back({bits(w.x()[i]), bits(w.y()[i]), bits(w.vx()[i]), bits(w.vy()[i]),
                    w.materials()[w.material_index()[i]].name});
  std::sort(keys.begin(), keys.end());
  return keys;
}

void expect_same_material(const Material& a, const Material& b) {
  SCOPED_TRACE(a.name);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(bits(a.color.r), bits(b.color.r));
  EXPECT_EQ(bits(a.color.g), bits(b.color.g));
  EXPECT_EQ(bits(a.color.b), bits(b.color.b));
  EXPECT_EQ(bits(a.density), bits(b.density));
  EXPECT_EQ(bits(a.stiffness), bits(b.stiffness));
  EXPECT_EQ(bits(a.near_stiffness), bits(b.near_stiffness));
  EXPECT_EQ(bits(a.surface_tension), bits(b.surface_tension));
  EXPECT_EQ(bits(a.viscosity_linear), bits(b.viscosity_linear));
  EXPECT_EQ(bits(a.viscosity_quadratic), bits(b.viscosity_quadratic));
  EXPECT_EQ(a.springs, b.springs);
  EXPECT_EQ(bits(a.spring_stiffness), bits(b.spring_stiffness));
  EXPECT_EQ(bits(a.yield_stretch), bits(b.yield_stretch));
  EXPECT_EQ(bits(a.yield_compress), bits(b.yield_compress));
  EXPECT_EQ(bits(a.plasticity_stretch), bits(b.plasticity_stretch));
  EXPECT_EQ(bits(a.plasticity_compress), bits(b.plasticity_compress));
  EXPECT_EQ(bits(a.tear_ratio), bits(b.tear_ratio));
  EXPECT_EQ(bits(a.friction), bits(b.friction));
  EXPECT_EQ(bits(a.stickiness), bits(b.stickiness));
  EXPECT_EQ(bits(a.stick_distance), bits(b.stick_distance));
}

void expect_same_vec(Vec2 a, Vec2 b, const char* what) {
  EXPECT_EQ(bits(a.x), bits(b.x)) << what << ".x: " << a.x << " vs " << b.x;
  EXPECT_EQ(bits(a.y), bits(b.y)) << what << ".y: " << a.y << " vs " << b.y;
}

// b, loaded from a's saved scene, holds a's state.
void expect_same_state(const World& a, const World& b) {
  const WorldSettings &sa = a.settings(), &sb = b.settings();
  EXPECT_EQ(bits(sa.width), bits(sb.width));
  EXPECT_EQ(bits(sa.height), bits(sb.height));
  expect_same_vec(sa.gravity, sb.gravity, "gravity");
  EXPECT_EQ(bits(sa.h), bits(sb.h));
  EXPECT_EQ(bits(sa.spacing), bits(sb.spacing));
  EXPECT_EQ(bits(sa.time_step), bits(sb.time_step));
  EXPECT_EQ(sa.substeps.fixed, sb.substeps.fixed);
  if (sa.substeps.fixed == 0) {
    EXPECT_EQ(sa.substeps.min, sb.substeps.min);
    EXPECT_EQ(sa.substeps.max, sb.substeps.max);
    EXPECT_EQ(bits(sa.substeps.cfl), bits(sb.substeps.cfl));
  }
  // The cap is raised to the particle count when it was lowered below it.
  EXPECT_EQ(std::max<int64_t>(sa.particle_cap, static_cast<int64_t>(a.particle_count())),
            sb.particle_cap);
  EXPECT_EQ(sa.seed, sb.seed);
  EXPECT_EQ(bits(sa.wall_friction), bits(sb.wall_friction));
  EXPECT_EQ(bits(sa.wall_stickiness), bits(sb.wall_stickiness));
  EXPECT_EQ(sa.mirror_walls, sb.mirror_walls);
  EXPECT_EQ(bits(sa.blowup_speed), bits(sb.blowup_speed));

  ASSERT_EQ(a.materials().size(), b.materials().size());
  for (std::size_t k = 0; k < a.materials().size(); ++k)
    expect_same_material(a.materials()[k], b.materials()[k]);
  for (std::size_t i = 0; i < a.materials().size(); ++i)
    for (std::size_t j = 0; j < a.materials().size(); ++j)
      EXPECT_EQ(bits(a.cohesion(static_cast<int>(i), static_cast<int>(j))),
                bits(b.cohesion(static_cast<int>(i), static_cast<int>(j))))
          << i << ", " << j;

  ASSERT_EQ(a.particle_count(), b.particle_count());
  const auto ka = particle_keys(a), kb = particle_keys(b);
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < ka.size(); ++i)
    if (!(ka[i] == kb[i])) ++mismatches;
  EXPECT_EQ(mismatches, 0u) << "of " << ka.size() << " particles";

  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  for (std::size_t k = 0; k < a.bodies().size(); ++k) {
    const BodyState &ba = a.bodies()[k], &bb = b.bodies()[k];
    SCOPED_TRACE(ba.def.name);
    if (!ba.def.name.empty()) {  // else a default name
      EXPECT_EQ(ba.def.name, bb.def.name);
    }
    EXPECT_EQ(ba.def.shape, bb.def.shape);
    expect_same_vec(ba.position, bb.position, "position");
    EXPECT_EQ(bits(ba.angle), bits(bb.angle));
    expect_same_vec(ba.linear_velocity, bb.linear_velocity, "linear_velocity");
    EXPECT_EQ(bits(ba.angular_velocity), bits(bb.angular_velocity));
    expect_same_vec(ba.def.half_extents, bb.def.half_extents, "half_extents");
    EXPECT_EQ(bits(ba.def.radius), bits(bb.def.radius));
    ASSERT_EQ(ba.def.vertices.size(), bb.def.vertices.size());
    for (std::size_t v = 0; v < ba.def.vertices.size(); ++v)
      expect_same_vec(ba.def.vertices[v], bb.def.vertices[v], "vertex");
    EXPECT_EQ(bits(ba.def.density), bits(bb.def.density));
    EXPECT_EQ(bits(ba.def.friction), bits(bb.def.friction));
    EXPECT_EQ(bits(ba.def.restitution), bits(bb.def.restitution));
    EXPECT_EQ(ba.def.dynamic, bb.def.dynamic);
    EXPECT_EQ(ba.def.particle_friction, bb.def.particle_friction);
    EXPECT_EQ(ba.def.stickiness, bb.def.stickiness);
  }

  ASSERT_EQ(a.obstacles().size(), b.obstacles().size());
  for (std::size_t k = 0; k < a.obstacles().size(); ++k) {
    const Obstacle &oa = a.obstacles()[k], &ob = b.obstacles()[k];
    EXPECT_EQ(oa.name, ob.name);
    EXPECT_EQ(oa.shape, ob.shape);
    expect_same_vec(oa.center, ob.center, "obstacle center");
    expect_same_vec(oa.half_extents, ob.half_extents, "obstacle half_extents");
    EXPECT_EQ(bits(oa.angle), bits(ob.angle));
    EXPECT_EQ(bits(oa.radius), bits(ob.radius));
    expect_same_vec(oa.a, ob.a, "obstacle a");
    expect_same_vec(oa.b, ob.b, "obstacle b");
    EXPECT_EQ(bits(oa.thickness), bits(ob.thickness));
    EXPECT_EQ(oa.friction, ob.friction);
    EXPECT_EQ(oa.stickiness, ob.stickiness);
  }
  ASSERT_EQ(a.drains().size(), b.drains().size());
  for (std::size_t k = 0; k < a.drains().size(); ++k) {
    const Drain &da = a.drains()[k], &db = b.drains()[k];
    EXPECT_EQ(da.name, db.name);
    EXPECT_EQ(da.shape, db.shape);
    expect_same_vec(da.center, db.center, "drain center");
    expect_same_vec(da.half_extents, db.half_extents, "drain half_extents");
    EXPECT_EQ(bits(da.radius), bits(db.radius));
  }
  // Sources: the same but for the schedule, which is now relative to the save.
  ASSERT_EQ(a.sources().size(), b.sources().size());
  for (std::size_t k = 0; k < a.sources().size(); ++k) {
    const Source &ra = a.sources()[k], &rb = b.sources()[k];
    EXPECT_EQ(ra.name, rb.name);
    EXPECT_EQ(a.materials()[ra.material].name, b.materials()[rb.material].name);
    expect_same_vec(ra.position, rb.position, "source position");
    expect_same_vec(ra.direction, rb.direction, "source direction");
    EXPECT_EQ(bits(ra.speed), bits(rb.speed));
    EXPECT_EQ(bits(ra.spread), bits(rb.spread));
    EXPECT_EQ(bits(ra.width), bits(rb.width));
    EXPECT_EQ(bits(ra.rate), bits(rb.rate));
    EXPECT_EQ(bits(ra.lifetime), bits(rb.lifetime));
  }
}

// Saves w, checks the text is a scene, and returns the world it loads into.
World reload(const World& w, const std::string& name) {
  const std::string text = save_scene(w, name);
  Scene s;
  try {
    s = parse_scene(text, name + "_saved.json");
  } catch (const SceneLoadError& e) {
    ADD_FAILURE() << e.what();
    throw;
  }
  EXPECT_EQ(s.name, name);
  return World(s.config);
}

class SceneRoundTrip : public testing::TestWithParam<std::string> {};

TEST_P(SceneRoundTrip, SavedWorldLoadsBackTheSame) {
  const Scene scene = load_scene(GetParam());
  World world(scene.config);
  for (int k = 0; k < 20; ++k)
    world.step();
  ASSERT_FALSE(world.failed());
  ASSERT_GT(world.particle_count(), 0u);
  const World loaded = reload(world, scene.name);
  expect_same_state(world, loaded);
  EXPECT_EQ(parse_scene(save_scene(world, scene.name), "x.json").used_materials,
            scene.used_materials);
}

INSTANTIATE_TEST_SUITE_P(Builtins, SceneRoundTrip,
                         testing::Values("dam_break", "two_fluids", "floating_boxes", "fountain",
                                         "dam_break_obstacle", "jelly_drop", "clay"),
                         [](const testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

// Every kind of thing the format has, off its defaults.
const char* kEverything = R"({
  "name": "everything",
  "domain": {"width": 2.7, "height": 1.9, "friction": 0.35, "stickiness": 2.5},
  "gravity": [0.3, -7.1],
  "time_step": 0.0125,
  "substeps": {"min": 2, "max": 40, "cfl": 0.33},
  "h": 0.07,
  "spacing": 0.0233,
  "particle_cap": 50000,
  "seed": 18446744073709551615,
  "blowup_speed": 77.7,
  "materials": [
    {"name": "oil", "density": 610.5, "color": [0.1, 0.2, 0.3]},
    {"name": "goo", "base": "honey", "density": 1234.5, "springs": "elastic", "tear_ratio": 1.7,
     "spring_stiffness": 30},
    {"name": "mud", "base": "clay", "friction": 0.9}
  ],
  "cohesion": [{"materials": ["water", "goo"], "value": 0.15},
               {"materials": ["mud", "oil"], "value": 0}],
  "blocks": [
    {"shape": "rectangle", "material": "water", "min": [0.05, 0.05], "max": [0.9, 0.6],
     "velocity": [0.4, 0]},
    {"shape": "circle", "material": "goo", "center": [1.8, 1.2], "radius": 0.12},
    {"shape": "polygon", "material": "mud", "vertices": [[1.2, 0.1], [1.6, 0.1], [1.4, 0.4]]},
    {"shape": "points", "material": "oil", "positions": [[2.5, 1.7], [2.45, 1.7]],
     "velocities": [[-1, 0], [0, -1.5]]}
  ],
  "sources": [
    {"name": "tap", "material": "oil", "position": [0.3, 1.7], "direction": [1, -0.5],
     "speed": 1.5, "spread": 0.2, "width": 0.07, "rate": 300, "limit": 1000, "lifetime": 9,
     "start": 0.1, "stop": 30},
    {"name": "late", "material": "mercury", "position": [2, 1.7], "rate": 100, "start": 50}
  ],
  "drains": [
    {"name": "hole", "shape": "circle", "center": [2.6, 0.1], "radius": 0.06},
    {"shape": "box", "center": [0.1, 1.8], "size": [0.1, 0.05]}
  ],
  "obstacles": [
    {"name": "shelf", "shape": "box", "center": [2.1, 0.9], "size": [0.5, 0.04], "angle": -0.25,
     "friction": 0.7, "stickiness": 1.5},
    {"shape": "circle", "center": [1.0, 1.1], "radius": 0.08},
    {"shape": "segment", "a": [0.2, 1.0], "b": [0.6, 0.85], "thickness": 0.025}
  ],
  "bodies": [
    {"name": "crate", "shape": "box", "size": [0.15, 0.1], "position": [0.5, 1.4], "angle": 0.3,
     "density": 450, "friction": 0.6, "restitution": 0.3, "particle_friction": 0.2,
     "velocity": [0.5, 0.2], "angular_velocity": 1.1},
    {"shape": "circle", "radius": 0.07, "position": [1.4, 1.5], "stickiness": 0.5},
    {"name": "wedge", "shape": "polygon", "position": [2.2, 1.5],
     "vertices": [[-0.1, -0.05], [0.1, -0.05], [0.02, 0.08]], "density": 800},
    {"name": "post", "shape": "box", "size": [0.05, 0.3], "position": [2.0, 0.15],
     "dynamic": false}
  ]
})";

TEST(SceneSave, EverythingRoundTrips) {
  World world(parse_ok(kEverything).config);
  for (int k = 0; k < 20; ++k)
    world.step();
  ASSERT_FALSE(world.failed());
  const World loaded = reload(world, "everything");
  expect_same_state(world, loaded);
  ASSERT_EQ(loaded.bodies().size(), 4u);
  EXPECT_EQ(loaded.bodies()[1].def.name, "body1");
  EXPECT_EQ(loaded.bodies()[2].def.vertices.size(), 3u);
  EXPECT_FALSE(loaded.bodies()[3].def.dynamic);
}

TEST(SceneSave, SourcesAreWrittenAsFromNow) {
  const std::string text = R"({"domain": {"width": 3, "height": 2}, "time_step": 0.05,
    "sources": [
      {"name": "a", "material": "water", "position": [1, 1], "rate": 100, "limit": 50,
       "start": 0.2, "stop": 3},
      {"name": "b", "material": "oil", "position": [2, 1], "rate": 100, "start": 2},
      {"name": "done", "material": "water", "position": [1, 1.5], "rate": 100, "stop": 0.3},
      {"name": "used_up", "material": "water", "position": [2, 1.5], "rate": 1000, "limit": 5}
    ]})";
  World world(parse_ok(text).config);
  for (int k = 0; k < 10; ++k)  // t = 0.5
    world.step();
  const int64_t emitted = world.state().source_state[0].emitted;
  ASSERT_GT(emitted, 0);
  ASSERT_LT(emitted, 50);
  ASSERT_EQ(world.state().source_state[3].emitted, 5);
  const Scene s = parse_scene(save_scene(world, "sources"), "sources.json");
  ASSERT_EQ(s.config.sources.size(), 2u);  // "done" and "used_up" will emit no more
  const Source& a = s.config.sources[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.start_time, 0.0f);
  EXPECT_NEAR(a.stop_time, 2.5f, 1e-5);
  EXPECT_EQ(a.limit, 50 - emitted);
  const Source& b = s.config.sources[1];
  EXPECT_EQ(b.name, "b");
  EXPECT_NEAR(b.start_time, 1.5f, 1e-5);
  EXPECT_EQ(b.stop_time, 0.0f);
  EXPECT_EQ(b.limit, 0);
  EXPECT_EQ(s.config.particles.size(), world.particle_count());
}

TEST(SceneSave, LiveEditsAndAddedThingsAreSaved) {
  World world(load_scene("dam_break").config);
  world.set_gravity({1.5f, -3.25f});
  Material honey = world.materials()[3];
  honey.viscosity_linear = 0.123f;
  world.set_material(3, honey);
  world.set_substeps({6, 1, 64, 0.4f});
  world.add_particles({{{2.5f, 1.5f}, {0.1f, 0.2f}, 3}});
  BodyDef unnamed;
  unnamed.shape = BodyDef::Shape::kCircle;
  unnamed.radius = 0.05f;
  unnamed.position = {2.5f, 1.0f};
  world.add_body(unnamed);
  BodyDef box;
  box.name = "body0";  // the default name of the unnamed one
  box.position = {2.0f, 1.5f};
  world.add_body(box);
  for (int k = 0; k < 5; ++k)
    world.step();
  world.set_particle_cap(10);  // below what the world holds
  const World loaded = reload(world, "edited");
  expect_same_state(world, loaded);
  EXPECT_EQ(loaded.settings().particle_cap, static_cast<int64_t>(world.particle_count()));
  EXPECT_EQ(loaded.settings().substeps.fixed, 6);
  EXPECT_EQ(loaded.bodies()[0].def.name, "body0_2");
  EXPECT_EQ(loaded.bodies()[1].def.name, "body0");
}

TEST(SceneSave, UnusedUnchangedBuiltinsAreLeftOut) {
  World world(load_scene("dam_break").config);
  const std::string text = save_scene(world, "dam");
  EXPECT_NE(text.find("\"name\": \"water\""), std::string::npos);
  EXPECT_EQ(text.find("\"name\": \"oil\""), std::string::npos);
  // One point per line, the file ends in a newline.
  EXPECT_NE(text.find("\n        [0.01, 0.01],\n"), std::string::npos) << text.substr(0, 2000);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find("\"name\": \"dam\""), 4u);
}

TEST(SceneSave, RefusesWhatTheFormatCannotHold) {
  WorldConfig c;
  c.materials = builtin_materials();
  c.materials[1].name = "water";
  EXPECT_THROW(save_scene(World(c), "x"), std::invalid_argument);
}

TEST(SceneSave, EmptyWorld) {
  const World world(parse_ok(R"({"domain": {"width": 1, "height": 1}})").config);
  const Scene s = parse_scene(save_scene(world, ""), "empty.json");
  EXPECT_EQ(s.name, "empty");
  EXPECT_TRUE(s.config.particles.empty());
}

}  // namespace
}  // namespace ooze
