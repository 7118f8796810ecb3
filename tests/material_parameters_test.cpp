// One declaration per material parameter (ooze/material_parameters.hpp): the
// scene reader and writer, the state file, the World's validation and
// docs/SCENES.md list exactly the declared parameters, with their ranges.
// (The sandbox panel draws its sliders from the same table.)
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ooze/material_parameters.hpp"
#include "ooze/scene.hpp"
#include "test_support.hpp"

namespace ooze::test {
namespace {

// A value each range accepts and that no built-in material has.
float valid_value(ParameterRange range) {
  return range == ParameterRange::kUnit ? 0.37f : 1.73f;
}
// A value each range refuses.
float invalid_value(ParameterRange range) {
  return range == ParameterRange::kZeroOrAboveOne ? 0.5f : -1.0f;
}

std::string water_scene(const std::string& key, float value) {
  std::ostringstream s;
  s << R"({"domain": {"width": 1, "height": 1}, "materials": [{"name": "water", ")" << key
    << "\": " << value << "}]}";
  return s.str();
}

TEST(MaterialParameters, TheSceneReadsAndRangeChecksEachDeclaredOne) {
  const int water = material_index("water");
  for (const MaterialParameter& p : material_parameters()) {
    const float good = valid_value(p.range);
    const Scene scene = parse_scene(water_scene(p.key, good), "test.json");
    EXPECT_EQ(scene.config.materials[water].*p.member, good) << p.key;
    try {
      parse_scene(water_scene(p.key, invalid_value(p.range)), "test.json");
      ADD_FAILURE() << p.key << " = " << invalid_value(p.range) << " was accepted";
    } catch (const SceneLoadError& e) {
      ASSERT_EQ(e.issues().size(), 1u) << e.what();
      EXPECT_EQ(e.issues()[0].path, std::string("materials[0].") + p.key);
      EXPECT_EQ(e.issues()[0].message.rfind(range_requirement(p.range), 0), 0u)
          << e.issues()[0].message;
    }
  }
}

// The scene checks the float the World holds: 1e-50 is > 0 as a double but 0
// as a float, and the World would refuse it (check must accept what run does).
TEST(MaterialParameters, TheSceneChecksTheValueAsTheWorldWillHoldIt) {
  try {
    parse_scene(R"({"domain": {"width": 1, "height": 1},
                    "materials": [{"name": "water", "density": 1e-50}]})",
                "test.json");
    ADD_FAILURE() << "a density that is 0 as a float was accepted";
  } catch (const SceneLoadError& e) {
    EXPECT_EQ(e.issues()[0].path, "materials[0].density");
  }
}

// Every parameter of water set to a value of its own, through the World.
World world_with_every_parameter_changed() {
  WorldConfig c = make_config(1.0f, 1.0f);
  Material& water = c.materials[material_index("water")];
  float offset = 0;
  for (const MaterialParameter& p : material_parameters()) {
    water.*p.member =
        valid_value(p.range) + (p.range == ParameterRange::kUnit ? 0.01f : 1.0f) * offset;
    offset += 1;
  }
  add_rectangle(c, material_index("water"), 0.4f, 0.0f, 0.6f, 0.1f);
  return World(c);
}

TEST(MaterialParameters, TheStateFileAndTheSceneWriterKeepEachDeclaredOne) {
  const World w = world_with_every_parameter_changed();
  const int water = material_index("water");
  std::stringstream state;
  w.save(state);
  const World loaded = World::load(state);
  const Scene written = parse_scene(save_scene(w, "changed"), "written.json");
  for (const MaterialParameter& p : material_parameters()) {
    const float want = w.materials()[water].*p.member;
    EXPECT_EQ(loaded.materials()[water].*p.member, want) << "state file: " << p.key;
    EXPECT_EQ(written.config.materials[water].*p.member, want) << "scene writer: " << p.key;
  }
}

TEST(MaterialParameters, TheWorldRefusesEachOutOfItsRange) {
  for (const MaterialParameter& p : material_parameters()) {
    WorldConfig c = make_config(1.0f, 1.0f);
    c.materials[0].*p.member = invalid_value(p.range);
    EXPECT_THROW(World{c}, std::invalid_argument) << p.key;
    World w(make_config(1.0f, 1.0f));
    Material m = w.materials()[0];
    m.*p.member = invalid_value(p.range);
    EXPECT_THROW(w.set_material(0, m), std::invalid_argument) << p.key;
    EXPECT_EQ(material_problem(w.materials()[0]), "") << "a refused material was kept";
  }
}

// The cells of a Markdown table row, trimmed.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cell;
  for (size_t i = 1; i < row.size(); ++i) {
    if (row[i] != '|') {
      cell += row[i];
      continue;
    }
    const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    cell.clear();
  }
  return out;
}

TEST(MaterialParameters, ScenesMdListsExactlyTheDeclaredOnes) {
  std::ifstream in(std::string(OOZE_SOURCE_DIR) + "/docs/SCENES.md");
  ASSERT_TRUE(in) << "docs/SCENES.md";
  std::string line;
  while (std::getline(in, line) &&
         line.find("Each entry of `\"materials\"`") == std::string::npos) {
  }
  while (std::getline(in, line) && line.rfind("| Key |", 0) != 0) {
  }
  std::getline(in, line);  // |---|...
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line) && line.rfind("|", 0) == 0) {
    std::vector<std::string> c = cells(line);
    ASSERT_GE(c.size(), 4u) << line;
    const std::string key = c[0].substr(1, c[0].size() - 2);            // `key`
    if (key == "base" || key == "color" || key == "springs") continue;  // not numbers
    rows.push_back({key, c[2], c[3]});
  }
  const auto& declared = material_parameters();
  ASSERT_EQ(rows.size(), declared.size()) << "rows of the materials table in docs/SCENES.md";
  for (size_t k = 0; k < declared.size(); ++k) {
    const MaterialParameter& p = declared[k];
    EXPECT_EQ(rows[k][0], p.key) << "row " << k;
    EXPECT_EQ(rows[k][1], range_text(p.range)) << p.key << ": the Allowed column";
    EXPECT_EQ(rows[k][2], *p.unit ? p.unit : "dimensionless") << p.key << ": the Unit column";
  }
}

}  // namespace
}  // namespace ooze::test
