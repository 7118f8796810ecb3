// The scene file schema (docs/SCENES.md): a JSON document, already parsed and
// overridden, read key by key into a Scene.
#pragma once

#include <string>

#include "issues.hpp"
#include "json_reader.hpp"
#include "ooze/scene.hpp"

namespace ooze::scene_impl {

// Reads doc into a Scene, recording every problem in log. The result is only
// meaningful when log stays empty (then config.particles is filled too).
// default_name is used when the document has no "name".
Scene read_scene(const Json& doc, const std::string& default_name, IssueLog& log);

}  // namespace ooze::scene_impl
