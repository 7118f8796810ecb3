// The built-in scenes: scenes/*.json, embedded at build time by
// cmake/embed_scenes.cmake into kEmbeddedScenes (generated/builtin_scenes_data.cpp).
#include <algorithm>

#include "json_reader.hpp"
#include "ooze/scene.hpp"

namespace ooze::detail {

// Must match the definition written by cmake/embed_scenes.cmake.
struct EmbeddedScene {
  const char* name;
  const unsigned char* data;
  std::size_t size;
};
extern const EmbeddedScene kEmbeddedScenes[];  // terminated by {nullptr, nullptr, 0}

}  // namespace ooze::detail

namespace ooze {

const std::vector<BuiltinScene>& builtin_scenes() {
  static const std::vector<BuiltinScene> scenes = [] {
    std::vector<BuiltinScene> out;
    for (const detail::EmbeddedScene* e = detail::kEmbeddedScenes; e->name; ++e) {
      BuiltinScene scene;
      scene.name = e->name;
      scene.json.assign(reinterpret_cast<const char*>(e->data), e->size);
      // A broken built-in still lists (loading it reports the problem).
      const scene_impl::Json doc = scene_impl::Json::parse(scene.json, nullptr, false);
      if (doc.is_object()) {
        const auto it = doc.find("description");
        if (it != doc.end() && it->is_string()) scene.description = it->get<std::string>();
      }
      out.push_back(std::move(scene));
    }
    std::sort(out.begin(), out.end(),
              [](const BuiltinScene& a, const BuiltinScene& b) { return a.name < b.name; });
    return out;
  }();
  return scenes;
}

const BuiltinScene* find_builtin_scene(const std::string& name) {
  for (const BuiltinScene& s : builtin_scenes())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace ooze
