// Scene files: JSON (docs/SCENES.md) parsed and strictly validated into a
// WorldConfig. Nothing is half-loaded: either a whole Scene comes back or a
// SceneLoadError listing every problem with its file, line, column and JSON path.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "ooze/world_config.hpp"

namespace ooze {

class World;

// One problem in a scene. origin is the file name (or "--set KEY=VALUE" for
// an override); line and column are 1-based, 0 when unknown; path is the JSON
// path such as "materials[2].viscosity_linear".
struct SceneIssue {
  std::string origin;
  int line = 0;
  int column = 0;
  std::string path;
  std::string message;
  // "origin:line:column: path: message" (line and column left out when unknown,
  // the path when empty).
  std::string format() const;
};

class SceneLoadError : public std::runtime_error {
 public:
  explicit SceneLoadError(std::vector<SceneIssue> issues);
  const std::vector<SceneIssue>& issues() const { return issues_; }

 private:
  std::vector<SceneIssue> issues_;
};

struct Scene {
  std::string name;         // the scene's "name", else the file stem or built-in name
  std::string description;  // the scene's "description", may be empty
  WorldConfig config;       // materials: the built-ins (overridden where listed), then new ones
  // Indices into config.materials of the materials the scene uses (listed in
  // "materials", or named by a block or a source), ascending.
  std::vector<int> used_materials;
};

// Loads a scene from a file path, or, when no such file exists, the built-in
// scene of that name. overrides are "KEY=VALUE" strings (ooze run --set),
// applied to the JSON before validation. Throws SceneLoadError.
Scene load_scene(const std::string& file_or_builtin,
                 const std::vector<std::string>& overrides = {});

// Parses scene JSON text; origin names it in messages. Throws SceneLoadError.
Scene parse_scene(const std::string& json_text, const std::string& origin,
                  const std::vector<std::string>& overrides = {});

// The world's current state as scene JSON (pretty-printed, ending in a newline)
// that parse_scene and load_scene read back: the settings, the materials in use
// or changed (new ones always), the cohesion table, every particle (one "points"
// block per material, positions and velocities exact to the bit), the sources
// (as from now: the loaded scene's clock starts at 0), drains, obstacles, and
// the bodies at their current pose and velocity. Springs, particle lifetimes
// and the random state are not in the format (docs/SCENES.md, "Saving a
// scene"). name is the scene's "name" (left out when empty). Throws
// std::invalid_argument when the state cannot be written: a particle with a
// non-finite position or velocity, or material names empty or repeated.
std::string save_scene(const World& world, const std::string& name);

struct BuiltinScene {
  std::string name;
  std::string description;
  std::string json;
};
// The built-in scenes (scenes/*.json compiled in), sorted by name.
const std::vector<BuiltinScene>& builtin_scenes();
const BuiltinScene* find_builtin_scene(const std::string& name);

}  // namespace ooze
