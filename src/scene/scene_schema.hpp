// The scene file schema (docs/SCENES.md): a JSON document, already parsed and
// overridden, read key by key into a Scene.
#pragma once

#include <string>
#include <vector>

#include "issues.hpp"
#include "json_reader.hpp"
#include "ooze/scene.hpp"

namespace ooze::scene_impl {

// The number fields of a material, in the order the docs list them: the one
// table both the reader (scene_schema.cpp) and the writer (scene_writer.cpp)
// go through, so that a field added here is read and written alike. The other
// material keys ("name", "base", "color", "springs", "tear_ratio") have rules
// of their own.
struct FloatField {
  const char* key;
  float Material::*member;
  Range range;
};
const std::vector<FloatField>& material_float_fields();

// Reads doc into a Scene, recording every problem in log. The result is only
// meaningful when log stays empty (then config.particles is filled too).
// default_name is used when the document has no "name".
Scene read_scene(const Json& doc, const std::string& default_name, IssueLog& log);

}  // namespace ooze::scene_impl
