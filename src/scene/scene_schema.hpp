// The scene file schema (docs/SCENES.md): a JSON document, already parsed and
// overridden, read key by key into a Scene.
#pragma once

#include <string>
#include <vector>

#include "issues.hpp"
#include "json_reader.hpp"
#include "ooze/material_parameters.hpp"
#include "ooze/scene.hpp"

namespace ooze::scene_impl {

// The scene reader's range for a declared material parameter
// (ooze/material_parameters.hpp). "0, or > 1" reads as >= 0 here, and
// read_material_fields refuses what lies between.
Range scene_range(ParameterRange range);

// JSON text parsed strictly: a NUL byte or a syntax error throws a
// SceneLoadError with its line and column (scene_loader.cpp).
Json parse_json_document(const std::string& json_text, const std::string& origin);
// Every duplicate key the locator found, as an issue at its second occurrence.
void log_duplicate_keys(const JsonLocator& locator, const std::string& origin, IssueLog& log);

// Reads doc into a Scene, recording every problem in log. The result is only
// meaningful when log stays empty (then config.particles is filled too).
// default_name is used when the document has no "name".
Scene read_scene(const Json& doc, const std::string& default_name, IssueLog& log);

}  // namespace ooze::scene_impl
