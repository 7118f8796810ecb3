// Scene loading: the lattice fill, the materials table, --set overrides and,
// above all, the error messages (file, line, column, JSON path).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ooze/memory_budget.hpp"
#include "ooze/scene.hpp"
#include "ooze/world.hpp"
#include "scene/block_lattice.hpp"

namespace ooze {
namespace {

// Loads text that must fail and returns its issues.
std::vector<SceneIssue> issues_of(const std::string& text, const std::string& origin = "test.json",
                                  const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, origin, overrides);
  } catch (const SceneLoadError& e) {
    EXPECT_FALSE(e.issues().empty());
    EXPECT_NE(std::string(e.what()).find(e.issues()[0].format()), std::string::npos);
    return e.issues();
  }
  ADD_FAILURE() << "scene loaded but should not have:\n" << text;
  return {};
}

// The single issue text must produce, formatted.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  const auto issues = issues_of(text, "test.json", overrides);
  if (issues.size() != 1) {
    std::string all;
    for (const auto& i : issues)
      all += "\n  " + i.format();
    ADD_FAILURE() << "expected one issue, got " << issues.size() << ":" << all;
  }
  return issues.empty() ? std::string() : issues[0].format();
}

Scene parse_ok(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    return parse_scene(text, "test.json", overrides);
  } catch (const SceneLoadError& e) {
    ADD_FAILURE() << e.what();
    return {};
  }
}

int material_index(const Scene& s, const std::string& name) {
  for (std::size_t i = 0; i < s.config.materials.size(); ++i)
    if (s.config.materials[i].name == name) return static_cast<int>(i);
  return -1;
}

// A minimal valid scene with extra top-level members.
std::string minimal(const std::string& extra = "") {
  return "{\"domain\": {\"width\": 3, \"height\": 2}" + (extra.empty() ? "" : ", " + extra) + "}";
}

const char* kPool = R"({
  "name": "pool",
  "description": "A test pool",
  "domain": {"width": 3, "height": 2, "friction": 0.5},
  "gravity": [0, -9.81],
  "time_step": 0.01,
  "substeps": {"min": 2, "max": 16, "cfl": 0.3},
  "h": 0.05,
  "spacing": 0.02,
  "seed": 42,
  "materials": [
    {"name": "goo", "base": "honey", "color": [0.1, 0.9, 0.2], "density": 1200},
    {"name": "water", "viscosity_linear": 0.01, "springs": "elastic"},
    {"name": "ooze", "base": "goo", "tear_ratio": 2}
  ],
  "cohesion": [{"materials": ["water", "oil"], "value": 0.25}],
  "blocks": [
    {"shape": "rectangle", "material": "water", "min": [0, 0], "max": [1, 0.5], "velocity": [1, 0]},
    {"shape": "circle", "material": "goo", "center": [2, 1], "radius": 0.1}
  ],
  "sources": [{"name": "tap", "material": "mercury", "position": [1.5, 1.8], "rate": 100, "stop": 2}],
  "drains": [{"shape": "circle", "center": [2.9, 0.1], "radius": 0.05}],
  "obstacles": [
    {"shape": "box", "center": [1.5, 0.5], "size": [0.2, 0.4], "angle": 0.5, "friction": 0.9},
    {"shape": "segment", "a": [0, 1], "b": [1, 1.5]}
  ]
})";

// ---- valid scenes -------------------------------------------------------

TEST(SceneLoad, PoolLoadsWithHandCountedParticles) {
  const Scene s = parse_ok(kPool);
  EXPECT_EQ(s.name, "pool");
  EXPECT_EQ(s.description, "A test pool");
  const WorldSettings& w = s.config.settings;
  EXPECT_FLOAT_EQ(w.width, 3.0f);
  EXPECT_FLOAT_EQ(w.height, 2.0f);
  EXPECT_FLOAT_EQ(w.wall_friction, 0.5f);
  EXPECT_FLOAT_EQ(w.wall_stickiness, -1.0f);
  EXPECT_FALSE(w.mirror_walls);
  EXPECT_FLOAT_EQ(w.gravity.y, -9.81f);
  EXPECT_FLOAT_EQ(w.time_step, 0.01f);
  EXPECT_EQ(w.substeps.fixed, 0);
  EXPECT_EQ(w.substeps.min, 2);
  EXPECT_EQ(w.substeps.max, 16);
  EXPECT_FLOAT_EQ(w.substeps.cfl, 0.3f);
  EXPECT_FLOAT_EQ(w.spacing, 0.02f);
  EXPECT_EQ(w.seed, 42u);

  // Rectangle 1 x 0.5 at spacing 0.02: 50 x 25 points; circle of radius 5
  // spacings: the 81 lattice points with i^2 + j^2 <= 25.
  ASSERT_EQ(s.config.particles.size(), 50u * 25u + 81u);
  const ParticleInit& first = s.config.particles.front();
  EXPECT_NEAR(first.position.x, 0.01f, 1e-6);
  EXPECT_NEAR(first.position.y, 0.01f, 1e-6);
  EXPECT_FLOAT_EQ(first.velocity.x, 1.0f);
  EXPECT_EQ(first.material, 0);
  const ParticleInit& last_rect = s.config.particles[50 * 25 - 1];
  EXPECT_NEAR(last_rect.position.x, 0.99f, 1e-6);
  EXPECT_NEAR(last_rect.position.y, 0.49f, 1e-6);
  const ParticleInit& in_circle = s.config.particles.back();
  EXPECT_EQ(in_circle.material, material_index(s, "goo"));
  EXPECT_FLOAT_EQ(in_circle.velocity.x, 0.0f);
  EXPECT_NEAR(in_circle.position.y, 1.1f, 1e-6);  // the top of the circle

  ASSERT_EQ(s.config.sources.size(), 1u);
  EXPECT_EQ(s.config.sources[0].name, "tap");
  EXPECT_FLOAT_EQ(s.config.sources[0].rate, 100.0f);
  EXPECT_FLOAT_EQ(s.config.sources[0].speed, 2.0f);
  EXPECT_FLOAT_EQ(s.config.sources[0].stop_time, 2.0f);
  EXPECT_FLOAT_EQ(s.config.sources[0].direction.y, -1.0f);
  ASSERT_EQ(s.config.drains.size(), 1u);
  EXPECT_EQ(s.config.drains[0].shape, Drain::Shape::kCircle);
  ASSERT_EQ(s.config.obstacles.size(), 2u);
  EXPECT_EQ(s.config.obstacles[0].shape, Obstacle::Shape::kBox);
  EXPECT_FLOAT_EQ(s.config.obstacles[0].half_extents.x, 0.1f);
  EXPECT_FLOAT_EQ(s.config.obstacles[0].half_extents.y, 0.2f);
  EXPECT_FLOAT_EQ(*s.config.obstacles[0].friction, 0.9f);
  EXPECT_FALSE(s.config.obstacles[0].stickiness.has_value());
  EXPECT_EQ(s.config.obstacles[1].shape, Obstacle::Shape::kSegment);
  EXPECT_FLOAT_EQ(s.config.obstacles[1].b.y, 1.5f);
  EXPECT_FLOAT_EQ(s.config.obstacles[1].thickness, 0.02f);
}

TEST(SceneLoad, MaterialsTableBuiltinsFirstThenNewOnes) {
  const Scene s = parse_ok(kPool);
  const auto& builtins = builtin_materials();
  ASSERT_EQ(builtins.size(), 7u);
  ASSERT_EQ(s.config.materials.size(), 9u);
  for (std::size_t i = 0; i < builtins.size(); ++i)
    EXPECT_EQ(s.config.materials[i].name, builtins[i].name);
  EXPECT_EQ(s.config.materials[7].name, "goo");
  EXPECT_EQ(s.config.materials[8].name, "ooze");

  // The override of a built-in lands in that built-in, the rest untouched.
  const Material& water = s.config.materials[0];
  EXPECT_FLOAT_EQ(water.viscosity_linear, 0.01f);
  EXPECT_EQ(water.springs, SpringMode::kElastic);
  EXPECT_FLOAT_EQ(water.density, builtins[0].density);
  EXPECT_FLOAT_EQ(s.config.materials[3].viscosity_linear, builtins[3].viscosity_linear);

  // A new material inherits its base, then its own fields.
  const Material& goo = s.config.materials[7];
  const Material& honey = *find_builtin_material("honey");
  EXPECT_FLOAT_EQ(goo.density, 1200.0f);
  EXPECT_FLOAT_EQ(goo.color.g, 0.9f);
  EXPECT_FLOAT_EQ(goo.viscosity_linear, honey.viscosity_linear);
  EXPECT_FLOAT_EQ(goo.stickiness, honey.stickiness);
  // ... and a base may be a new material listed earlier.
  const Material& ooze = s.config.materials[8];
  EXPECT_FLOAT_EQ(ooze.density, 1200.0f);
  EXPECT_FLOAT_EQ(ooze.tear_ratio, 2.0f);
}

TEST(SceneLoad, UsedMaterialsAndCohesionIndices) {
  const Scene s = parse_ok(kPool);
  // water (listed, block), mercury (source), goo (listed, block), ooze (listed);
  // oil only appears in a cohesion entry.
  EXPECT_EQ(s.used_materials, (std::vector<int>{0, 2, 7, 8}));
  ASSERT_EQ(s.config.cohesion.size(), 1u);
  EXPECT_EQ(s.config.cohesion[0].a, 0);
  EXPECT_EQ(s.config.cohesion[0].b, 1);
  EXPECT_FLOAT_EQ(s.config.cohesion[0].value, 0.25f);
}

TEST(SceneLoad, DefaultsAndNameFromOrigin) {
  const Scene s = parse_scene(minimal(), "some/dir/tank.json");
  EXPECT_EQ(s.name, "tank");
  EXPECT_TRUE(s.description.empty());
  const WorldSettings& w = s.config.settings;
  EXPECT_FLOAT_EQ(w.gravity.x, 0.0f);
  EXPECT_FLOAT_EQ(w.gravity.y, -9.81f);
  EXPECT_FLOAT_EQ(w.time_step, 1.0f / 60.0f);
  EXPECT_FLOAT_EQ(w.spacing, 0.02f);
  EXPECT_FLOAT_EQ(w.h, kDefaultSmoothingRatio * 0.02f);
  EXPECT_EQ(w.particle_cap, 1000000);
  EXPECT_EQ(w.seed, 1u);
  EXPECT_FLOAT_EQ(w.blowup_speed, 100.0f);
  EXPECT_FLOAT_EQ(w.wall_friction, -1.0f);
  EXPECT_EQ(w.substeps.fixed, 0);
  EXPECT_EQ(w.substeps.max, SubstepPolicy{}.max);
  EXPECT_EQ(s.config.materials.size(), 7u);
  EXPECT_TRUE(s.used_materials.empty());
  EXPECT_TRUE(s.config.particles.empty());
  EXPECT_EQ(parse_ok(minimal("\"substeps\": 8")).config.settings.substeps.fixed, 8);
  EXPECT_EQ(parse_ok(minimal("\"substeps\": \"auto\"")).config.settings.substeps.fixed, 0);
}

TEST(SceneLoad, PolygonUsesEvenOddRuleOnTheBoundingBoxLattice) {
  // Right triangle of legs 1 at spacing 0.25: lattice points (i + 0.5) / 4 with
  // x + y < 1, i.e. i + j < 3: 1 + 2 + 3 = 6 points.
  const Scene s = parse_ok(R"({"domain": {"width": 2, "height": 2}, "h": 0.5, "spacing": 0.25,
    "blocks": [{"shape": "polygon", "material": "oil", "vertices": [[0, 0], [0, 1], [1, 0]]}]})");
  EXPECT_EQ(s.config.particles.size(), 6u);
  // A square with a square hole (drawn as one self-touching-free ring is not
  // possible, so use a concave "U" instead): 4 x 4 cells minus the 2 x 2 notch.
  const Scene u = parse_ok(R"({"domain": {"width": 2, "height": 2}, "h": 0.5, "spacing": 0.25,
    "blocks": [{"shape": "polygon", "material": "oil",
                "vertices": [[0, 0], [1, 0], [1, 1], [0.75, 1], [0.75, 0.5], [0.25, 0.5], [0.25, 1], [0, 1]]}]})");
  EXPECT_EQ(u.config.particles.size(), 16u - 4u);
}

TEST(SceneLoad, SegmentObstacleAndBoxDrain) {
  const Scene s = parse_ok(
      minimal(R"("drains": [{"name": "out", "shape": "box", "center": [1, 0], "size": [0.4, 0.2]}],
    "obstacles": [{"shape": "circle", "center": [1, 1], "radius": 0.3, "stickiness": 5}])"));
  ASSERT_EQ(s.config.drains.size(), 1u);
  EXPECT_EQ(s.config.drains[0].name, "out");
  EXPECT_FLOAT_EQ(s.config.drains[0].half_extents.x, 0.2f);
  EXPECT_FLOAT_EQ(s.config.drains[0].half_extents.y, 0.1f);
  ASSERT_EQ(s.config.obstacles.size(), 1u);
  EXPECT_FLOAT_EQ(s.config.obstacles[0].radius, 0.3f);
  EXPECT_FLOAT_EQ(*s.config.obstacles[0].stickiness, 5.0f);
}

TEST(SceneBodies, EachShapeLoadsIntoABodyDef) {
  const Scene s = parse_ok(R"({"domain": {"width": 3, "height": 2},
  "bodies": [
    {"name": "crate", "shape": "box", "size": [0.4, 0.2], "position": [1, 1], "angle": 0.5,
     "velocity": [1, -2], "angular_velocity": 3, "density": 800, "friction": 0.7,
     "restitution": 0.5, "particle_friction": 0.2, "stickiness": 4},
    {"shape": "circle", "radius": 0.15, "position": [2, 1.5]},
    {"name": "wedge", "shape": "polygon", "position": [2.5, 0.5], "dynamic": false,
     "vertices": [[0, 0], [0, 0.3], [0.2, 0.3], [0.3, 0]]}
  ]})");
  ASSERT_EQ(s.config.bodies.size(), 3u);
  const BodyDef& box = s.config.bodies[0];
  EXPECT_EQ(box.name, "crate");
  EXPECT_EQ(box.shape, BodyDef::Shape::kBox);
  EXPECT_FLOAT_EQ(box.half_extents.x, 0.2f);
  EXPECT_FLOAT_EQ(box.half_extents.y, 0.1f);
  EXPECT_FLOAT_EQ(box.position.x, 1.0f);
  EXPECT_FLOAT_EQ(box.position.y, 1.0f);
  EXPECT_FLOAT_EQ(box.angle, 0.5f);
  EXPECT_FLOAT_EQ(box.linear_velocity.x, 1.0f);
  EXPECT_FLOAT_EQ(box.linear_velocity.y, -2.0f);
  EXPECT_FLOAT_EQ(box.angular_velocity, 3.0f);
  EXPECT_FLOAT_EQ(box.density, 800.0f);
  EXPECT_FLOAT_EQ(box.friction, 0.7f);
  EXPECT_FLOAT_EQ(box.restitution, 0.5f);
  EXPECT_TRUE(box.dynamic);
  ASSERT_TRUE(box.particle_friction.has_value());
  EXPECT_FLOAT_EQ(*box.particle_friction, 0.2f);
  ASSERT_TRUE(box.stickiness.has_value());
  EXPECT_FLOAT_EQ(*box.stickiness, 4.0f);
  EXPECT_TRUE(box.vertices.empty());

  // Every default.
  const BodyDef& ball = s.config.bodies[1];
  const BodyDef defaults;
  EXPECT_EQ(ball.name, "body1");
  EXPECT_EQ(ball.shape, BodyDef::Shape::kCircle);
  EXPECT_FLOAT_EQ(ball.radius, 0.15f);
  EXPECT_FLOAT_EQ(ball.position.x, 2.0f);
  EXPECT_FLOAT_EQ(ball.position.y, 1.5f);
  EXPECT_FLOAT_EQ(ball.angle, 0.0f);
  EXPECT_FLOAT_EQ(ball.linear_velocity.x, 0.0f);
  EXPECT_FLOAT_EQ(ball.linear_velocity.y, 0.0f);
  EXPECT_FLOAT_EQ(ball.angular_velocity, 0.0f);
  EXPECT_FLOAT_EQ(ball.density, 500.0f);
  EXPECT_FLOAT_EQ(ball.friction, 0.4f);
  EXPECT_FLOAT_EQ(ball.restitution, 0.1f);
  EXPECT_FLOAT_EQ(ball.density, defaults.density);
  EXPECT_FLOAT_EQ(ball.friction, defaults.friction);
  EXPECT_FLOAT_EQ(ball.restitution, defaults.restitution);
  EXPECT_TRUE(ball.dynamic);
  EXPECT_FALSE(ball.particle_friction.has_value());
  EXPECT_FALSE(ball.stickiness.has_value());

  // Given clockwise, stored counter-clockwise from the same first vertex.
  const BodyDef& wedge = s.config.bodies[2];
  EXPECT_EQ(wedge.name, "wedge");
  EXPECT_EQ(wedge.shape, BodyDef::Shape::kPolygon);
  EXPECT_FALSE(wedge.dynamic);
  const std::vector<std::pair<float, float>> ccw = {{0, 0}, {0.3f, 0}, {0.2f, 0.3f}, {0, 0.3f}};
  ASSERT_EQ(wedge.vertices.size(), ccw.size());
  for (std::size_t i = 0; i < ccw.size(); ++i) {
    EXPECT_FLOAT_EQ(wedge.vertices[i].x, ccw[i].first) << i;
    EXPECT_FLOAT_EQ(wedge.vertices[i].y, ccw[i].second) << i;
  }
  // Bodies make no particles.
  EXPECT_TRUE(s.config.particles.empty());
}

TEST(SceneBodies, CounterClockwiseKeptAndStraightVerticesAllowed) {
  // Counter-clockwise stays as given; the straight vertex [0, -0.1] is allowed.
  const Scene s = parse_ok(minimal(R"("bodies": [{"shape": "polygon", "position": [1, 1],
    "vertices": [[-0.1, -0.1], [0, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]}])"));
  ASSERT_EQ(s.config.bodies.size(), 1u);
  const auto& v = s.config.bodies[0].vertices;
  ASSERT_EQ(v.size(), 5u);
  EXPECT_FLOAT_EQ(v[1].x, 0.0f);
  EXPECT_FLOAT_EQ(v[3].y, 0.1f);
  // Touching the walls is inside; a rotated box is checked by its corners.
  EXPECT_EQ(parse_ok(minimal(R"("bodies": [{"shape": "box", "size": [0.2, 0.4],
    "position": [0.1, 0.2]}, {"shape": "circle", "radius": 1, "position": [2, 1]}])"))
                .config.bodies.size(),
            2u);
}

// ---- malformed scenes ---------------------------------------------------

TEST(SceneErrors, SyntaxErrorHasLineAndColumn) {
  const std::string text = "{\n  \"domain\": {\"width\": 3, \"height\": 2},\n  \"h\": ,\n}";
  const auto issues = issues_of(text, "pool.json");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].origin, "pool.json");
  EXPECT_EQ(issues[0].line, 3);
  EXPECT_EQ(issues[0].column, 8);
  EXPECT_TRUE(issues[0].path.empty());
  const std::string f = issues[0].format();
  EXPECT_EQ(f.rfind("pool.json:3:8: syntax error: ", 0), 0u) << f;
  EXPECT_EQ(f.find("json.exception"), std::string::npos) << f;
  EXPECT_NE(f.find("unexpected ','"), std::string::npos) << f;
}

TEST(SceneErrors, SyntaxErrorAtEndOfInput) {
  const std::string f = error_of("{\"domain\": {\"width\": 3,\n \"height\": 2}");
  EXPECT_EQ(f.rfind("test.json:2:14: syntax error: ", 0), 0u) << f;
  EXPECT_NE(f.find("end of input"), std::string::npos) << f;
}

TEST(SceneErrors, NumberOverflowIsNotFinite) {
  const std::string f = error_of("{\"domain\": {\"width\": 3, \"height\": 2},\n \"h\": 1e999}");
  EXPECT_EQ(f, "test.json:2:7: h: number 1e999 is out of range (numbers must be finite)");
}

TEST(SceneErrors, UnknownKeyWithDidYouMean) {
  const std::string text = R"({
  "domain": {"width": 3, "height": 2},
  "materials": [
    {"name": "water", "viscosty_linear": 0.3}
  ]
})";
  EXPECT_EQ(error_of(text),
            "test.json:4:23: materials[0]: unknown key \"viscosty_linear\" "
            "(did you mean \"viscosity_linear\"?)");
  // A key too far from any known one gets no suggestion.
  EXPECT_EQ(error_of(minimal("\"flavour\": 1")), "test.json:1:39: unknown key \"flavour\"");
  EXPECT_EQ(error_of(minimal("\"gravty\": [0, 0]")),
            "test.json:1:39: unknown key \"gravty\" (did you mean \"gravity\"?)");
}

TEST(SceneErrors, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes in UTF-8 but one column; a byte-order mark is no column.
  EXPECT_EQ(
      error_of("{\"name\": \"\xC3\xA9t\xC3\xA9\", \"domain\": {\"width\": -1, \"height\": 2}}"),
      "test.json:1:37: domain.width: must be > 0, got -1");
  EXPECT_EQ(error_of("\xEF\xBB\xBF{\"domain\": {\"width\": -1, \"height\": 2}}"),
            "test.json:1:22: domain.width: must be > 0, got -1");
}

// Columns carry on along a line from one value to the next: a multi-byte
// character between two values still counts once, and a second line restarts.
TEST(SceneErrors, ColumnsStayRightAlongALongLineAndOnTheNext) {
  std::string line = "{\"name\": \"\xC3\xA9\", \"gravity\": [0, -9.81], \"domain\": {";
  const size_t width_column = line.size() - 1 + 10;  // "é" is 2 bytes, 1 column
  line += "\"width\": -1, \"height\": 2}";
  EXPECT_EQ(error_of(line + "}"),
            "test.json:1:" + std::to_string(width_column) + ": domain.width: must be > 0, got -1");
  EXPECT_EQ(error_of("{\"name\": \"\xC3\xA9\", \"domain\": {\"width\": 1, \"height\": 2},\n"
                     "\"\xC3\xA9\": 1}"),
            "test.json:2:1: unknown key \"\xC3\xA9\"");
}

TEST(SceneErrors, WrongTypeNamesExpectedType) {
  const std::string text = R"({
  "domain": {"width": "3", "height": 2}
})";
  EXPECT_EQ(error_of(text), "test.json:2:23: domain.width: must be a number, got string \"3\"");
  EXPECT_EQ(error_of(minimal("\"gravity\": 9.81")),
            "test.json:1:50: gravity: must be an array of 2 numbers [x, y], got 9.81");
  EXPECT_EQ(error_of(minimal("\"gravity\": [0, -9.81, 0]")),
            "test.json:1:50: gravity: must have 2 elements [x, y], got 3");
  EXPECT_EQ(error_of(minimal("\"particle_cap\": 2.5")),
            "test.json:1:55: particle_cap: must be an integer, got 2.5");
  EXPECT_EQ(error_of(minimal("\"materials\": {\"name\": \"water\"}")),
            "test.json:1:52: materials: must be an array, got an object");
}

TEST(SceneErrors, NegativeValue) {
  const std::string text = R"({
  "domain": {"width": 3, "height": 2},
  "materials": [
    {"name": "oil"},
    {"name": "water",
     "viscosity_linear": -1}
  ]
})";
  const auto issues = issues_of(text, "pool.json");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 6);
  EXPECT_EQ(issues[0].column, 26);
  EXPECT_EQ(issues[0].path, "materials[1].viscosity_linear");
  EXPECT_EQ(issues[0].format(),
            "pool.json:6:26: materials[1].viscosity_linear: must be >= 0, got -1");
}

TEST(SceneErrors, ZeroWhereStrictlyPositiveRequired) {
  EXPECT_EQ(error_of("{\"domain\": {\"width\": 0, \"height\": 2}}"),
            "test.json:1:22: domain.width: must be > 0, got 0");
  EXPECT_EQ(error_of(minimal("\"time_step\": 0")), "test.json:1:52: time_step: must be > 0, got 0");
  EXPECT_EQ(error_of(minimal("\"materials\": [{\"name\": \"oil\", \"color\": [0, 1.5, 0]}]")),
            "test.json:1:82: materials[0].color[1]: must be in [0, 1], got 1.5");
  EXPECT_EQ(error_of(minimal("\"materials\": [{\"name\": \"jelly\", \"tear_ratio\": 0.5}]")),
            "test.json:1:85: materials[0].tear_ratio: must be 0, or > 1, got 0.5");
}

TEST(SceneErrors, MissingDomainPointsAtEnclosingObject) {
  const std::string text = "\n  {\"h\": 0.05}";
  EXPECT_EQ(error_of(text), "test.json:2:3: missing required key \"domain\"");
  EXPECT_EQ(error_of("{\"domain\": {\"width\": 3}}"),
            "test.json:1:12: domain: missing required key \"height\"");
  EXPECT_EQ(error_of("[1, 2]"), "test.json:1:1: must be an object, got an array");
}

TEST(SceneErrors, SpacingMustBeBelowH) {
  EXPECT_EQ(error_of(minimal("\"h\": 0.05, \"spacing\": 0.05")),
            "test.json:1:61: spacing: must be < h (0.05), got 0.05");
  // h of a million spacings: its lattice sums took hours before the first step.
  EXPECT_EQ(error_of(minimal("\"h\": 0.06, \"spacing\": 1e-7")),
            "test.json:1:61: spacing: must be at least h / 32 (0.001875), got 1e-07");
  EXPECT_EQ(parse_ok(minimal("\"h\": 0.064, \"spacing\": 0.002")).config.settings.spacing, 0.002f);
}

TEST(SceneLoad, HAndSpacingFollowEachOtherAtTheDefaultRatio) {
  const WorldSettings only_spacing = parse_ok(minimal("\"spacing\": 0.01")).config.settings;
  EXPECT_FLOAT_EQ(only_spacing.spacing, 0.01f);
  EXPECT_FLOAT_EQ(only_spacing.h, kDefaultSmoothingRatio * 0.01f);
  const WorldSettings only_h = parse_ok(minimal("\"h\": 0.09")).config.settings;
  EXPECT_FLOAT_EQ(only_h.spacing, 0.09f / kDefaultSmoothingRatio);
  const WorldSettings both = parse_ok(minimal("\"h\": 0.09, \"spacing\": 0.02")).config.settings;
  EXPECT_FLOAT_EQ(both.h, 0.09f);
  EXPECT_FLOAT_EQ(both.spacing, 0.02f);
  // One override raises the resolution of a scene that gives only its spacing.
  const WorldSettings finer =
      parse_ok(minimal("\"spacing\": 0.02"), {"spacing=0.005"}).config.settings;
  EXPECT_FLOAT_EQ(finer.h, kDefaultSmoothingRatio * 0.005f);
}

TEST(SceneLoad, RelaxationPolicy) {
  const RelaxationPolicy defaults = parse_ok(minimal()).config.settings.relaxation;
  EXPECT_EQ(defaults.iterations, 1);
  EXPECT_TRUE(defaults.normalised);
  EXPECT_FALSE(defaults.chebyshev);
  EXPECT_EQ(defaults.projection_cell, 0.0f);
  EXPECT_TRUE(defaults.pressure_masses);
  EXPECT_TRUE(defaults.cohesion_repulsion);
  EXPECT_EQ(defaults.attraction, AttractionLaw::kPairs);
  EXPECT_EQ(defaults.body_boundary, BodyBoundaryModel::kTable);
  EXPECT_EQ(defaults.body_cohesion, 1.0f);
  const RelaxationPolicy ghosts =
      parse_ok(minimal(R"("relaxation": {"body_boundary": "ghosts", "body_cohesion": 0.25})"))
          .config.settings.relaxation;
  EXPECT_EQ(ghosts.body_boundary, BodyBoundaryModel::kGhosts);
  EXPECT_FLOAT_EQ(ghosts.body_cohesion, 0.25f);
  const RelaxationPolicy p =
      parse_ok(minimal(R"("relaxation": {"iterations": 3, "normalised": false, "tolerance": 2,)"
                       R"( "chebyshev": true, "projection_cell": 2.5, "pressure_masses": false,)"
                       R"( "cohesion_repulsion": false, "attraction": "pressure"})"))
          .config.settings.relaxation;
  EXPECT_EQ(p.attraction, AttractionLaw::kPressure);
  EXPECT_FALSE(p.pressure_masses);
  EXPECT_FALSE(p.cohesion_repulsion);
  EXPECT_FLOAT_EQ(p.projection_cell, 2.5f);
  EXPECT_EQ(p.iterations, 3);
  EXPECT_FALSE(p.normalised);
  EXPECT_FLOAT_EQ(p.tolerance, 2.0f);
  EXPECT_TRUE(p.chebyshev);
}

TEST(SceneErrors, ADomainTooSmallOrTooLargeForH) {
  // The World needs 2 h each way; check says so at "h" instead of run failing.
  EXPECT_EQ(error_of(minimal(), {"h=1.5"}),
            "--set h=1.5: h: must be at most half the domain's smaller side (1), got 1.5");
  // 3e5 m at h = 0.06 would be a grid of 1.7e8 cells (5 GB, 100 s a step).
  const std::string wide = error_of(minimal(), {"h=0.06", "domain.width=3e5"});
  EXPECT_NE(wide.find("domain: is too large for h = 0.06"), std::string::npos) << wide;
  EXPECT_NE(error_of(minimal(), {"domain.width=1e12"}).find("is too large"), std::string::npos);
}

TEST(SceneErrors, ABodyThinnerThanBox2DAllows) {
  const std::string text = R"({"domain": {"width": 2, "height": 2},
  "bodies": [{"shape": "box", "size": [0.2, 0.002], "position": [1, 1]}]})";
  EXPECT_EQ(error_of(text),
            "test.json:2:39: bodies[0].size: each side must be at least 0.005 m (Box2D's linear "
            "slop), got [0.2, 0.002]");
}

// A body's ghosts are built before the first step, and a surface of a
// kilometre at h = 32 spacings needs 33 million of them: refused, at "bodies".
TEST(SceneErrors, BodiesWhoseGhostsPassTheParticleLimit) {
  const std::string text = R"({"domain": {"width": 1310, "height": 1310}, "h": 0.32,
  "spacing": 0.01, "relaxation": {"body_boundary": "ghosts"},
  "bodies": [{"shape": "box", "size": [1300, 1300], "position": [655, 655], "dynamic": false}]})";
  EXPECT_EQ(error_of(text),
            "test.json:3:13: bodies: the scene needs up to 33463849 ghost particles for its "
            "bodies' surfaces (relaxation.body_boundary \"ghosts\"), more than 25000000");
  // The table needs none.
  EXPECT_EQ(parse_ok(text, {"relaxation.body_boundary=table"}).config.bodies.size(), 1u);
}

TEST(SceneErrors, AParticleCapBeyondTheMachine) {
  EXPECT_EQ(error_of(minimal(R"("particle_cap": 1000000000000)")),
            "test.json:1:55: particle_cap: must be in [1, 25000000], got 1000000000000");
}

TEST(SceneErrors, TooManyMaterials) {
  std::string list;
  for (int i = 0; i < 2000; ++i)
    list += (i ? ", " : "") + std::string("{\"name\": \"m") + std::to_string(i) + "\"}";
  const std::string e = error_of(minimal("\"materials\": [" + list + "]"));
  EXPECT_NE(e.find("materials: lists 2000 materials"), std::string::npos) << e;
}

TEST(SceneErrors, ANulByteIsRefusedWhereItStands) {
  const std::string text =
      std::string("{\"domain\": {\"width\": 3, \"height\": 2}}\n") + '\0' + " anything after it";
  EXPECT_EQ(error_of(text), "test.json:2:1: contains a NUL byte: a scene file is text");
}

TEST(SceneErrors, SubstepsBeyondTheMostAStepMayTake) {
  EXPECT_EQ(error_of(minimal(R"("substeps": 2000000000)")),
            "test.json:1:51: substeps: must be at most 10000, got 2000000000");
  EXPECT_EQ(error_of(minimal(R"("substeps": {"max": 20000})")),
            "test.json:1:59: substeps.max: must be at most 10000, got 20000");
}

TEST(SceneLoad, MirrorWallsAreADomainSetting) {
  EXPECT_TRUE(parse_ok(minimal(), {"domain.mirror_walls=true"}).config.settings.mirror_walls);
  EXPECT_NE(error_of(minimal(), {"domain.mirror_walls=1"})
                .find("domain.mirror_walls: must be true or false"),
            std::string::npos)
      << error_of(minimal(), {"domain.mirror_walls=1"});
}

TEST(SceneErrors, RelaxationOutOfRange) {
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"iterations": 0})")),
            "test.json:1:68: relaxation.iterations: must be in [1, 64], got 0");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"normalised": "yes"})")),
            "test.json:1:68: relaxation.normalised: must be true or false, got string \"yes\"");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"attraction": "pair"})")),
            "test.json:1:68: relaxation.attraction: must be one of \"pairs\" or \"pressure\", got "
            "string \"pair\" (did you mean \"pairs\"?)");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"body_boundary": "ghost"})")),
            "test.json:1:71: relaxation.body_boundary: must be one of \"table\" or \"ghosts\", got "
            "string \"ghost\" (did you mean \"ghosts\"?)");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"body_cohesion": 1.5})")),
            "test.json:1:71: relaxation.body_cohesion: must be in [0, 1], got 1.5");
  // The ghosts' pressures are applied whole in each pass: one iteration.
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"iterations": 2, "body_boundary": "ghosts"})")),
            "test.json:1:88: relaxation.body_boundary: \"ghosts\" needs relaxation.iterations 1, "
            "got 2");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"tolerance": 0.5})")),
            "test.json:1:67: relaxation.tolerance: must be >= 1, got 0.5");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"projection_cell": -1})")),
            "test.json:1:73: relaxation.projection_cell: must be >= 0, got -1");
  EXPECT_EQ(error_of(minimal(R"("relaxation": {"projection_cell": 0.5})")),
            "test.json:1:73: relaxation.projection_cell: must be 0 (off) or at least 1 (cells "
            "narrower than h hold too few particles for an even fill), got 0.5");
}

TEST(SceneErrors, EmptyBlock) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "blocks": [
    {"shape": "rectangle", "material": "water", "min": [0, 0], "max": [1, 1]},
    {"shape": "rectangle", "material": "water", "min": [0, 0], "max": [0.01, 1]}
  ]})";
  EXPECT_EQ(error_of(text), "test.json:4:5: blocks[1]: contains no particles at spacing 0.02");
}

TEST(SceneErrors, BlockOutsideDomain) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "blocks": [{"shape": "circle", "material": "water", "center": [2.95, 1], "radius": 0.2}]})";
  const std::string f = error_of(text);
  EXPECT_EQ(f.rfind("test.json:2:14: blocks[0]: lies outside the domain [0, 3] x [0, 2]", 0), 0u)
      << f;
}

TEST(SceneErrors, TooManyParticlesIsRefusedBeforeAllocating) {
  // 1e5 x 1e5 particles would need terabytes; the count alone refuses it.
  const std::string text =
      R"({"domain": {"width": 100, "height": 100}, "h": 0.03, "spacing": 0.001,
  "particle_cap": 1000,
  "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [100, 100]},
             {"shape": "rectangle", "material": "water", "min": [0, 0], "max": [0.01, 0.01]}]})";
  EXPECT_EQ(error_of(text),
            "test.json:3:13: blocks: the blocks make 10000000100 particles, more than "
            "particle_cap 1000");
  EXPECT_EQ(error_of(minimal(R"("particle_cap": 1000,
    "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [1, 1]}])")),
            "test.json:2:15: blocks: the blocks make 2500 particles, more than particle_cap 1000");
}

TEST(SceneErrors, UnknownMaterialName) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "blocks": [{"shape": "rectangle", "material": "watr", "min": [0, 0], "max": [1, 1]}]})";
  EXPECT_EQ(
      error_of(text),
      "test.json:2:49: blocks[0].material: unknown material \"watr\" (did you mean \"water\"?)");
  EXPECT_EQ(error_of(minimal(R"("materials": [{"name": "goo", "base": "treacle"}])")),
            "test.json:1:77: materials[0].base: unknown material \"treacle\"");
}

TEST(SceneErrors, BadShapeName) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "obstacles": [{"shape": "sqare", "center": [1, 1], "size": [1, 1]}]})";
  EXPECT_EQ(
      error_of(text),
      "test.json:2:27: obstacles[0].shape: must be one of \"box\", \"circle\" or \"segment\", "
      "got string \"sqare\"");
  EXPECT_EQ(
      error_of(minimal(
          R"("blocks": [{"shape": "rectangel", "material": "water", "min": [0, 0], "max": [1, 1]}])")),
      "test.json:1:60: blocks[0].shape: must be one of \"rectangle\", \"circle\", "
      "\"polygon\" or \"points\", got string \"rectangel\" (did you mean \"rectangle\"?)");
}

TEST(SceneErrors, KeyOfAnotherShape) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [1, 1], "radius": 1}]})";
  EXPECT_EQ(error_of(text),
            "test.json:2:88: blocks[0]: key \"radius\" does not apply to a rectangle block");
}

TEST(SceneErrors, PolygonWithTwoVertices) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "blocks": [{"shape": "polygon", "material": "water",
              "vertices": [[0, 0], [1, 1]]}]})";
  EXPECT_EQ(error_of(text),
            "test.json:3:27: blocks[0].vertices: a polygon needs at least 3 vertices, got 2");
}

// The simplicity check tests every pair of edges: a block polygon is held to
// kMaxBlockVertices, and one more is refused before any pair is tested.
TEST(SceneErrors, PolygonWithTooManyVertices) {
  auto circle = [](std::size_t n) {
    std::string v;
    for (std::size_t k = 0; k < n; ++k) {
      const double a = 2 * 3.14159265358979 * static_cast<double>(k) / static_cast<double>(n);
      v += (k ? "," : "") + std::string("[") + std::to_string(1.5 + 0.5 * std::cos(a)) + "," +
           std::to_string(1 + 0.5 * std::sin(a)) + "]";
    }
    return minimal(R"("blocks": [{"shape": "polygon", "material": "water", "vertices": [)" + v +
                   "]}]");
  };
  EXPECT_GT(parse_ok(circle(scene_impl::kMaxBlockVertices)).config.particles.size(),
            1900u);  // pi 0.5^2 / 0.02^2 = 1963
  EXPECT_EQ(error_of(circle(scene_impl::kMaxBlockVertices + 1)),
            "test.json:1:104: blocks[0].vertices: a polygon has at most 10000 vertices, got 10001");
}

TEST(SceneErrors, SelfIntersectingPolygon) {
  const std::string f = error_of(minimal(R"("blocks": [{"shape": "polygon", "material": "water",
    "vertices": [[0, 0], [2, 1], [2, 0], [0, 2]]}])"));
  EXPECT_EQ(f,
            "test.json:2:17: blocks[0].vertices: edges 0 and 2 cross (the polygon must be simple)");
}

TEST(SceneErrors, SourceWithZeroDirection) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "sources": [{"material": "water", "position": [1, 1],
               "direction": [0, 0]}]})";
  EXPECT_EQ(error_of(text), "test.json:3:29: sources[0].direction: must not be zero, got [0, 0]");
  EXPECT_EQ(
      error_of(minimal(R"("sources": [{"material": "water", "position": [4, 1]}])")),
      "test.json:1:85: sources[0].position: lies outside the domain [0, 3] x [0, 2], got [4, 1]");
  EXPECT_EQ(
      error_of(minimal(
          R"("sources": [{"material": "water", "position": [1, 1], "start": 2, "stop": 1}])")),
      "test.json:1:113: sources[0].stop: must be > start (2) or 0 for never, got 1");
  EXPECT_EQ(error_of(minimal(R"("sources": [{"position": [1, 1]}])")),
            "test.json:1:51: sources[0]: missing required key \"material\"");
  // check says what run would refuse: a nozzle reaching past a wall.
  EXPECT_EQ(error_of(minimal(
                R"("sources": [{"material": "water", "position": [0.02, 1], "width": 0.5}])")),
            "test.json:1:105: sources[0].width: the nozzle, 0.5 m wide across the direction, "
            "reaches [-0.23, 1], outside the domain [0, 3] x [0, 2]");
}

TEST(SceneErrors, CohesionOfAMaterialWithItself) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "cohesion": [{"materials": ["oil", "oil"], "value": 0.5}]})";
  EXPECT_EQ(error_of(text),
            "test.json:2:30: cohesion[0].materials: a material cannot have cohesion with itself "
            "(\"oil\")");
}

TEST(SceneErrors, DuplicateMaterialNames) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "materials": [
    {"name": "goo"},
    {"name": "goo", "density": 3}
  ]})";
  EXPECT_EQ(
      error_of(text),
      "test.json:4:14: materials[1].name: duplicate material name \"goo\" (also materials[0])");
}

TEST(SceneErrors, BaseOnABuiltinIsAnError) {
  EXPECT_EQ(error_of(minimal(R"("materials": [{"name": "water", "base": "oil"}])")),
            "test.json:1:71: materials[0]: \"base\" cannot be used on built-in material \"water\" "
            "(its entry overrides the built-in's fields)");
  EXPECT_EQ(
      error_of(minimal(R"("materials": [{"name": "a", "base": "b"}, {"name": "b"}])")),
      "test.json:1:75: materials[0].base: material \"b\" must be a built-in or listed earlier "
      "to be a base");
}

TEST(SceneErrors, DuplicateJsonKey) {
  EXPECT_EQ(error_of("{\"domain\": {\"width\": 3, \"height\": 2, \"width\": 4}}"),
            "test.json:1:38: domain: duplicate key \"width\" (only one of them would be used)");
}

TEST(SceneErrors, SubstepsForms) {
  EXPECT_EQ(error_of(minimal("\"substeps\": 0")), "test.json:1:51: substeps: must be >= 1, got 0");
  EXPECT_EQ(error_of(minimal("\"substeps\": \"fast\"")),
            "test.json:1:51: substeps: must be \"auto\", an integer >= 1 or an object {\"min\", "
            "\"max\", \"cfl\"}, got string \"fast\"");
  EXPECT_EQ(error_of(minimal("\"substeps\": {\"min\": 8, \"max\": 4}")),
            "test.json:1:69: substeps.max: must be >= min (8), got 4");
}

TEST(SceneErrors, ManyProblemsAreAllReported) {
  const std::string text = R"({
  "domain": {"width": -3, "height": 2},
  "h": "big",
  "materials": [
    {"name": "water", "density": 0, "colour": [1, 1, 1]},
    {"name": "goo", "springs": "bouncy"}
  ],
  "blocks": [
    {"shape": "circle", "material": "slim", "center": [1, 1], "radius": 0.1}
  ],
  "sources": [{"material": "water", "position": [1, 1], "rate": -5}],
  "obstacles": [{"shape": "segment", "a": [1, 1], "b": [1, 1]}]
})";
  const auto issues = issues_of(text, "many.json");
  std::vector<std::string> got;
  for (const auto& i : issues)
    got.push_back(i.format());
  const std::vector<std::string> expected = {
      "many.json:2:23: domain.width: must be > 0, got -3",
      "many.json:3:8: h: must be a number, got string \"big\"",
      "many.json:5:34: materials[0].density: must be > 0, got 0",
      "many.json:5:37: materials[0]: unknown key \"colour\" (did you mean \"color\"?)",
      "many.json:6:32: materials[1].springs: must be one of \"none\", \"elastic\" or \"plastic\", "
      "got string \"bouncy\"",
      "many.json:9:37: blocks[0].material: unknown material \"slim\" (did you mean \"slime\"?)",
      "many.json:11:65: sources[0].rate: must be > 0, got -5",
      "many.json:12:56: obstacles[0].b: must differ from a, got [1, 1] for both",
  };
  EXPECT_EQ(got, expected);
}

// ---- malformed bodies ---------------------------------------------------

// A scene with one body, written on its own line (line 2, from column 14).
std::string one_body(const std::string& body) {
  return "{\"domain\": {\"width\": 3, \"height\": 2},\n  \"bodies\": [" + body + "]}";
}

TEST(SceneBodyErrors, NonConvexPolygon) {
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.4, 0], [0.4, 0.4], [0.2, 0.1], [0, 0.4]]})")),
            "test.json:3:17: bodies[0].vertices: vertex 3 is reflex (a body polygon must be "
            "convex)");
  // Clockwise, the same vertex is reflex.
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0, 0.4], [0.2, 0.1], [0.4, 0.4], [0.4, 0]]})")),
            "test.json:3:17: bodies[0].vertices: vertex 2 is reflex (a body polygon must be "
            "convex)");
  // A bow tie is caught as not simple.
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.4, 0.2], [0.4, 0], [0, 0.4]]})")),
            "test.json:3:17: bodies[0].vertices: edges 0 and 2 cross (the polygon must be "
            "simple)");
}

TEST(SceneBodyErrors, DegeneratePolygons) {
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.4, 0]]})")),
            "test.json:3:17: bodies[0].vertices: a polygon needs at least 3 vertices, got 2");
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.1, 0], [0.2, 0]]})")),
            "test.json:3:17: bodies[0].vertices: the polygon has zero area");
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.4, 0], [0.4, 0.002], [0.4, 0.4]]})")),
            "test.json:3:17: bodies[0].vertices: vertices 1 and 2 are 0.002 m apart; a body's "
            "vertices must be at least 0.005 m apart");
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.4, 0], [0.2, 0.001]]})")),
            "test.json:3:17: bodies[0].vertices: the polygon is 0.001 m thick at its thinnest; a "
            "body must be at least 0.005 m across");
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [1, 1],
    "vertices": [[0, 0], [0.1, 0], [0.2, 0.05], [0.25, 0.1], [0.25, 0.2], [0.2, 0.25],
                 [0.1, 0.3], [0, 0.3], [-0.05, 0.2]]})")),
            "test.json:3:17: bodies[0].vertices: a body polygon has at most 8 vertices, got 9");
}

TEST(SceneBodyErrors, ZeroSizeAndRadius) {
  EXPECT_EQ(error_of(one_body(R"({"shape": "box", "size": [0.2, 0], "position": [1, 1]})")),
            "test.json:2:45: bodies[0].size[1]: must be > 0, got 0");
  EXPECT_EQ(error_of(one_body(R"({"shape": "circle", "radius": 0, "position": [1, 1]})")),
            "test.json:2:44: bodies[0].radius: must be >= 0.0025, got 0");  // Box2D's slop / 2
}

TEST(SceneBodyErrors, BodyOutsideTheDomain) {
  // The box's centre is inside, but turned by 45 degrees its corner is not.
  EXPECT_EQ(
      error_of(one_body(
          R"({"shape": "box", "size": [0.4, 0.4], "position": [0.25, 1], "angle": 0.785398})")),
      "test.json:2:14: bodies[0]: lies outside the domain [0, 3] x [0, 2]: it spans "
      "[-0.03284, 0.5328] x [0.7172, 1.283]");
  EXPECT_EQ(error_of(one_body(R"({"shape": "circle", "radius": 0.2, "position": [1, 1.9]})")),
            "test.json:2:14: bodies[0]: lies outside the domain [0, 3] x [0, 2]: it spans "
            "[0.8, 1.2] x [1.7, 2.1]");
  EXPECT_EQ(error_of(one_body(R"({"shape": "polygon", "position": [2.9, 1],
    "vertices": [[0, 0], [0.2, 0], [0, 0.2]]})")),
            "test.json:2:14: bodies[0]: lies outside the domain [0, 3] x [0, 2]: it spans "
            "[2.9, 3.1] x [1, 1.2]");
}

TEST(SceneBodyErrors, MissingShapeOrPosition) {
  EXPECT_EQ(error_of(one_body(R"({"size": [0.2, 0.2], "position": [1, 1]})")),
            "test.json:2:14: bodies[0]: missing required key \"shape\"");
  EXPECT_EQ(error_of(one_body(R"({"shape": "circle", "radius": 0.2})")),
            "test.json:2:14: bodies[0]: missing required key \"position\"");
  EXPECT_EQ(error_of(one_body(R"({"shape": "box", "position": [1, 1]})")),
            "test.json:2:14: bodies[0]: missing required key \"size\"");
  EXPECT_EQ(error_of(one_body(R"({"shape": "triangle", "position": [1, 1]})")),
            "test.json:2:24: bodies[0].shape: must be one of \"box\", \"circle\" or \"polygon\", "
            "got string \"triangle\"");
}

TEST(SceneBodyErrors, UnknownKeyAndKeyOfAnotherShape) {
  EXPECT_EQ(error_of(one_body(
                R"({"shape": "box", "size": [0.2, 0.2], "position": [1, 1], "densty": 800})")),
            "test.json:2:71: bodies[0]: unknown key \"densty\" (did you mean \"density\"?)");
  EXPECT_EQ(error_of(one_body(
                R"({"shape": "box", "size": [0.2, 0.2], "position": [1, 1], "radius": 0.1})")),
            "test.json:2:71: bodies[0]: key \"radius\" does not apply to a box body");
}

TEST(SceneBodyErrors, WrongTypeForDynamic) {
  EXPECT_EQ(error_of(one_body(
                R"({"shape": "circle", "radius": 0.1, "position": [1, 1], "dynamic": "false"})")),
            "test.json:2:80: bodies[0].dynamic: must be true or false, got string \"false\"");
  EXPECT_EQ(
      error_of(one_body(R"({"shape": "circle", "radius": 0.1, "position": [1, 1], "dynamic": 0})")),
      "test.json:2:80: bodies[0].dynamic: must be true or false, got 0");
  // A static body never moves, so a velocity is a mistake.
  EXPECT_EQ(error_of(one_body(R"({"shape": "circle", "radius": 0.1, "position": [1, 1],
    "dynamic": false, "velocity": [1, 0]})")),
            "test.json:3:23: bodies[0]: key \"velocity\" does not apply to a static body "
            "(\"dynamic\": false)");
}

TEST(SceneBodyErrors, DuplicateBodyNames) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "bodies": [
    {"name": "crate", "shape": "circle", "radius": 0.1, "position": [1, 1]},
    {"name": "crate", "shape": "circle", "radius": 0.1, "position": [2, 1]}
  ]})";
  EXPECT_EQ(error_of(text),
            "test.json:4:14: bodies[1].name: duplicate body name \"crate\" (also bodies[0])");
  // A given name may not take the default name of an unnamed body.
  EXPECT_EQ(error_of(R"({"domain": {"width": 3, "height": 2},
  "bodies": [
    {"shape": "circle", "radius": 0.1, "position": [1, 1]},
    {"name": "body0", "shape": "circle", "radius": 0.1, "position": [2, 1]}
  ]})"),
            "test.json:4:14: bodies[1].name: duplicate body name \"body0\" (also the default "
            "name of bodies[0], which has no \"name\")");
  EXPECT_EQ(
      error_of(one_body(R"({"name": "", "shape": "circle", "radius": 0.1, "position": [1, 1]})")),
      "test.json:2:23: bodies[0].name: must not be empty");
}

TEST(SceneBodyErrors, RangesOfTheBodyFields) {
  EXPECT_EQ(error_of(one_body(
                R"({"shape": "circle", "radius": 0.1, "position": [1, 1], "density": -500})")),
            "test.json:2:80: bodies[0].density: must be > 0, got -500");
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "bodies": [{"shape": "circle", "radius": 0.1, "position": [1, 1],
              "friction": 1.5, "restitution": -0.1, "particle_friction": 2, "stickiness": -1,
              "angle": "up"}]})";
  const auto issues = issues_of(text);
  std::vector<std::string> got;
  for (const auto& i : issues)
    got.push_back(i.format());
  const std::vector<std::string> expected = {
      "test.json:3:27: bodies[0].friction: must be in [0, 1], got 1.5",
      "test.json:3:47: bodies[0].restitution: must be in [0, 1], got -0.1",
      "test.json:3:74: bodies[0].particle_friction: must be in [0, 1], got 2",
      "test.json:3:91: bodies[0].stickiness: must be >= 0, got -1",
      "test.json:4:24: bodies[0].angle: must be a number, got string \"up\"",
  };
  EXPECT_EQ(got, expected);
  EXPECT_EQ(error_of(minimal("\"bodies\": {\"shape\": \"box\"}")),
            "test.json:1:49: bodies: must be an array, got an object");
}

// ---- overrides ----------------------------------------------------------

TEST(SceneOverrides, GravityAndMaterialField) {
  const Scene s = parse_ok(kPool, {"gravity=[0,0]", "materials.water.viscosity_linear=0.3",
                                   "materials.honey.density=1500", "domain.width=4", "substeps=8"});
  EXPECT_FLOAT_EQ(s.config.settings.gravity.x, 0.0f);
  EXPECT_FLOAT_EQ(s.config.settings.gravity.y, 0.0f);
  EXPECT_FLOAT_EQ(s.config.materials[0].viscosity_linear, 0.3f);
  EXPECT_EQ(s.config.materials[0].springs, SpringMode::kElastic);  // the file's value stays
  // honey is not listed in the scene: the override adds an entry for it.
  EXPECT_FLOAT_EQ(s.config.materials[3].density, 1500.0f);
  EXPECT_EQ(s.used_materials, (std::vector<int>{0, 2, 3, 7, 8}));
  EXPECT_FLOAT_EQ(s.config.settings.width, 4.0f);
  EXPECT_EQ(s.config.settings.substeps.fixed, 8);
  // Into a scene without a materials array, and through an index.
  const Scene m = parse_ok(minimal(), {"materials.water.viscosity_linear=0.3"});
  EXPECT_FLOAT_EQ(m.config.materials[0].viscosity_linear, 0.3f);
  const Scene i = parse_ok(kPool, {"blocks.0.velocity=[0,-1]", "sources.tap.rate=7"});
  EXPECT_FLOAT_EQ(i.config.particles.front().velocity.y, -1.0f);
  EXPECT_FLOAT_EQ(i.config.sources[0].rate, 7.0f);
}

TEST(SceneOverrides, BodyByName) {
  const std::string text = R"({"domain": {"width": 3, "height": 2},
  "bodies": [
    {"name": "crate", "shape": "box", "size": [0.2, 0.2], "position": [1, 1]},
    {"name": "ball", "shape": "circle", "radius": 0.1, "position": [2, 1]}
  ]})";
  const Scene s = parse_ok(text, {"bodies.crate.density=800", "bodies.ball.dynamic=false",
                                  "bodies.1.position=[2.5,1.5]"});
  ASSERT_EQ(s.config.bodies.size(), 2u);
  EXPECT_FLOAT_EQ(s.config.bodies[0].density, 800.0f);
  EXPECT_FLOAT_EQ(s.config.bodies[1].density, 500.0f);
  EXPECT_FALSE(s.config.bodies[1].dynamic);
  EXPECT_FLOAT_EQ(s.config.bodies[1].position.x, 2.5f);
  EXPECT_EQ(error_of(text, {"bodies.crate.density=-1"}),
            "--set bodies.crate.density=-1: bodies[0].density: must be > 0, got -1");
  EXPECT_EQ(error_of(text, {"bodies.crate.position=[2.95,1]"}),
            "test.json:3:5: bodies[0]: lies outside the domain [0, 3] x [0, 2]: it spans [2.85, "
            "3.05] x [0.9, 1.1]");
  // An unnamed body answers to its default name.
  const Scene u =
      parse_ok(minimal(R"("bodies": [{"shape": "circle", "radius": 0.1, "position": [1, 1]},
    {"shape": "circle", "radius": 0.1, "position": [2, 1]}])"),
               {"bodies.body1.density=700"});
  ASSERT_EQ(u.config.bodies.size(), 2u);
  EXPECT_FLOAT_EQ(u.config.bodies[0].density, 500.0f);
  EXPECT_FLOAT_EQ(u.config.bodies[1].density, 700.0f);
  EXPECT_EQ(error_of(text, {"bodies.body1.density=800"}),
            "--set bodies.body1.density=800: bodies: no element is named \"body1\"");
  EXPECT_EQ(error_of(text, {"bodies.box.density=800"}),
            "--set bodies.box.density=800: bodies: no element is named \"box\"");
  // The built-in scenes' bodies are named for this.
  const Scene f = load_scene("floating_boxes", {"bodies.box_050.density=900"});
  ASSERT_EQ(f.config.bodies.size(), 3u);
  EXPECT_FLOAT_EQ(f.config.bodies[1].density, 900.0f);
}

TEST(SceneOverrides, BadValueNamesTheOverride) {
  const auto issues = issues_of(kPool, "pool.json", {"materials.water.viscosity_linear=-1"});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].origin, "--set materials.water.viscosity_linear=-1");
  EXPECT_EQ(issues[0].line, 0);
  EXPECT_EQ(issues[0].format(),
            "--set materials.water.viscosity_linear=-1: materials[1].viscosity_linear: must be >= "
            "0, got -1");
  // A material added by the override is named by it too.
  EXPECT_EQ(error_of(minimal(), {"materials.goo.base=watr"}),
            "--set materials.goo.base=watr: materials[0].base: unknown material \"watr\" (did you "
            "mean \"water\"?)");
}

TEST(SceneOverrides, NonJsonValueBecomesAString) {
  const Scene s = parse_ok(minimal(), {"name=My scene", "materials.oil.springs=plastic"});
  EXPECT_EQ(s.name, "My scene");
  EXPECT_EQ(s.config.materials[1].springs, SpringMode::kPlastic);
  EXPECT_EQ(error_of(minimal(), {"h=abc"}), "--set h=abc: h: must be a number, got string \"abc\"");
}

TEST(SceneOverrides, MalformedOverrides) {
  EXPECT_EQ(error_of(minimal(), {"gravity"}),
            "--set gravity: expected KEY=VALUE, e.g. --set gravity=[0,0]");
  EXPECT_EQ(error_of(minimal(), {"domain.width.x=1"}),
            "--set domain.width.x=1: domain.width: is a number, so it has no member \"x\"");
  EXPECT_EQ(error_of(kPool, {"sources.faucet.rate=1"}),
            "--set sources.faucet.rate=1: sources: no element is named \"faucet\"");
  EXPECT_EQ(error_of(kPool, {"blocks.5.velocity=[0,0]"}),
            "--set blocks.5.velocity=[0,0]: blocks: index 5 is out of range (the array has 2 "
            "elements)");
  // An override's problem and the file's are reported together.
  const auto issues = issues_of(minimal("\"h\": -1"), "test.json", {"h.x=1", "seed=-2"});
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].format(), "test.json:1:44: h: must be > 0, got -1");
  EXPECT_EQ(issues[1].format(), "--set h.x=1: h: is a number, so it has no member \"x\"");
  EXPECT_EQ(issues[2].format(), "--set seed=-2: seed: must be >= 0, got -2");
}

// ---- files and built-ins --------------------------------------------------

TEST(SceneFiles, MissingFileAndUnreadablePath) {
  try {
    load_scene("no_such_scene_xyz");
    ADD_FAILURE() << "loaded";
  } catch (const SceneLoadError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].format(),
              "no_such_scene_xyz: no such file or built-in scene (see 'ooze scenes')");
  }
  const std::string dir = ::testing::TempDir();
  try {
    load_scene(dir);
    ADD_FAILURE() << "loaded";
  } catch (const SceneLoadError& e) {
    EXPECT_EQ(e.issues()[0].format(), dir + ": cannot read scene file: it is a directory");
  }
}

TEST(SceneFiles, LoadsAFileWithOverridesAndReportsItsPath) {
  const std::string path = ::testing::TempDir() + "/ooze_scene_test_tank.json";
  {
    std::ofstream out(path);
    out << "{\n  \"domain\": {\"width\": 3, \"height\": 2},\n  \"h\": 0\n}\n";
  }
  try {
    load_scene(path);
    ADD_FAILURE() << "loaded";
  } catch (const SceneLoadError& e) {
    EXPECT_EQ(e.issues()[0].format(), path + ":3:8: h: must be > 0, got 0");
  }
  const Scene s = load_scene(path, {"h=0.1"});
  EXPECT_EQ(s.name, "ooze_scene_test_tank");
  EXPECT_FLOAT_EQ(s.config.settings.spacing, 0.1f / kDefaultSmoothingRatio);
  std::filesystem::remove(path);
}

TEST(SceneFiles, FixtureScenesLoad) {
  const std::filesystem::path dir = std::filesystem::path(OOZE_SOURCE_DIR) / "tests/data/scenes";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    try {
      const Scene s = load_scene(entry.path().string());
      EXPECT_FALSE(s.name.empty());
    } catch (const SceneLoadError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GT(count, 0);
}

TEST(SceneBuiltins, EveryBuiltinParses) {
  const auto& scenes = builtin_scenes();
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    SCOPED_TRACE(scenes[i].name);
    if (i > 0) {
      EXPECT_LT(scenes[i - 1].name, scenes[i].name);
    }
    try {
      const Scene s = parse_scene(scenes[i].json, scenes[i].name + ".json");
      EXPECT_EQ(load_scene(scenes[i].name).config.particles.size(), s.config.particles.size());
      EXPECT_FALSE(scenes[i].description.empty()) << "a built-in should have a description";
    } catch (const SceneLoadError& e) {
      ADD_FAILURE() << e.what();
    }
    EXPECT_EQ(find_builtin_scene(scenes[i].name), &scenes[i]);
  }
  EXPECT_EQ(find_builtin_scene("no_such_scene_xyz"), nullptr);
}

TEST(SceneBuiltins, BodyScenesHaveTheirBodies) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"floating_boxes", {"box_030", "box_050", "box_070"}},
      {"sinking_box", {"anchor"}},
      {"plank", {"plank"}},
      {"box_splash", {"crate"}},
      {"interface_float", {"cork"}},
      {"dam_break_obstacle", {"pillar", "crate"}},
  };
  for (const auto& [name, bodies] : expected) {
    SCOPED_TRACE(name);
    try {
      const Scene s = load_scene(name);
      std::vector<std::string> names;
      for (const BodyDef& b : s.config.bodies)
        names.push_back(b.name);
      EXPECT_EQ(names, bodies);
      EXPECT_GT(s.config.particles.size(), 0u);
      EXPECT_LT(s.config.particles.size(), 6000u);
    } catch (const SceneLoadError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  const Scene d = load_scene("dam_break_obstacle");
  ASSERT_EQ(d.config.bodies.size(), 2u);
  EXPECT_FALSE(d.config.bodies[0].dynamic);
  EXPECT_TRUE(d.config.bodies[1].dynamic);
  const Scene f = load_scene("floating_boxes");
  ASSERT_EQ(f.config.bodies.size(), 3u);
  EXPECT_FLOAT_EQ(f.config.bodies[2].density, 700.0f);
  EXPECT_FLOAT_EQ(f.config.bodies[2].position.y, 0.65f);
}

// A world's memory is estimated before anything is allocated, and a scene that
// would need more than the limit is refused at the key that needs the most.
class MemoryLimit : public ::testing::Test {
 protected:
  void SetUp() override { saved_ = memory_limit(); }
  void TearDown() override { set_memory_limit(saved_); }
  double saved_ = 0;
};

TEST_F(MemoryLimit, ByDefaultThreeQuartersOfPhysicalMemory) {
  const double physical =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  EXPECT_DOUBLE_EQ(memory_limit(), 0.75 * physical);
}

TEST_F(MemoryLimit, ASceneOverTheLimitIsRefusedAtTheKeyResponsible) {
  set_memory_limit(50e6);
  // 300,000 particles of water, about 66 MB.
  const std::string many = R"({"domain": {"width": 3, "height": 2}, "spacing": 0.002,
  "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [1, 1.2]}]})";
  const std::string error = error_of(many);
  EXPECT_EQ(error.rfind("test.json:2:13: blocks: the scene needs about ", 0), 0u) << error;
  EXPECT_NE(error.find("(300000 particles: 66 MB, neighbour grid: "), std::string::npos) << error;
  EXPECT_NE(error.find("more than the limit of 50 MB (--max-memory"), std::string::npos) << error;
  // A source can fill the world up to its cap.
  const std::string capped = error_of(minimal(R"("particle_cap": 1000000,
    "sources": [{"material": "water", "position": [1, 1]}])"));
  EXPECT_EQ(capped.rfind("test.json:1:55: particle_cap: the scene needs about ", 0), 0u) << capped;
  EXPECT_NE(capped.find("(1000000 particles: 220 MB"), std::string::npos) << capped;
  // A wide domain's neighbour grid (20 million cells).
  EXPECT_EQ(error_of(R"({"domain": {"width": 600, "height": 60}})")
                .rfind("test.json:1:12: domain: the scene needs about", 0),
            0u);
  set_memory_limit(100e6);
  EXPECT_EQ(parse_ok(many).config.particles.size(), 300000u);
}

TEST_F(MemoryLimit, TheWorldRefusesWhatTheSceneWould) {
  WorldConfig c = parse_ok(R"({"domain": {"width": 3, "height": 2}, "spacing": 0.002,
  "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [1, 1.2]}]})")
                      .config;
  set_memory_limit(50e6);
  try {
    World w(c);
    ADD_FAILURE() << "a world over the memory limit was made";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(300000 particles: 66 MB"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ooze
